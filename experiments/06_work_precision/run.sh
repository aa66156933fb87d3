#!/usr/bin/env bash
# Runs this experiment's sweep (molsph one process at a time), then its plot/analysis script, then
# smooth_switch.py (the work-precision of standard SPH with the sharp and the smooth viscosity
# switch, and the crossover tolerance at which a high-order adaptive method beats the paper's
# scheme; issue 13 item 3).
#   experiments/06_work_precision/run.sh [--quick]
# --quick: the CI variant, a few small runs (under ~2 minutes). Outputs go to out/ (gitignored),
# or to $OUT. The binary is build/release/molsph unless $MOLSPH names another.
# Exit status: 0, or 3 when a run crashed (exit code other than 0/1/2, no summary.json, or NaN
# in the outputs of an ok run: see out/crashes.txt, out/crashes_switch.txt), or 2 without a binary.
here=$(cd "$(dirname "$0")" && pwd)
set +e
bash "$here/../lib/run_sweep.sh" "$here" "$@"
status=$?
[ "$status" -eq 2 ] && exit 2
root=$(cd "$here/../.." && pwd)
mode=()
[ "${1:-}" = "--quick" ] && mode=(--quick)
MOLSPH=${MOLSPH:-$root/build/release/molsph} /usr/bin/python3 "$here/smooth_switch.py" "${mode[@]}" --out "${OUT:-$here/out}" 2>&1 |
  tee "${OUT:-$here/out}/smooth_switch.log"
switch_status=${PIPESTATUS[0]}
[ "$status" -ne 0 ] && exit "$status"
exit "$switch_status"
