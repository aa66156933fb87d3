"""Stability tables and maps from OUT/stability_runs.csv and OUT/cfl_limits.csv (sweep.py).

usage: /usr/bin/python3 plot.py [--out DIR] [--paper]
  writes DIR/stability.md, DIR/stability_cfl_map.png, DIR/stability_extremes.png;
  --paper copies them to paper/figures/ and the tables to paper/data/ (full-mode data only)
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
import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "lib"))
import molsphexp as mx  # noqa: E402

PAPER = HERE.parents[1] / "paper"
AXES = [("v0", "drop: v0 = A0 [1/s] (t_end = 0.8 / v0)"), ("gamma", "drop: Tait gamma"),
        ("c0_over_U", "drop: c0 / (A0 R)"), ("particles", "drop: particles"),
        ("column_height", "dam break: column height H [m]")]


def cfl_map(limits, png):
    cols = []
    for r in limits:
        key = (r["scene"], r["formulation"])
        if key not in cols:
            cols.append(key)
    names = []
    for r in limits:
        if r["integrator"] not in names:
            names.append(r["integrator"])
    val = np.full((len(names), len(cols)), np.nan)
    txt = [["" for _ in cols] for _ in names]
    for r in limits:
        i, j = names.index(r["integrator"]), cols.index((r["scene"], r["formulation"]))
        lo, hi = mx.fnum(r["cfl_stable"]), mx.fnum(r["cfl_unstable"])
        val[i, j] = lo
        txt[i][j] = (f"{lo:.3g}" if math.isfinite(lo) else "<") + ("" if math.isfinite(hi) else "+")
    fig, axes = plt.subplots(1, 2, figsize=(13, 0.32 * len(names) + 2), gridspec_kw={"width_ratios": [1, 1]})
    # evaluations a step (the sweep's measured ratio, floored: short runs do not amortise the
    # start-up evaluation)
    stages = {r["integrator"]: math.floor(mx.fnum(r["stages"]) + 0.05) for r in limits}
    for ax, per_stage in zip(axes, (False, True)):
        v = val / np.array([stages[n] for n in names])[:, None] if per_stage else val
        im = ax.imshow(v, aspect="auto", cmap="viridis", vmin=0)
        for i in range(len(names)):
            for j in range(len(cols)):
                if math.isfinite(v[i, j]):
                    ax.text(j, i, f"{v[i, j]:.2f}" if per_stage else txt[i][j], ha="center", va="center",
                            fontsize=7, color="w" if v[i, j] < np.nanmax(v) * 0.6 else "k")
        ax.set_xticks(range(len(cols)))
        ax.set_xticklabels([f"{s.replace('elliptical-', '')}\n{f}" for s, f in cols], fontsize=7)
        ax.set_yticks(range(len(names)))
        ax.set_yticklabels([f"{n} ({stages[n]:.3g})" for n in names], fontsize=7)
        ax.set_title("largest stable CFL number C per step" if not per_stage else
                     "largest stable C per right-hand-side evaluation (C / stages)", fontsize=9)
        fig.colorbar(im, ax=ax, shrink=0.8)
    fig.tight_layout()
    fig.savefig(png, dpi=100)
    plt.close(fig)


def extremes_map(runs, png):
    c = [r for r in runs if r["part"] == "C"]
    fig, axes = plt.subplots(2, 3, figsize=(15, 8), squeeze=False)
    flat = [a for row in axes for a in row]
    flat[-1].axis("off")
    flat[-1].text(0.0, 0.5, "o  stable (criterion of experiments/07_stability/README.md)\n"
                  "X  unstable: status unstable, energy blow-up,\n    wall penetration or escape\n\n"
                  "numbers: |a - a_exact| / a_exact at t_end\n"
                  "particles >= 500: experiments/05's runs", fontsize=9, va="center", family="monospace")
    for ax, (axis, title) in zip(flat, AXES):
        g = [r for r in c if r["axis"] == axis]
        rows = []
        for r in g:
            key = f"{r['formulation']}\n{r['integrator']} {r['step_control'].replace(' (from 05)', '')}"
            if key not in rows:
                rows.append(key)
        for r in g:
            y = rows.index(f"{r['formulation']}\n{r['integrator']} {r['step_control'].replace(' (from 05)', '')}")
            x = mx.fnum(r["value"])
            ok = r["stable"] == "1"
            ax.plot(x, y, "o" if ok else "X", color="tab:green" if ok else "tab:red", ms=9 if ok else 10)
            e = mx.fnum(r["a_error"])
            if ok and math.isfinite(e):
                ax.annotate(f"{100 * e:.2g}%", (x, y), textcoords="offset points", xytext=(0, 7), fontsize=6,
                            ha="center")
        ax.set_xscale("log")
        ax.set_yticks(range(len(rows)))
        ax.set_yticklabels(rows, fontsize=6)
        ax.set_ylim(-0.6, len(rows) - 0.4)
        ax.set_title(title, fontsize=8)
        ax.grid(True, axis="x", alpha=0.3)
    fig.suptitle("physics extremes: green = stable, red = unstable (numbers: error of a against the exact "
                 "solution, drop only)", fontsize=9)
    fig.tight_layout()
    fig.savefig(png, dpi=100)
    plt.close(fig)


def criteria_section(runs) -> str:
    """molsph's own criterion (the runaway guard) against the map's post-hoc check at the outputs."""
    own = [r for r in runs if r.get("posthoc_stable", "") != ""]  # imported 05 rows carry no check
    ok = [r for r in own if r["status"] == "ok"]
    missed = [r for r in ok if r["posthoc_stable"] == "0"]
    guard = [r for r in own if r["status"] == "unstable" and "runaway energy" in r["message"]]
    crawl = [r for r in own if r["status"] == "unstable" and "crawling step" in r["message"]]
    stricter = [r for r in own if r["status"] != "ok" and r["posthoc_stable"] == "1"]
    ke = [mx.fnum(r["ke_max_ratio"]) for r in ok if r["scene"] == "elliptical-drop"]
    rise = [mx.fnum(r["energy_rise"]) for r in ok if r["scene"] != "elliptical-drop"]
    ke = [v for v in ke if math.isfinite(v)]
    rise = [v for v in rise if math.isfinite(v)]
    lines = [f"## molsph's criterion against the post-hoc check\n",
             f"* runs judged by molsph itself: {len(own)}; ended ok: {len(ok)}",
             f"* ok runs that fail the post-hoc check (defects of the guard): {len(missed)}",
             f"* stopped by the runaway guard: {len(guard)} by energy, {len(crawl)} by a crawling step",
             f"* stopped by molsph before a written output failed the post-hoc check: {len(stricter)} (the guard "
             f"stops at the step that crosses its bound, so the output that would show it is never written)"]
    if ke:
        lines.append(f"* drop, ok runs: largest kinetic energy over the outputs up to {max(ke):.4g} x its initial "
                     f"value (bound 1.5)")
    if rise:
        lines.append(f"* dam break, ok runs: largest total-energy rise up to {max(rise):.3g} x the initial potential "
                     f"energy (bound 0.05)")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=str(HERE / "out"))
    ap.add_argument("--paper", action="store_true")
    opt = ap.parse_args()
    out = Path(opt.out)
    runs = mx.read_csv(out / "stability_runs.csv")
    limits = mx.read_csv(out / "cfl_limits.csv") if (out / "cfl_limits.csv").exists() else []
    if not runs:
        print("plot.py: no rows", file=sys.stderr)
        return 1
    quick = any(r["mode"] == "quick" for r in runs)
    md = []
    if limits:
        cols = []
        for r in limits:
            if (r["scene"], r["formulation"]) not in cols:
                cols.append((r["scene"], r["formulation"]))
        names = []
        for r in limits:
            if r["integrator"] not in names:
                names.append(r["integrator"])
        by = {(r["scene"], r["formulation"], r["integrator"]): r for r in limits}
        rows = []
        for n in names:
            cells = [n, str(math.floor(mx.fnum(next(r["stages"] for r in limits if r["integrator"] == n)) + 0.05))]
            for s, f in cols:
                r = by.get((s, f, n))
                if not r:
                    cells.append("")
                    continue
                lo, hi = mx.fnum(r["cfl_stable"]), mx.fnum(r["cfl_unstable"])
                cell = f"{lo:.3g}-{hi:.3g}" if math.isfinite(lo) and math.isfinite(hi) else (
                    f">= {lo:.3g}" if math.isfinite(lo) else f"< {hi:.3g}")
                if r["non_monotonic"] == "1":
                    cell += " (nm)"
                cells.append(cell)
            rows.append(cells)
        horizon = {(r["scene"], r["formulation"]): r.get("t_end", "") for r in limits}
        md.append("## Largest stable CFL number (stable - unstable bracket; over t = the time in the header)\n\n" +
                  mx.markdown_table(["integrator", "stages"] +
                                    [f"{s.replace('elliptical-', '')} {f} (t = {horizon[(s, f)]} s)" for s, f in cols],
                                    rows))
        reasons = [[r["scene"], r["formulation"], r["integrator"], r["cfl_unstable"], r["reason_at_unstable"][:100]]
                   for r in limits]
        md.append("## Why the first unstable CFL number failed\n\n" + mx.markdown_table(
            ["scene", "formulation", "integrator", "C", "reason"], reasons))
        clipped = [r for r in runs if r["part"] == "A" and r["dt_clipped"] == "1"]
        md.append(f"Part A runs whose mean step reached the output interval (step not set by the CFL rule): "
                  f"{len(clipped)} of {sum(1 for r in runs if r['part'] == 'A')}.")
        cfl_map(limits, out / "stability_cfl_map.png")
    b = [r for r in runs if r["part"] == "B"]
    if b:
        base = {(r["scene"], r["formulation"]): mx.fnum(r["mean_dt"]) for r in b if r["integrator"] == "modified-euler"}
        rows = []
        for r in b:
            ratio = mx.fnum(r["mean_dt"]) / base.get((r["scene"], r["formulation"]), math.nan)
            rows.append([r["scene"], r["formulation"], r["integrator"], r["step_control"], r["status"],
                         "yes" if r["stable"] == "1" else "NO", r["steps"], r["rejected_steps"], r["rhs_evaluations"],
                         f"{ratio:.2f}", f"{100 * mx.fnum(r['a_error']):.3g}" if r["scene"] == "elliptical-drop" else "",
                         "yes" if r["dt_clipped"] == "1" else "", r["reason"][:80]])
        md.append("## Adaptive methods at loose tolerances (mean dt relative to modified Euler at CFL 0.3)\n\n" +
                  mx.markdown_table(["scene", "formulation", "integrator", "control", "status", "stable", "steps",
                                     "rejected", "RHS", "mean dt / ME", "a_error %", "step capped by outputs",
                                     "reason"], rows))
    c = [r for r in runs if r["part"] == "C"]
    if c:
        rows = [[r["axis"], r["value"], r["formulation"], r["integrator"], r["step_control"], r["status"],
                 "yes" if r["stable"] == "1" else "NO", r["steps"], r["particles"],
                 f"{100 * mx.fnum(r['a_error']):.3g}" if r["scene"] == "elliptical-drop" else "",
                 f"{100 * mx.fnum(r['max_ab_error']):.3g}" if r["scene"] == "elliptical-drop" else "",
                 r["reason"][:90]] for r in c]
        md.append("## Physics extremes\n\n" + mx.markdown_table(
            ["axis", "value", "formulation", "integrator", "control", "status", "stable", "steps", "particles",
             "a_error %", "max_ab_error %", "reason"], rows))
        extremes_map(runs, out / "stability_extremes.png")
    md.append(criteria_section(runs))
    text = "\n\n".join(md) + "\n"
    (out / "stability.md").write_text(text)
    print(text)
    if opt.paper:
        if quick:
            print("plot.py: quick-mode data, not copied to paper/", file=sys.stderr)
            return 0
        (PAPER / "figures").mkdir(parents=True, exist_ok=True)
        for f in ("stability_cfl_map.png", "stability_extremes.png"):
            if (out / f).exists():
                shutil.copy(out / f, PAPER / "figures" / f)
        if limits:
            clean = []
            for r in limits:
                st = math.floor(mx.fnum(r["stages"]) + 0.05)
                lo = mx.fnum(r["cfl_stable"])
                clean.append({**r, "stages": st, "cfl_per_stage": lo / st if st else math.nan})
            cols = ["scene", "formulation", "integrator", "theoretical_order", "stages", "cfl_stable", "cfl_unstable",
                    "cfl_per_stage", "runs", "non_monotonic", "reason_at_unstable"]
            mx.write_table(PAPER / "data" / "stability_cfl_limits.csv", cols, clean)
        shutil.copy(out / "stability.md", PAPER / "data" / "stability_tables.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
