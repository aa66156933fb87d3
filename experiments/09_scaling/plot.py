"""Figures of experiments/09_scaling from the benchmark's CSVs (Debian's /usr/bin/python3).

  out/scaling.png  time per step in a run against N, per scene (panels), formulation (colour)
                   and neighbour search (line style), with the fitted log-log slope and N^1
  out/order.png    time of one RHS, of the pair loops and of a run step for each particle
                   numbering, relative to the scene's input order
"""
import argparse
import csv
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
            ax.set_ylabel("wall time per step [ms], 1 thread")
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
        axes[0].set_ylabel("time / time in the scene's input order")
        axes[0].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(out / "order.png", dpi=150)
        print(f"figure: {out / 'order.png'}")


if __name__ == "__main__":
    main()
