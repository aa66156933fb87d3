#!/usr/bin/env bash
# The 3-D verification scene: the three formulations on the ellipsoidal drop at three
# resolutions against its exact solution (sweep.py), then the table, the measured convergence
# rates and the figure (plot.py). paper/ellipsoidal_drop.md reports the full run.
#   experiments/12_ellipsoidal_drop/run.sh [--quick]
# Full: about 80 minutes on one core (4000, 13500 and 32000 particles, h = 1.5 and 2 dx); --quick
# (CI): 300, 600 and 1000 particles at h = 1.5 dx, about 15 seconds. Outputs go to out/ (gitignored), or to $OUT. The binary is
# build/release/molsph unless $MOLSPH names another.
# Exit status: 0, 3 when a run crashed (see out/crashes.txt), 2 without a binary.
exec bash "$(dirname "$0")/../lib/run_sweep.sh" "$(dirname "$0")" "$@"
