#!/usr/bin/env bash
# SPHERIC benchmark test 2 (Kleefsman et al. 2005): the 3-D dam break onto a box, pressure probe P1
# against the experiment (sweep.py), then the table and the figure (plot.py). paper/spheric2.md
# reports the full run.
#   experiments/13_spheric2/run.sh [--quick]
# Full: dx = 0.04 m with both wall models to t = 6 s (about 5 and 15 minutes on one core) and
# dx = 0.02 m with Lennard-Jones walls to t = 1 s (about an hour); --quick (CI): dx = 0.1 m to
# t = 1 s, seconds. Outputs go to out/ (gitignored), or to $OUT. The binary is
# build/release/molsph unless $MOLSPH names another.
# Exit status: 0, 3 when a run crashed (see out/crashes.txt), 2 without a binary.
exec bash "$(dirname "$0")/../lib/run_sweep.sh" "$(dirname "$0")" "$@"
