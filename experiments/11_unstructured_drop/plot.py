"""Table, ranking and figure of the drop on rings, lattice and jittered lattice, from
OUT/runs.csv and OUT/timeseries.csv (sweep.py).

usage: /usr/bin/python3 plot.py [--out DIR] [--paper]
  writes DIR/summary.md (the table and the ranking per layout), DIR/summary.csv (the table's
  numbers) and DIR/unstructured_drop.png (top: largest error of a over the run per formulation
  and layout, both measures; bottom: both errors of a against time on the jittered layout, seed 1);
  --paper copies the PNG to paper/figures/ and summary.csv to paper/data/unstructured_drop.csv
  (full-mode data only)
"""
from __future__ import annotations

import argparse
import math
import shutil
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "lib"))
import molsphexp as mx  # noqa: E402

PAPER = HERE.parents[1] / "paper"
FORMS = ["standard", "corrected", "standard-corrected"]
COLOURS = {"standard": "tab:red", "corrected": "tab:blue", "standard-corrected": "tab:green"}
MEASURES = [("max_a_error", "a_error", "moments"), ("max_a_extent_error", "a_extent_error", "extreme particles")]
TABLE_COLUMNS = ["formulation", "layout", "particles", "status", "max_a_error", "a_error", "max_a_extent_error",
                 "a_extent_error", "max_ab_error", "max_ab_extent_error", "steps"]


def layout_name(r):
    return r["layout_kind"] + (f" seed {r['seed']}" if r["seed"] else "")


def pct(x):
    """Percent, 3 significant digits (the report quotes these)."""
    v = mx.fnum(x)
    return "-" if math.isnan(v) else f"{100 * v:.3g}"


def ranking(rows, key):
    """Per layout: the formulations in order of `key` (smallest first), whether the paper's
    ranking corrected < standard-corrected < standard holds, and standard's value over each
    corrected formulation's."""
    by = {r["formulation"]: mx.fnum(r[key]) for r in rows if r["status"] == "ok"}
    if set(by) != set(FORMS):
        return None
    order = sorted(FORMS, key=lambda f: by[f])
    return {"order": order, "holds": order == ["corrected", "standard-corrected", "standard"],
            "std_over_corr": by["standard"] / by["corrected"],
            "std_over_stdcorr": by["standard"] / by["standard-corrected"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=HERE / "out")
    ap.add_argument("--paper", action="store_true", help="copy the figure and table into paper/")
    a = ap.parse_args()
    out = a.out
    runs = mx.read_csv(out / "runs.csv")
    if not runs:
        print("plot.py: no runs in runs.csv", file=sys.stderr)
        return 1
    layouts = []
    for r in runs:
        if layout_name(r) not in layouts:
            layouts.append(layout_name(r))

    table = []
    for r in runs:
        table.append({"formulation": r["formulation"], "layout": layout_name(r), "particles": r["particles"],
                      "status": r["status"], **{k: r[k] for k in TABLE_COLUMNS[4:]}})
    mx.write_table(out / "summary.csv", TABLE_COLUMNS, table)

    lines = [f"# The drop on rings, lattice and jittered lattice (target {runs[0]['target_particles']} particles)", "",
             "Errors of the semi-axis a against the exact solution, per cent: the largest over the run and at t_end,",
             "from the second moments (max_a_error, a_error) and the extreme particles (max_a_extent_error,",
             "a_extent_error); the largest |ab - 1| over the run from both. Each formulation at its default step.", "",
             mx.markdown_table(["formulation", "layout", "N", "status", "max a err (moments)", "a err t_end (moments)",
                                "max a err (extreme)", "a err t_end (extreme)", "max abs(ab-1) (moments)",
                                "max abs(ab-1) (extreme)", "steps"],
                               [[t["formulation"], t["layout"], t["particles"], t["status"], pct(t["max_a_error"]),
                                 pct(t["a_error"]), pct(t["max_a_extent_error"]), pct(t["a_extent_error"]),
                                 pct(t["max_ab_error"]), pct(t["max_ab_extent_error"]), t["steps"]] for t in table]),
             "", "## Ranking by the largest error of a over the run", ""]
    rank_rows = []
    for lay in layouts:
        rows = [r for r in runs if layout_name(r) == lay]
        for key, _, measure in MEASURES:
            k = ranking(rows, key)
            if k is None:
                rank_rows.append([lay, measure, "not every run ok", "-", "-", "-"])
                continue
            rank_rows.append([lay, measure, " < ".join(k["order"]), "yes" if k["holds"] else "no",
                              f"{k['std_over_corr']:.3g}", f"{k['std_over_stdcorr']:.3g}"])
    lines.append(mx.markdown_table(["layout", "measure", "order (smallest first)",
                                    "corrected < standard-corrected < standard", "standard / corrected",
                                    "standard / standard-corrected"], rank_rows))
    (out / "summary.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))

    fig, axes = plt.subplots(2, 2, figsize=(12, 8))
    width = 0.27
    for col, (key, _, measure) in enumerate(MEASURES):
        ax = axes[0, col]
        for k, form in enumerate(FORMS):
            vals = []
            for lay in layouts:
                r = next((r for r in runs if layout_name(r) == lay and r["formulation"] == form), None)
                vals.append(100 * mx.fnum(r[key]) if r and r["status"] == "ok" else math.nan)
            ax.bar([i + (k - 1) * width for i in range(len(layouts))], vals, width, color=COLOURS[form], label=form)
        ax.set_xticks(range(len(layouts)), layouts, rotation=20)
        ax.set_yscale("log")
        ax.set_ylabel("largest error of a over the run [%]")
        ax.set_title(f"a from the {measure}")
        ax.grid(True, axis="y", which="both", alpha=0.3)
        ax.legend(fontsize=8)
    series = mx.read_csv(out / "timeseries.csv")
    for col, (_, skey, measure) in enumerate(MEASURES):
        ax = axes[1, col]
        for form in FORMS:
            pts = [(mx.fnum(s["t"]), mx.fnum(s[skey])) for s in series
                   if s["formulation"] == form and s["layout_kind"] == "jittered" and s["seed"] == "1"]
            if pts:
                ax.semilogy([1e3 * p[0] for p in pts], [max(100 * p[1], 1e-5) for p in pts], color=COLOURS[form],
                            label=form)
        ax.set_xlabel("t [ms]")
        ax.set_ylabel("error of a [%]")
        ax.set_title(f"jittered, seed 1: a from the {measure}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"Elliptical drop, {runs[0]['target_particles']} particles (target), modified Euler at each "
                 "formulation's default step")
    fig.tight_layout()
    png = out / "unstructured_drop.png"
    fig.savefig(png, dpi=110)
    plt.close(fig)
    if a.paper and runs[0]["target_particles"] != "1308":
        print("plot.py: --paper copies full-mode data only (this is a --quick run); nothing copied", file=sys.stderr)
        return 1
    if a.paper:
        (PAPER / "figures").mkdir(exist_ok=True)
        shutil.copy(png, PAPER / "figures" / png.name)
        shutil.copy(out / "summary.csv", PAPER / "data" / "unstructured_drop.csv")
    return 0


if __name__ == "__main__":
    sys.exit(main())
