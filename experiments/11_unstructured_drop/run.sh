#!/usr/bin/env bash
# The drop on the paper's "unstructured" particles: the three formulations on rings, the square
# lattice and the jittered lattice (three seeds), 1308 particles (sweep.py), then the table and
# the bar chart (plot.py). paper/unstructured_drop.md reports the full run.
#   experiments/11_unstructured_drop/run.sh [--quick]
# Full: a few minutes; --quick (CI): 300 particles, one seed, under a minute. Outputs go to
# out/ (gitignored), or to $OUT. The binary is build/release/molsph unless $MOLSPH names another.
# Exit status: 0, 3 when a run crashed (see out/crashes.txt), 2 without a binary.
exec bash "$(dirname "$0")/../lib/run_sweep.sh" "$(dirname "$0")" "$@"
