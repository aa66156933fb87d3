"""Figures of experiments/09_scaling from the benchmark's CSVs (Debian's /usr/bin/python3).

  out/scaling.png  time per step in a run against N, per scene (panels), formulation (colour)
                   and neighbour search (line style), with the fitted log-log slope and N^1
  out/order.png    time of one RHS, of the pair loops and of a run step for each particle
                   numbering, relative to the scene's input order
  out/tables.md    the tables of paper/performance.md, from the same CSVs

  /usr/bin/python3 plot.py --out DIR [--paper]
--paper copies the figures to paper/figures/scaling_*.png and the tables to
paper/data/scaling_tables.md (full-mode data only).
"""
import argparse
import csv
import shutil
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--paper", action="store_true")
    args = ap.parse_args()
    out = args.out

    scaling = out / "scaling.csv"
    if scaling.exists():
        data = rows(scaling)
        scenes = sorted({r["scene"] for r in data}, key=lambda s: s != "drop")
        forms = list(dict.fromkeys(r["formulation"] for r in data))
        searches = list(dict.fromkeys(r["search"] for r in data))
        colours = dict(zip(forms, ["C0", "C1", "C2", "C3"]))
        styles = dict(zip(searches, ["-", "--", ":"]))
        fig, axes = plt.subplots(1, len(scenes), figsize=(5.5 * len(scenes), 4.2), squeeze=False)
        for ax, scene in zip(axes[0], scenes):
            for form in forms:
                for search in searches:
                    sel = [r for r in data if r["scene"] == scene and r["formulation"] == form and r["search"] == search]
                    if len(sel) < 2:
                        continue
                    n = np.array([float(r["particles"]) for r in sel])
                    t = np.array([float(r["step_ms"]) for r in sel])
                    slope = np.polyfit(np.log(n), np.log(t), 1)[0]
                    ax.loglog(n, t, styles[search], marker="o", color=colours[form], ms=4,
                              label=f"{form}, {search} (slope {slope:.2f})")
            sel = [r for r in data if r["scene"] == scene and r["formulation"] == forms[0] and r["search"] == searches[0]]
            if sel:
                n0, t0 = float(sel[0]["particles"]), float(sel[0]["step_ms"])
                nn = np.array([n0, float(sel[-1]["particles"])])
                ax.loglog(nn, t0 * nn / n0, color="0.6", lw=0.8, label="N^1")
            ax.set_xlabel("particles N")
            ax.set_ylabel("CPU time per step [ms], 1 thread")
            ax.set_title(f"{scene}: modified Euler, CFL 0.3, skin 0.1")
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=6.5)
        fig.suptitle("cost per step against N (one run on a shared 2-core machine)", fontsize=9)
        fig.tight_layout()
        fig.savefig(out / "scaling.png", dpi=150)
        print(f"figure: {out / 'scaling.png'}")

    order = out / "order.csv"
    if order.exists():
        data = rows(order)
        cases = list(dict.fromkeys((r["scene"], r["particles"]) for r in data))
        orders = list(dict.fromkeys(r["order"] for r in data))
        fig, axes = plt.subplots(1, 3, figsize=(15, 4), sharey=True)
        width = 0.8 / len(orders)
        for ax, (col, title) in zip(axes, [("rhs_ratio", "one RHS, fresh search"), ("loops_ratio", "pair loops"),
                                           ("step_ratio", "a step in a run")]):
            for k, o in enumerate(orders):
                vals = [float(next(r for r in data if (r["scene"], r["particles"]) == c and r["order"] == o)[col])
                        for c in cases]
                ax.bar(np.arange(len(cases)) + (k - (len(orders) - 1) / 2) * width, vals, width, label=o)
            ax.axhline(1.0, color="k", lw=0.8)
            ax.set_xticks(np.arange(len(cases)))
            ax.set_xticklabels([f"{s}\n{int(n):.0e}".replace("e+0", "e") for s, n in cases], fontsize=7)
            ax.set_title(f"{title}, standard SPH, cell list", fontsize=9)
            ax.grid(True, axis="y", alpha=0.3)
        axes[0].set_ylabel("CPU time / CPU time in the input order")
        axes[0].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(out / "order.png", dpi=150)
        print(f"figure: {out / 'order.png'}")
    tables(out)
    if args.paper:
        sizes = [float(r["particles"]) for r in rows(out / "scaling.csv")] if scaling.exists() else [0]
        if max(sizes) < 5e5:
            print("plot.py: quick-mode data, not copied to paper/", file=sys.stderr)
            return
        paper = Path(__file__).resolve().parents[2] / "paper"
        (paper / "figures").mkdir(parents=True, exist_ok=True)
        (paper / "data").mkdir(parents=True, exist_ok=True)
        for name, dest in [("scaling.png", "scaling_cost_per_step.png"), ("order.png", "scaling_particle_order.png")]:
            if (out / name).exists():
                shutil.copy(out / name, paper / "figures" / dest)
        shutil.copy(out / "tables.md", paper / "data" / "scaling_tables.md")
        print("copied to paper/figures/scaling_*.png and paper/data/scaling_tables.md")


