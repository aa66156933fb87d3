"""Spatial convergence rates and plot from OUT/spatial.csv (written by sweep.py).

Fits err ~ dx^p (dx = sqrt(pi / N), the mean spacing; h = 1.3 dx) by least squares over all
resolutions that reached the time of the measure and over the finest three of those, for
a_error, ab_error, max_ab_error, a_extent_error at t_end and at the comparison time, CFL 0.3.

usage: /usr/bin/python3 plot.py [--out DIR] [--paper]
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
PAPER_T = 0.008
MEASURES = [("a_error", "|a - a_exact| / a_exact at t = 0.008 s"), ("ab_error", "|ab - 1| at t = 0.008 s"),
            ("max_ab_error", "max over t <= 0.008 s of |ab - 1|"),
            ("a_extent_error", "a from the extent, rel. error, t = 0.008 s"),
            ("a_error_at_t_compare", "|a - a_exact| / a_exact at t_compare"),
            ("ab_error_at_t_compare", "|ab - 1| at t_compare"),
            ("max_ab_error_to_t_compare", "max over t <= t_compare of |ab - 1|")]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=str(HERE / "out"))
    ap.add_argument("--paper", action="store_true")
    opt = ap.parse_args()
    out = Path(opt.out)
    rows = mx.read_csv(out / "spatial.csv")
    if not rows:
        print("plot.py: no rows", file=sys.stderr)
        return 1
    quick = any(r["mode"] == "quick" for r in rows)
    forms = []
    for r in rows:
        if r["formulation"] not in forms:
            forms.append(r["formulation"])
    # one row per formulation, CFL number and resolution: the longest run (a probe to 0.008 s that
    # failed is superseded by the run to the comparison time)
    best = {}
    for r in rows:
        key = (r["formulation"], mx.fnum(r["cfl"]), r["target_particles"])
        if key not in best or (r["status"] == "ok" and best[key]["status"] != "ok"):
            best[key] = r
    main_rows = list(best.values())
    t_compare = next((mx.fnum(r["t_compare"]) for r in rows), math.nan)
    series = []  # (formulation, cfl) with at least three resolutions
    for f in forms:
        for c in sorted({mx.fnum(r["cfl"]) for r in main_rows if r["formulation"] == f}, reverse=True):
            if sum(1 for r in main_rows if r["formulation"] == f and mx.fnum(r["cfl"]) == c) >= 3:
                series.append((f, c))

    def counts(r, key):  # measures at t_end count only for runs to the paper's end time
        return "compare" in key or (r["status"] == "ok" and abs(mx.fnum(r["t_end"]) - PAPER_T) < 1e-12)

    measures = MEASURES if t_compare < PAPER_T - 1e-12 else MEASURES[:4]  # at t_end = t_compare: no duplicates
    rates = []
    for f, c in series:
        g = sorted([r for r in main_rows if r["formulation"] == f and mx.fnum(r["cfl"]) == c],
                   key=lambda r: mx.fnum(r["particles"]))
        dx = [mx.fnum(r["dx_mean"]) for r in g]
        for key, _ in measures:
            e = [mx.fnum(r[key]) if counts(r, key) else math.nan for r in g]
            p_all, n_all = mx.fit_order(dx, e)
            valid = [(x, y) for x, y in zip(dx, e) if math.isfinite(y) and y > 0]
            p_fine, n_fine = mx.fit_order([v[0] for v in valid[-3:]], [v[1] for v in valid[-3:]])
            rates.append({"formulation": f, "cfl": c, "measure": key, "rate_all": p_all, "points_all": n_all,
                          "rate_finest3": p_fine, "points_finest3": n_fine,
                          "particles": " ".join(str(int(mx.fnum(r["particles"]))) if r["particles"] else "?" for r in g),
                          "errors": " ".join(f"{x:.3g}" for x in e),
                          "failed": " ".join(f"{r['target_particles']}:{r['status']}" for r in g if r["status"] != "ok")})
    cols = ["formulation", "cfl", "measure", "rate_all", "points_all", "rate_finest3", "points_finest3", "particles",
            "errors", "failed"]
    mx.write_table(out / "rates.csv", cols, rates)
    # the table of errors per resolution
    table_rows = []
    for r in sorted(rows, key=lambda r: (forms.index(r["formulation"]), mx.fnum(r["cfl"]) != 0.3,
                                         mx.fnum(r["particles"]))):
        table_rows.append([r["formulation"], r["particles"], r["cfl"], r["t_end"], f"{mx.fnum(r['t_reached']):.4g}",
                           r["status"], f"{mx.fnum(r['a_error']):.3e}",
                           f"{mx.fnum(r['ab_error']):.3e}", f"{mx.fnum(r['max_ab_error']):.3e}",
                           f"{mx.fnum(r['a_extent_error']):.3e}", f"{mx.fnum(r['a_error_at_t_compare']):.3e}",
                           f"{mx.fnum(r['ab_error_at_t_compare']):.3e}", r["steps"],
                           f"{mx.fnum(r['wall_seconds']):.1f}"])
    md = (f"Comparison time t_compare = {t_compare:g} s.\n\n" +
          mx.markdown_table(["formulation", "N", "CFL", "t_end", "t reached", "status", "a_error", "ab_error",
                             "max_ab_error", "a_extent_error", "a_error(t_compare)", "ab_error(t_compare)",
                             "steps", "wall s"], table_rows))
    md += "\n\nRates p in err ~ dx^p (least squares; all resolutions / finest three):\n\n" + mx.markdown_table(
        ["formulation", "CFL", "measure", "p (all; points)", "p (finest 3)"],
        [[r["formulation"], r["cfl"], r["measure"], f"{r['rate_all']:.2f} ({r['points_all']})",
          f"{r['rate_finest3']:.2f}"] for r in rates])
    (out / "spatial.md").write_text(md + "\n")
    print(md)
    nrow = 2 if len(measures) > 4 else 1
    fig, axes = plt.subplots(nrow, 4, figsize=(17, 4.2 * nrow + 0.4), squeeze=False)
    flat = [a for row in axes for a in row]
    for a in flat[len(measures):]:
        a.axis("off")
    for ax, (key, label) in zip(flat, measures):
        label = label.replace("t_compare", f"t = {t_compare:g} s")
        for f, c in series:
            i = forms.index(f)
            g = sorted([r for r in main_rows if r["formulation"] == f and mx.fnum(r["cfl"]) == c and
                        math.isfinite(mx.fnum(r[key])) and counts(r, key)], key=lambda r: mx.fnum(r["particles"]))
            if not g:
                continue
            rate = next(x["rate_all"] for x in rates if x["formulation"] == f and x["cfl"] == c and x["measure"] == key)
            ax.loglog([mx.fnum(r["dx_mean"]) for r in g], [mx.fnum(r[key]) for r in g], "o-" if c == 0.3 else "x--",
                      color=f"C{i}", label=f"{f}, CFL {c:g} (p = {rate:.2f})")
        for r in main_rows:  # single runs off the series (the CFL 0.1 control where no series was needed)
            f, c = r["formulation"], mx.fnum(r["cfl"])
            if (f, c) not in series and math.isfinite(mx.fnum(r[key])) and counts(r, key):
                ax.loglog([mx.fnum(r["dx_mean"])], [mx.fnum(r[key])], "x", color=f"C{forms.index(f)}", ms=8)
        for r in main_rows:
            if r["status"] != "ok":
                ax.axvline(mx.fnum(r["dx_mean"]), color=f"C{forms.index(r['formulation'])}", ls=":", lw=0.8)
        ax.set_xlabel("mean particle spacing dx [m]")
        ax.set_title(label, fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    for row in axes:
        row[0].set_ylabel("error")
    fig.suptitle("elliptical drop: error against the exact solution (modified Euler; solid: CFL 0.3, "
                 "dashed / x: CFL 0.1; dotted verticals: runs that failed)",
                 fontsize=10)
    fig.tight_layout()
    png = out / "spatial_convergence.png"
    fig.savefig(png, dpi=100)
    plt.close(fig)
    if opt.paper:
        if quick:
            print("plot.py: quick-mode data, not copied to paper/", file=sys.stderr)
            return 0
        (PAPER / "figures").mkdir(parents=True, exist_ok=True)
        shutil.copy(png, PAPER / "figures" / png.name)
        mx.write_table(PAPER / "data" / "spatial_rates.csv", cols, rates)
        shutil.copy(out / "spatial.md", PAPER / "data" / "spatial.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
