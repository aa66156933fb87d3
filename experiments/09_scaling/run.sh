#!/usr/bin/env bash
# Performance and scaling (issue 6, "Speed"): runs molsph_benchmark (pair interactions per
# second, particle-steps per second, 2-thread efficiency, time per step against N from 1e3 to
# 1e6 with its log-log slope, the effect of the particle numbering, bytes per particle) for the
# drop and the dam break, every formulation, both neighbour searches; writes the CSVs and the
# log into out/ and plots out/scaling.png, out/order.png. --quick (CI): N up to 1.6e4, under a
# minute; then three_d.py (3-D: the ellipsoidal drop from 1e4 to 1e6 particles and SPHERIC test 2
# at dx 0.04-0.01, out/three_d.csv) and resort.py (a shuffled start with and without re-numbering
# during the run, out/resort.csv) and ranks.py (runs on 2 MPI ranks against one process and 2
# threads, strong and weak, out/ranks.csv). The full run takes about 25 minutes on 2 cores.
#   experiments/09_scaling/run.sh [--quick]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bench=${MOLSPH_BENCHMARK:-$root/build/release/molsph_benchmark}
out=${OUT:-$here/out}
[ -x "$bench" ] || { echo "run.sh: no benchmark binary at $bench (build first: cmake --workflow --preset release)" >&2; exit 2; }
mode=()
for arg in "$@"; do
  case "$arg" in
    --quick) mode=(--quick) ;;
    *) echo "run.sh: unknown argument $arg (only --quick)" >&2; exit 2 ;;
  esac
done
mkdir -p "$out"
{
  echo "# $(date -u +%Y-%m-%dT%H:%M:%SZ) $(uname -n) cores=$(nproc) commit=$(git -C "$root" rev-parse --short=12 HEAD 2>/dev/null || echo unknown)"
  echo "# $bench --out $out ${mode[*]}"
} > "$out/benchmark.log"
"$bench" --out "$out" "${mode[@]}" 2>&1 | tee -a "$out/benchmark.log"
/usr/bin/python3 "$here/plot.py" --out "$out"
# The roofline reading of standard SPH's loops (issue 13 item 5): counted flops and bytes a pair
# against the FP64 peak, the calibration loop and a measured triad (out/roofline.csv, .png).
/usr/bin/python3 "$here/roofline.py" --out "$out" | tee "$out/roofline.log"
# 3-D (issue 14): pairs per second, cost per step against N, bytes per particle, through molsph.
MOLSPH=${MOLSPH:-$root/build/release/molsph} /usr/bin/python3 "$here/three_d.py" --out "$out" "${mode[@]}" 2>&1 |
  tee "$out/three_d.log"
# Particles kept in order during a run (issue 13 item 2): a shuffled start with and without
# resort_every, and the dam break with it, through molsph (out/resort.csv).
MOLSPH=${MOLSPH:-$root/build/release/molsph} /usr/bin/python3 "$here/resort.py" --out "$out" "${mode[@]}" 2>&1 |
  tee "$out/resort.log"
# Runs on MPI ranks (issue 15, first stage): strong and weak scaling on 2 loopback ranks, the
# communication per evaluation and the halo (out/ranks.csv); says so and measures nothing
# without mpirun.
MOLSPH=${MOLSPH:-$root/build/release/molsph} /usr/bin/python3 "$here/ranks.py" --out "$out" "${mode[@]}" 2>&1 |
  tee "$out/ranks.log"
