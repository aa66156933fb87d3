#!/usr/bin/env bash
# Density diffusion on and off (paper/density_diffusion.md).
#   experiments/10_density_diffusion/run.sh [--quick]
# Full: about 40 min on the shared 2-core machine (the dam breaks to t = 8 s); --quick (CI):
# under a minute. Outputs go to out/ (gitignored), or to $OUT; the paper's tables are
# paper/data/density_diffusion_{drop,dam}.csv, copied from a full run's out/results_*.csv.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
export MOLSPH=${MOLSPH:-$here/../../build/release/molsph}
[ -x "$MOLSPH" ] || { echo "run.sh: no molsph binary at $MOLSPH (build first: cmake --workflow --preset release)" >&2; exit 2; }
exec /usr/bin/python3 "$here/sweep.py" "$@" --out "${OUT:-$here/out}"
