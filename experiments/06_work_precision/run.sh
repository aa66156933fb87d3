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
exec bash "$(dirname "$0")/../lib/run_sweep.sh" "$(dirname "$0")" "$@" --then smooth_switch.py
