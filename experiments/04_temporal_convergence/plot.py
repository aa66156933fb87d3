"""Measured orders and convergence plots from OUT/temporal.csv (written by sweep.py).

Fits, per scene, formulation, variant and integrator, the slope of log(err) against log(dt) over
the points whose error is above FIT_FACTOR times the reference floor (the distance between the
rtol 1e-13 and 1e-14 references), and the slope of the finest such pair alone.

usage: /usr/bin/python3 plot.py [--out DIR] [--paper]
  writes DIR/orders.csv, DIR/orders.md, DIR/temporal_<scene>.png, DIR/temporal_smoothness.png;
  --paper also copies the figures to paper/figures/ and the table to paper/data/ (full-mode data only)
"""
from __future__ import annotations

import argparse
import math
import shutil
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "lib"))
import molsphexp as mx  # noqa: E402

FIT_FACTOR = 3.0
PAPER = HERE.parents[1] / "paper"


def _orders(dts, errs, floor):
    """(least-squares slope over >= 3 points above the threshold, points, first-pair and
    last-pair slopes over >= 2 such points); NaN where there are too few."""
    thr = FIT_FACTOR * floor if math.isfinite(floor) else 0.0
    slope, n = mx.fit_order(dts, errs, thr)
    if n < 3:
        slope = math.nan
    valid = [(d, e) for d, e in zip(dts, errs) if math.isfinite(e) and e > thr]
    pair = (lambda a, b: math.log(a[1] / b[1]) / math.log(a[0] / b[0]))
    first = pair(valid[0], valid[1]) if len(valid) >= 2 else math.nan
    last = pair(valid[-2], valid[-1]) if len(valid) >= 2 else math.nan
    return slope, n, first, last


def fits(rows, refs):
    groups = defaultdict(list)
    for r in rows:
        groups[(r["scene"], r["formulation"], r["variant"], r["integrator"])].append(r)
    floors = {(r["scene"], r["formulation"], r["variant"]): r for r in refs if r["floor_err"] != ""}
    out = []
    for (scene, form, variant, name), g in groups.items():
        g.sort(key=lambda r: -mx.fnum(r["dt"]))
        dts = [mx.fnum(r["dt"]) for r in g]
        errs = [mx.fnum(r["err"]) for r in g]
        fl = floors.get((scene, form, variant), {})
        floor = mx.fnum(fl.get("floor_err", g[0]["ref_floor"]))
        slope, n, first, last = _orders(dts, errs, floor)
        sx, _, _, lx = _orders(dts, [mx.fnum(r["err_x"]) for r in g], mx.fnum(fl.get("floor_err_x")))
        sv, _, _, lv = _orders(dts, [mx.fnum(r["err_v"]) for r in g], mx.fnum(fl.get("floor_err_v")))
        failed = [f"{d:.3g}" for d, r in zip(dts, g) if r["status"] != "ok"]
        out.append({"scene": scene, "formulation": form, "variant": variant, "integrator": name,
                    "theoretical_order": int(g[0]["theoretical_order"]), "fit_order": slope, "points": n,
                    "first_pair_order": first, "last_pair_order": last, "fit_order_x": sx, "last_pair_order_x": lx,
                    "fit_order_v": sv, "last_pair_order_v": lv,
                    "dt_max": dts[0], "dt_min": dts[-1], "err_at_dt_max": errs[0], "ref_floor": floor,
                    "failed_dt": " ".join(failed)})
    return out


def fmt_order(x):
    return "-" if not math.isfinite(x) else f"{x:.2f}"


