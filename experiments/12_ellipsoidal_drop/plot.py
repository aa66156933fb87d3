"""Table, convergence rates and figure of the ellipsoidal drop, from OUT/runs.csv and
OUT/timeseries.csv (sweep.py).

usage: /usr/bin/python3 plot.py [--out DIR] [--paper]
  writes DIR/summary.md (the table and the fitted rates), DIR/summary.csv (the table's numbers) and
  DIR/ellipsoidal_drop.png (left, middle: largest semi-axis error over the run against dx from the
  moments and the extreme particles, per formulation and h; right: both errors against time at the
  finest resolution, h = 1.5 dx);
  --paper copies the PNG to paper/figures/ and summary.csv to paper/data/ellipsoidal_drop.csv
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
MEASURES = [("max_axes_error", "moments"), ("max_axes_extent_error", "extreme particles")]
TABLE_COLUMNS = ["formulation", "h_factor", "particles", "dx", "status", "max_axes_error", "axes_error", "max_axes_extent_error",
                 "axes_extent_error", "max_abc_error", "max_abc_extent_error", "steps", "wall_seconds"]


def pct(x):
    """Percent, 3 significant digits (the report quotes these)."""
    v = mx.fnum(x)
    return "-" if math.isnan(v) else f"{100 * v:.3g}"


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
    table = [{k: r.get(k, "") for k in TABLE_COLUMNS} for r in runs]
    mx.write_table(out / "summary.csv", TABLE_COLUMNS, table)
    targets = sorted({int(r["target_particles"]) for r in runs})
    hs = sorted({mx.fnum(r["h_factor"]) for r in runs})

    def series_of(form, hf):
        return sorted([r for r in runs if r["formulation"] == form and mx.fnum(r["h_factor"]) == hf
                       and r["status"] == "ok"], key=lambda r: mx.fnum(r["dx"]))

    lines = ["# The ellipsoidal drop: every formulation against the exact semi-axes", "",
             "Largest relative error of the three semi-axes, per cent: the largest over the run (100 outputs) and at",
             "t_end, from the second moments and from the extreme particles; the largest |abc - 1| over the run from",
             "both. Each formulation at its default step (modified Euler); h = h_factor dx.", "",
             mx.markdown_table(["formulation", "h/dx", "N", "dx", "status", "max err (moments)", "err t_end (moments)",
                                "max err (extreme)", "err t_end (extreme)", "max abs(abc-1) (moments)",
                                "max abs(abc-1) (extreme)", "steps", "wall s"],
                               [[t["formulation"], t["h_factor"], t["particles"], f"{mx.fnum(t['dx']):.4f}",
                                 t["status"], pct(t["max_axes_error"]), pct(t["axes_error"]),
                                 pct(t["max_axes_extent_error"]), pct(t["axes_extent_error"]),
                                 pct(t["max_abc_error"]), pct(t["max_abc_extent_error"]), t["steps"],
                                 f"{mx.fnum(t['wall_seconds']):.1f}"] for t in table]),
             "", "## Measured convergence rates (slope of log error against log dx)", "",
             "Least squares over the three resolutions, and between the two finest alone (the data support a rate",
             "only where both agree).", ""]
    rate_rows = []
    for hf in hs:
        for form in FORMS:
            rows = series_of(form, hf)
            for key, measure in MEASURES:
                dxs = [mx.fnum(r["dx"]) for r in rows]
                errs = [mx.fnum(r[key]) for r in rows]
                fit, used = mx.fit_order(dxs, errs)
                fine, _ = mx.fit_order(dxs[:2], errs[:2])
                rate_rows.append([form, f"{hf:g}", measure, used, f"{fit:.2f}", f"{fine:.2f}"])
    lines.append(mx.markdown_table(["formulation", "h/dx", "measure", "points", "rate (fit)", "rate (two finest)"],
                                   rate_rows))
    lines += ["", "## Ranking at each resolution (largest error over the run, moments)", ""]
    rank_rows = []
    for hf in hs:
        for n in targets:
            by = {r["formulation"]: mx.fnum(r["max_axes_error"]) for r in runs
                  if int(r["target_particles"]) == n and mx.fnum(r["h_factor"]) == hf and r["status"] == "ok"}
            if set(by) != set(FORMS):
                rank_rows.append([f"{hf:g}", n, "not every run ok", "-", "-"])
                continue
            order = sorted(FORMS, key=lambda f: by[f])
            rank_rows.append([f"{hf:g}", n, " < ".join(order), f"{by['standard'] / by['corrected']:.3g}",
                              f"{by['standard'] / by['standard-corrected']:.3g}"])
    lines.append(mx.markdown_table(["h/dx", "target N", "order (smallest first)", "standard / corrected",
                                    "standard / standard-corrected"], rank_rows))
    (out / "summary.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))

    fig, axes = plt.subplots(1, 3, figsize=(16, 4.8))
    styles = {1.5: "-o", 2.0: "--s"}
    for col, (key, measure) in enumerate(MEASURES):
        ax = axes[col]
        for hf in hs:
            for form in FORMS:
                rows = series_of(form, hf)
                ax.loglog([mx.fnum(r["dx"]) for r in rows], [100 * mx.fnum(r[key]) for r in rows],
                          styles.get(hf, ":^"), color=COLOURS[form], label=f"{form}, h = {hf:g} dx")
        ax.set_xlabel("lattice spacing dx")
        ax.set_ylabel("largest semi-axis error over the run [%]")
        ax.set_title(f"semi-axes from the {measure}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    ax = axes[2]
    series = mx.read_csv(out / "timeseries.csv")
    finest = max(targets)
    for form in FORMS:
        label = f"{form}_N{finest}"
        pts = [(mx.fnum(s["t"]), mx.fnum(s["axes_error"]), mx.fnum(s["axes_extent_error"])) for s in series
               if s["label"] == label]
        if pts:
            ax.semilogy([1e3 * p[0] for p in pts], [max(100 * p[1], 1e-5) for p in pts], "-", color=COLOURS[form],
                        label=f"{form} (moments)")
            ax.semilogy([1e3 * p[0] for p in pts], [max(100 * p[2], 1e-5) for p in pts], "--", color=COLOURS[form],
                        label=f"{form} (extreme)")
    ax.set_xlabel("t [ms]")
    ax.set_ylabel("semi-axis error [%]")
    ax.set_title(f"target {finest} particles, h = 1.5 dx")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.suptitle("Ellipsoidal drop (3-D), v0 = 100 (-x/2, -y/2, z) 1/s, modified Euler at each formulation's "
                 "default step")
    fig.tight_layout()
    png = out / "ellipsoidal_drop.png"
    fig.savefig(png, dpi=110)
    plt.close(fig)
    if a.paper and finest != 32000:
        print("plot.py: --paper copies full-mode data only (this is a --quick run); nothing copied", file=sys.stderr)
        return 1
    if a.paper:
        (PAPER / "figures").mkdir(exist_ok=True)
        shutil.copy(png, PAPER / "figures" / png.name)
        shutil.copy(out / "summary.csv", PAPER / "data" / "ellipsoidal_drop.csv")
    return 0


if __name__ == "__main__":
    sys.exit(main())
