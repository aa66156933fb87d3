#!/usr/bin/env bash
# Regenerates every figure (and small table) in paper/ from the experiments' outputs; runs no
# simulation. Each experiment's out/ must exist: run its run.sh first (full mode: the plot
# scripts of 04-07 refuse to copy quick-mode data into paper/).
#   paper/make_figures.sh
# Calls the plot script of every numbered experiment that has one (experiments/01_* to 11_*; 00
# is the main job, not a figure of the report): `plot.py --out DIR/out --paper`, which redraws the figures
# from out/ and copies them to paper/figures/ (and summary tables to paper/data/); a plot.py
# without those options is called as `plot.py` from its folder (the convention: it reads out/).
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
status=0
shopt -s nullglob
for dir in "$root"/experiments/[0-9][0-9]_*/; do
  dir=${dir%/}
  name=${dir#$root/}
  [ "$name" = experiments/00_drop ] && continue
  if [ ! -f "$dir/plot.py" ]; then
    echo "make_figures: skip $name: no plot.py"
    continue
  fi
  if [ ! -d "$dir/out" ]; then
    echo "make_figures: skip $name: no out/ (run its run.sh first)"
    continue
  fi
  if grep -q -- "--paper" "$dir/plot.py"; then
    echo "make_figures: $name/plot.py --out $name/out --paper"
    (cd "$dir" && /usr/bin/python3 plot.py --out "$dir/out" --paper >/dev/null) \
      || { echo "make_figures: FAILED $name" >&2; status=1; }
  else
    echo "make_figures: $name/plot.py"
    (cd "$dir" && /usr/bin/python3 plot.py >/dev/null) || { echo "make_figures: FAILED $name" >&2; status=1; }
  fi
done
echo "make_figures: figures in paper/figures:"
ls -1 "$root/paper/figures" 2>/dev/null | sed 's/^/  /'
exit $status
