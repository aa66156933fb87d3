#!/usr/bin/env bash
# Runs this experiment's sweep (molsph one process at a time), then its plot/analysis script, then
# ramp_order.py (the orders of rk4, Dormand-Prince and Verner with the C^2 and the C^4 smooth
# viscosity switch on three kernels; issue 13 item 3).
#   experiments/04_temporal_convergence/run.sh [--quick]
# --quick: the CI variant, a few small runs (under ~2 minutes). Outputs go to out/ (gitignored),
# or to $OUT. The binary is build/release/molsph unless $MOLSPH names another.
# Exit status: 0, or 3 when a run crashed (exit code other than 0/1/2, no summary.json, or NaN
# in the outputs of an ok run: see out/crashes.txt), 1 when ramp_order.py failed, or 2 without a binary.
exec bash "$(dirname "$0")/../lib/run_sweep.sh" "$(dirname "$0")" "$@" --then ramp_order.py