def order_markdown(table, scenes, forms):
    by = {(t["scene"], t["formulation"], t["integrator"]): t for t in table if t["variant"] == "default"}
    names = []
    for t in table:
        if t["variant"] == "default" and t["integrator"] not in names:
            names.append(t["integrator"])
    cols = ["integrator", "theory"] + [f"{s.replace('elliptical-', '')} {f}" for s in scenes for f in forms]
    rows = []
    for n in names:
        theo = next(t["theoretical_order"] for t in table if t["integrator"] == n)
        cells = [n, str(theo)]
        for s in scenes:
            for f in forms:
                t = by.get((s, f, n))
                if t is None:
                    cells.append("")
                    continue
                if t["points"] < 2:
                    cell = "floor"
                elif t["points"] == 2:
                    cell = f"({fmt_order(t['last_pair_order'])})"
                else:
                    cell = f"{fmt_order(t['fit_order'])} ({fmt_order(t['last_pair_order'])})"
                if t["failed_dt"]:
                    cell += " *"
                cells.append(cell)
        rows.append(cells)
    return mx.markdown_table(cols, rows)


def plot_scene(rows, refs, scene, forms, png):
    fig, axes = plt.subplots(1, len(forms), figsize=(5.2 * len(forms), 4.8), squeeze=False, sharey=True)
    names = []
    for r in rows:
        if r["integrator"] not in names:
            names.append(r["integrator"])
    cmap = plt.get_cmap("turbo")
    for ax, form in zip(axes[0], forms):
        for i, n in enumerate(names):
            g = sorted([r for r in rows if r["scene"] == scene and r["formulation"] == form and
                        r["variant"] == "default" and r["integrator"] == n], key=lambda r: mx.fnum(r["dt"]))
            if not g:
                continue
            dt = [mx.fnum(r["dt"]) for r in g]
            err = [mx.fnum(r["err"]) for r in g]
            ax.loglog(dt, err, "o-", ms=3, lw=1, color=cmap(i / max(1, len(names) - 1)),
                      label=f"{n} ({g[0]['theoretical_order']})")
        floor = [mx.fnum(r["floor_err"]) for r in refs if r["scene"] == scene and r["formulation"] == form
                 and r["variant"] == "default" and r["floor_err"] != ""]
        if floor and math.isfinite(floor[0]):
            ax.axhline(FIT_FACTOR * floor[0], color="k", ls="--", lw=0.8, label="fit threshold")
        dts = np.array([mx.fnum(r["dt"]) for r in rows if r["scene"] == scene])
        if dts.size:
            x = np.array([dts.min(), dts.max()])
            for p, ls in ((1, ":"), (2, "-."), (4, "--")):
                ax.loglog(x, 1e-3 * (x / x.max()) ** p, color="grey", ls=ls, lw=0.7)
                ax.text(x.min(), 1e-3 * (x.min() / x.max()) ** p, f" slope {p}", fontsize=7, color="grey")
        ax.set_title(f"{scene}: {form}")
        ax.set_xlabel("dt [s]")
        ax.grid(True, which="major", alpha=0.3)
    axes[0][0].set_ylabel("max-norm error of final x, v vs reference")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="center right", fontsize=7, ncol=1)
    fig.tight_layout(rect=(0, 0, 0.83, 1))
    fig.savefig(png, dpi=100)
    plt.close(fig)


