#!/usr/bin/env bash
# The common driver of the sweep experiments (01-07): runs EXPERIMENT_DIR/sweep.py (molsph
# one process at a time), then EXPERIMENT_DIR/plot.py, then each further script named by
# --then (in the same mode, writing to the same folder; its log is out/SCRIPT.log). Called by
# each experiment's run.sh as
#   bash experiments/lib/run_sweep.sh EXPERIMENT_DIR [--quick] [--then SCRIPT.py ...]
# Exit status: the sweep's when it reported defects (3) or found no binary (2), otherwise the
# first failing --then script's, otherwise 0.
here=$(cd "$1" && pwd)
shift
set -euo pipefail
root=$(cd "$here/../.." && pwd)
export MOLSPH=${MOLSPH:-$root/build/release/molsph}
out=${OUT:-$here/out}
[ -x "$MOLSPH" ] || { echo "run.sh: no molsph binary at $MOLSPH (build first: cmake --workflow --preset release)" >&2; exit 2; }
mode=()
then_scripts=()
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) mode=(--quick) ;;
    --then) [ $# -ge 2 ] || { echo "run.sh: --then needs a script name" >&2; exit 2; }
            then_scripts+=("$2"); shift ;;
    *) echo "run.sh: unknown argument $1 (only --quick)" >&2; exit 2 ;;
  esac
  shift
done
mkdir -p "$out"
set +e
/usr/bin/python3 "$here/sweep.py" "${mode[@]}" --out "$out" 2>&1 | tee "$out/sweep.log"
status=${PIPESTATUS[0]}
set -e
/usr/bin/python3 "$here/plot.py" --out "$out"
[ "$status" -eq 0 ] || echo "run.sh: sweep reported defects (status $status); see $out/crashes.txt" >&2
then_status=0
for script in "${then_scripts[@]}"; do
  set +e
  /usr/bin/python3 "$here/$script" "${mode[@]}" --out "$out" 2>&1 | tee "$out/${script%.py}.log"
  s=${PIPESTATUS[0]}
  set -e
  if [ "$s" -ne 0 ]; then
    echo "run.sh: $script exited $s" >&2
    [ "$then_status" -eq 0 ] && then_status=$s
  fi
done
[ "$status" -ne 0 ] && exit "$status"
exit "$then_status"
