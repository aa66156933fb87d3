#!/usr/bin/env bash
# Dam-break validation against Martin and Moyce (1952): every formulation `molsph list` reports,
# three particle spacings, tables and figures under out/ (see README.md).
#   experiments/02_dam_break_validation/run.sh [--quick]
# --quick: two coarse spacings to T = 4, for CI (about a minute). Outputs go to out/ (gitignored),
# or to $OUT. The binary is build/release/molsph unless $MOLSPH names another.
# Exit status: 0, or 3 when a run crashed, wrote a non-finite value or finished ok with a particle
# outside the walls (see out/crashes.txt), or 2 without a binary.
exec bash "$(dirname "$0")/../lib/run_sweep.sh" "$(dirname "$0")" "$@"