def plot_smoothness(rows, refs, png):
    variants = ["default", "alpha=0", "alpha=0,wendland-c2", "av_switch=smooth-c2", "av_switch=smooth-c2,wendland-c2",
                "av_switch=smooth"]
    labels = {"default": "alpha = 0.01, cubic spline (default)", "alpha=0": "alpha = 0, cubic spline",
              "alpha=0,wendland-c2": "alpha = 0, Wendland C2",
              "av_switch=smooth-c2": "alpha = 0.01, C^2 smooth switch, cubic spline",
              "av_switch=smooth-c2,wendland-c2": "alpha = 0.01, C^2 smooth switch, Wendland C2",
              "av_switch=smooth": "alpha = 0.01, C^4 smooth switch, cubic spline"}
    methods = sorted({r["integrator"] for r in rows if r["variant"] != "default"})
    if not methods:
        return False
    fig, axes = plt.subplots(1, len(methods), figsize=(4.6 * len(methods), 4.2), squeeze=False, sharey=True)
    for ax, m in zip(axes[0], methods):
        for j, v in enumerate(variants):
            g = sorted([r for r in rows if r["scene"] == "elliptical-drop" and r["formulation"] == "standard"
                        and r["variant"] == v and r["integrator"] == m], key=lambda r: mx.fnum(r["dt"]))
            if not g:
                continue
            ax.loglog([mx.fnum(r["dt"]) for r in g], [mx.fnum(r["err"]) for r in g], "o-", color=f"C{j}",
                      label=labels[v])
            fl = [mx.fnum(r["floor_err"]) for r in refs if r["scene"] == "elliptical-drop" and
                  r["formulation"] == "standard" and r["variant"] == v and r["floor_err"] != ""]
            if fl and math.isfinite(fl[0]):
                ax.axhline(FIT_FACTOR * fl[0], color=f"C{j}", ls="--", lw=0.7)
        ax.set_title(f"drop, standard: {m} (order {g[0]['theoretical_order'] if g else '?'})")
        ax.set_xlabel("dt [s]")
        ax.grid(True, alpha=0.3)
    axes[0][0].set_ylabel("max-norm error vs reference")
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(png, dpi=100)
    plt.close(fig)
    return True


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=str(HERE / "out"))
    ap.add_argument("--paper", action="store_true")
    opt = ap.parse_args()
    out = Path(opt.out)
    rows = mx.read_csv(out / "temporal.csv")
    refs = mx.read_csv(out / "references.csv")
    if not rows:
        print("plot.py: no rows in temporal.csv", file=sys.stderr)
        return 1
    quick = any(r["mode"] == "quick" for r in rows)
    table = fits(rows, refs)
    cols = ["scene", "formulation", "variant", "integrator", "theoretical_order", "fit_order", "points",
            "first_pair_order", "last_pair_order", "fit_order_x", "last_pair_order_x", "fit_order_v",
            "last_pair_order_v", "dt_max", "dt_min", "err_at_dt_max", "ref_floor", "failed_dt"]
    mx.write_table(out / "orders.csv", cols, table)
    scenes = [s for s in ("elliptical-drop", "dam-break") if any(r["scene"] == s for r in rows)]
    forms = []
    for r in rows:
        if r["formulation"] not in forms:
            forms.append(r["formulation"])
    md = ("Cells: least-squares order over the rungs whose error exceeds 3x the reference floor "
          "(needs 3), in brackets the order of the finest such pair; 'floor': fewer than two rungs above "
          "the floor; '*': some rung failed.\n\n" + order_markdown(table, scenes, forms))
    diag = [t for t in table if t["variant"] != "default"]
    if diag:
        md += "\n\nOrder-reduction diagnosis (drop, standard):\n\n" + mx.markdown_table(
            ["variant", "integrator", "theory", "fit", "last pair"],
            [[t["variant"], t["integrator"], t["theoretical_order"], fmt_order(t["fit_order"]),
              fmt_order(t["last_pair_order"])] for t in sorted(diag, key=lambda t: (t["variant"], t["integrator"]))])
    (out / "orders.md").write_text(md + "\n")
    print(md)
    figs = []
    for s in scenes:
        png = out / f"temporal_{s}.png"
        plot_scene(rows, refs, s, forms, png)
        figs.append(png)
    if plot_smoothness(rows, refs, out / "temporal_smoothness.png"):
        figs.append(out / "temporal_smoothness.png")
    if opt.paper:
        if quick:
            print("plot.py: quick-mode data, not copied to paper/ (run run.sh without --quick)", file=sys.stderr)
            return 0
        (PAPER / "figures").mkdir(parents=True, exist_ok=True)
        for f in figs:
            shutil.copy(f, PAPER / "figures" / f.name)
        mx.write_table(PAPER / "data" / "temporal_orders.csv", cols, table)
        shutil.copy(out / "orders.md", PAPER / "data" / "temporal_orders.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
