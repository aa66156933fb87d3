"""Figures of the dam-break validation from sweep.py's tables.

  front.png        Z = front / L against T = t sqrt(2 g / L): every formulation and spacing, with
                   the measurements of Martin and Moyce (1952); the far wall at Z = 4
  column.png       eta = column_height / H against T (the residual column at the back wall)

usage: /usr/bin/python3 plot.py [--out DIR] [--paper]
  --paper  also copies the figures to paper/figures/ as dam_break_*.png and the deviation table
           to paper/data/dam_break_front_deviation.csv (full-mode data only)
"""
import argparse
import csv
import shutil
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent
# Martin and Moyce (1952), digitised (the header of the file cites it); a copy ships with the
# experiment so that it runs in any clone, the shared/ original is preferred where present.
DATA = next((p for p in (HERE.parents[2] / "shared" / "validation" / "martin_moyce_1952_surge_front.csv",
                         HERE / "data" / "martin_moyce_1952_surge_front.csv") if p.exists()),
            HERE / "data" / "martin_moyce_1952_surge_front.csv")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=str(HERE / "out"))
    ap.add_argument("--paper", action="store_true")
    args = ap.parse_args()
    out = Path(args.out)
    curves = defaultdict(lambda: ([], [], []))
    with open(out / "front_series.csv") as f:
        for r in csv.DictReader(f):
            st = r.get("settings", "")
            if st and not st.startswith("--cfl"):
                continue  # the alpha sensitivity run is in the tables, not the figures
            T, Z, eta = curves[(r["formulation"], float(r["dx"]), st)]
            T.append(float(r["T"]))
            Z.append(float(r["Z"]))
            eta.append(float(r["eta"]))
    rows = [line for line in open(DATA) if line.strip() and not line.startswith("#")]
    data = [(float(r["T"]), float(r["Z"])) for r in csv.DictReader(rows)]
    forms = sorted({k[0] for k in curves}, key=["standard", "corrected", "standard-corrected"].index)
    spacings = sorted({k[1] for k in curves if not k[2]}, reverse=True)
    styles = dict(zip(spacings, [":", "--", "-"]))

    fig, axes = plt.subplots(1, len(forms), figsize=(5 * len(forms), 4.2), squeeze=False, sharey=True)
    for ax, form in zip(axes[0], forms):
        for dx in spacings:
            T, Z, _ = curves[(form, dx, "")]
            ax.plot(T, Z, styles[dx], color="C0", lw=1.3, label=f"SPH dx = {dx:g} m ({int(round(1 / dx))} per L)")
        for (f, dx, st), (T, Z, _) in sorted(curves.items()):
            if f == form and st:  # the corrected formulations at a step inside their limit
                ax.plot(T, Z, styles.get(dx, "-"), color="C3", lw=1.1, label=f"dx = {dx:g} m, {st.lstrip('-').replace('=', ' ')}")
        ax.plot(*zip(*data), "ks", ms=4, mfc="none", label="Martin & Moyce (1952)")
        ax.axhline(4.0, color="0.6", lw=0.8)
        ax.text(4.45, 4.05, "far wall", color="0.4", fontsize=8, ha="right")
        ax.set_xlim(0, 4.5)
        ax.set_ylim(0.8, 4.6)
        ax.set_xlabel(r"$T = t\,\sqrt{2g/L}$")
        ax.set_title(form)
        ax.legend(fontsize=8, loc="lower right")
    axes[0][0].set_ylabel(r"$Z = z/L$ (surge front)")
    fig.suptitle("dam break, H/L = 2: surge front")
    fig.tight_layout()
    fig.savefig(out / "front.png", dpi=130)

    fig, axes = plt.subplots(1, len(forms), figsize=(5 * len(forms), 4.2), squeeze=False, sharey=True)
    for ax, form in zip(axes[0], forms):
        for dx in spacings:
            T, _, eta = curves[(form, dx, "")]
            ax.plot(T, eta, styles[dx], color="C1", lw=1.3, label=f"dx = {dx:g} m")
        ax.set_xlabel(r"$T = t\,\sqrt{2g/L}$")
        ax.set_title(form)
        ax.legend(fontsize=8)
    axes[0][0].set_ylabel(r"$\eta$ = column height / H")
    fig.tight_layout()
    fig.savefig(out / "column.png", dpi=130)
    print(f"figures: {out / 'front.png'}, {out / 'column.png'}")

    if args.paper:
        if (out / "mode").exists() and (out / "mode").read_text().strip() == "quick":
            print("plot.py: --paper refused: out/ holds quick-mode data", file=sys.stderr)
            return 1
        root = HERE.parents[1] / "paper"
        (root / "figures").mkdir(parents=True, exist_ok=True)
        (root / "data").mkdir(parents=True, exist_ok=True)
        shutil.copy(out / "front.png", root / "figures" / "dam_break_front.png")
        shutil.copy(out / "column.png", root / "figures" / "dam_break_column.png")
        shutil.copy(out / "front_deviation.csv", root / "data" / "dam_break_front_deviation.csv")
    return 0


if __name__ == "__main__":
    sys.exit(main())
