#!/usr/bin/env bash
# The paper's Figure 2: dam break with a slope downstream, particle snapshots for every
# formulation (see README.md).
#   experiments/03_figure2_slope/run.sh [--quick]
# --quick: dx = 0.05 to T = 6, for CI. Outputs go to out/ (gitignored), or to $OUT. The binary is
# build/release/molsph unless $MOLSPH names another.
# Exit status: 0, or 3 when a run crashed, wrote a non-finite value or finished ok with a particle
# through a wall (see out/crashes.txt), or 2 without a binary.
exec bash "$(dirname "$0")/../lib/run_sweep.sh" "$(dirname "$0")" "$@"
