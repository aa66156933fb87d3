#!/usr/bin/env bash
# The common driver of the sweep experiments (01-07): runs EXPERIMENT_DIR/sweep.py (molsph
# one process at a time), then EXPERIMENT_DIR/plot.py. Called by each experiment's run.sh as
#   bash experiments/lib/run_sweep.sh EXPERIMENT_DIR [--quick]
here=$(cd "$1" && pwd)
shift
set -euo pipefail
root=$(cd "$here/../.." && pwd)
export MOLSPH=${MOLSPH:-$root/build/release/molsph}
out=${OUT:-$here/out}
[ -x "$MOLSPH" ] || { echo "run.sh: no molsph binary at $MOLSPH (build first: cmake --workflow --preset release)" >&2; exit 2; }
mode=()
for arg in "$@"; do
  case "$arg" in
    --quick) mode=(--quick) ;;
    *) echo "run.sh: unknown argument $arg (only --quick)" >&2; exit 2 ;;
  esac
done
mkdir -p "$out"
set +e
/usr/bin/python3 "$here/sweep.py" "${mode[@]}" --out "$out" 2>&1 | tee "$out/sweep.log"
status=${PIPESTATUS[0]}
set -e
/usr/bin/python3 "$here/plot.py" --out "$out"
[ "$status" -eq 0 ] || echo "run.sh: sweep reported defects (status $status); see $out/crashes.txt" >&2
exit "$status"