def md(columns, body):
    lines = ["| " + " | ".join(columns) + " |", "| " + " | ".join("---" for _ in columns) + " |"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in body]
    return "\n".join(lines) + "\n"


def tables(out):
    """Markdown tables for paper/performance.md from whichever CSVs exist."""
    text = []
    e = lambda v: f"{float(v):.2e}".replace("e+0", "e").replace("e-0", "e-")  # noqa: E731
    f = lambda v, d=2: f"{float(v):.{d}f}"  # noqa: E731
    if (out / "rhs.csv").exists():
        data = rows(out / "rhs.csv")
        text.append(f"### Throughput, 1 thread, N = {data[0]['particles']} (load at start {data[0]['load_at_start']})\n")
        text.append(md(["scene", "formulation", "search", "pairs/N", "search ms", "loops ms", "RHS ms (fresh)",
                        "pairs/s loops", "pairs/s RHS (fresh)", "step ms (run)", "builds/step", "pairs/s in a run",
                        "particle-steps/s"],
                       [[r["scene"], r["formulation"], r["search"], f(r["pairs_per_particle"], 1), f(r["search_ms"]),
                         f(r["loops_ms"]), f(r["rhs_fresh_ms"]), e(r["pairs_per_second_loops"]),
                         e(r["pairs_per_second_fresh"]), f(r["step_ms"]), f(r["builds_per_step"], 3),
                         e(r["pairs_per_second_run"]), e(r["particle_steps_per_second"])] for r in data]))
    if (out / "threads.csv").exists():
        data = rows(out / "threads.csv")
        text.append(f"### Two threads, cell list (load at start {data[0]['load_at_start']})\n")
        text.append(md(["scene", "formulation", "N", "loops 1 thr ms", "loops 2 thr ms", "efficiency loops",
                        "step 1 thr ms", "step 2 thr ms", "efficiency step"],
                       [[r["scene"], r["formulation"], r["particles"], f(r["loops_ms_1"]), f(r["loops_ms_2"]),
                         f"{100 * float(r['efficiency_loops']):.0f} %", f(r["step_ms_1"]), f(r["step_ms_2"]),
                         f"{100 * float(r['efficiency_step']):.0f} %"] for r in data]))
    if (out / "scaling.csv").exists():
        data = rows(out / "scaling.csv")
        slopes = {(r["scene"], r["formulation"], r["search"]): r for r in rows(out / "slopes.csv")}
        text.append("### Time per step in a run against N, 1 thread (CPU time; steps timed in brackets)\n")
        sizes = list(dict.fromkeys(r["particles"] for r in data if r["scene"] == "drop"))
        body = []
        for key, sl in slopes.items():
            sel = [r for r in data if (r["scene"], r["formulation"], r["search"]) == key]
            body.append(list(key) + [f"{float(r['step_ms']):.4g} ({r['steps']})" for r in sel] +
                        [f(sel[-1]["builds_per_step"], 3), e(sel[-1]["pairs_per_second_run"]),
                         e(sel[-1]["particle_steps_per_second"]), f(sl["slope"], 3)])
        text.append(md(["scene", "formulation", "search"] + [f"ms/step N~{int(n):.0e}".replace("e+0", "e")
                                                             for n in sizes] +
                       ["builds/step (largest N)", "pairs/s (largest N)", "particle-steps/s (largest N)",
                        "log-log slope"], body))
    if (out / "order.csv").exists():
        data = rows(out / "order.csv")
        text.append("### Particle numbering, standard SPH, cell list, 1 thread (CPU time, ratio to input order)\n")
        text.append(md(["scene", "N", "order", "search", "pair loops", "RHS (fresh search)", "step in a run",
                        "step ms"],
                       [[r["scene"], r["particles"], r["order"], f(r["search_ratio"]), f(r["loops_ratio"]),
                         f(r["rhs_ratio"]), f(r["step_ratio"]), f(r["step_ms"])] for r in data]))
    if (out / "memory.csv").exists():
        data = rows(out / "memory.csv")
        text.append("### Memory (peak RSS of a run: set-up, system, integrator, 3 steps; cell list)\n")
        text.append(md(["scene", "formulation", "N1", "VmHWM1 kB", "N2", "VmHWM2 kB", "bytes/particle"],
                       [[r["scene"], r["formulation"], r["n1"], r["hwm1_kb"], r["n2"], r["hwm2_kb"],
                         f(r["bytes_per_particle"], 0)] for r in data]))
    if text:
        (out / "tables.md").write_text("\n".join(text))
        print(f"tables: {out / 'tables.md'}")


if __name__ == "__main__":
    main()
