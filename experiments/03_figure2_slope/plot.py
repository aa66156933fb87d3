"""The paper's Figure 2 from sweep.py's runs: particle positions of the dam break with a slope
downstream at several intermediate times, read back from the .vtp files through VTK, fluid
coloured by speed, boundary particles in black; one row per formulation.

  OUT/figure2.png                 every formulation, one row each
  OUT/figure2_<formulation>.png   one formulation
  OUT/runup.png                   runup (highest fluid touching the slope) and front against T

usage: /usr/bin/python3 plot.py [--out DIR] [--paper]
  --paper  also copies figure2.png and runup.png to paper/figures/ as dam_break_slope_*.png
           (dam_break_slope_*_dummy_walls.png when sweep.py ran with --walls dummy: OUT/walls)
           (full-mode data only)
"""
import argparse
import csv
import math
import shutil
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import vtk  # noqa: E402
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402

HERE = Path(__file__).resolve().parent
SQRT_2G_OVER_L = math.sqrt(2.0 * 9.81 / 1.0)  # default g and L
ORDER = ["standard", "corrected", "standard-corrected"]
TIMES_FULL = [0.0, 2.0, 3.0, 4.0, 6.0, 8.0, 10.0]  # T = t sqrt(2 g / L)
TIMES_QUICK = [0.0, 2.0, 3.0, 4.0, 6.0]
VMAX = 7.5  # m/s, about the largest front speed (1.2 sqrt(2 g H))


def frames(run):
    """(time, path) of every .vtp listed in the run's .pvd."""
    root = ET.parse(run / "particles.pvd").getroot()
    return [(float(d.get("timestep")), run / d.get("file")) for d in root.iter("DataSet")]


def read(path):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(str(path))
    r.Update()
    o = r.GetOutput()
    pd = o.GetPointData()
    return (vtk_to_numpy(o.GetPoints().GetData())[:, :2], vtk_to_numpy(pd.GetArray("velocity"))[:, :2],
            vtk_to_numpy(pd.GetArray("kind")))


def draw_row(axes, run, t_reached, status, times, label):
    available = frames(run) if (run / "particles.pvd").exists() else []
    sc = None
    shown_last = False
    for ax, T in zip(axes, times):
        t = T / SQRT_2G_OVER_L
        ax.set_aspect("equal")
        ax.set_xlim(-0.1, 4.1)
        ax.set_ylim(-0.1, 4.1)
        ax.set_xticks([])
        ax.set_yticks([])
        late = t > t_reached + 1e-9
        if not available or (late and shown_last):
            ax.text(2.0, 2.0, f"stopped at T = {t_reached * SQRT_2G_OVER_L:.2f}\n({status})", ha="center",
                    va="center", fontsize=8, color="C3")
            continue
        # The first panel after an early stop shows the last state written, where it failed.
        tf, path = available[-1] if late else min(available, key=lambda a: abs(a[0] - t))
        shown_last = shown_last or late
        x, v, kind = read(path)
        fluid = kind == 0
        speed = np.linalg.norm(v[fluid], axis=1)
        sc = ax.scatter(x[fluid, 0], x[fluid, 1], c=speed, s=0.6, cmap="viridis", vmin=0.0, vmax=VMAX,
                        linewidths=0, rasterized=True)
        ax.scatter(x[~fluid, 0], x[~fluid, 1], c="k", s=0.3, linewidths=0, rasterized=True)
        ax.set_title(f"T = {tf * SQRT_2G_OVER_L:.2f}, last output ({status})" if late else
                     f"T = {tf * SQRT_2G_OVER_L:.1f}", fontsize=9, color="C3" if late else "k")
    axes[0].set_ylabel(label, fontsize=9)
    return sc


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=str(HERE / "out"))
    ap.add_argument("--paper", action="store_true")
    args = ap.parse_args()
    out = Path(args.out)
    quick = (out / "mode").exists() and (out / "mode").read_text().strip() == "quick"
    times = TIMES_QUICK if quick else TIMES_FULL
    with open(out / "runs.csv") as f:
        runs = {r.get("label") or r["formulation"]: r for r in csv.DictReader(f)}
    # one row per run, the formulations in the paper's order
    forms = sorted(runs, key=lambda n: (ORDER.index(runs[n]["formulation"]) if runs[n]["formulation"] in ORDER
                                        else len(ORDER), n))

    fig, axes = plt.subplots(len(forms), len(times), figsize=(2.2 * len(times) + 1.0, 2.3 * len(forms) + 0.6),
                             squeeze=False, layout="constrained")
    sc = None
    for k, f in enumerate(forms):
        run = out / "runs" / (runs[f].get("folder") or f)
        t_reached = float(runs[f]["T_reached"]) / SQRT_2G_OVER_L
        sc = draw_row(axes[k], run, t_reached, runs[f]["status"], times, f) or sc
        single, ax1 = plt.subplots(1, len(times), figsize=(2.2 * len(times) + 1.0, 2.6), squeeze=False,
                                   layout="constrained")
        s1 = draw_row(ax1[0], run, t_reached, runs[f]["status"], times, f)
        if s1 is not None:
            single.colorbar(s1, ax=ax1[0].tolist(), shrink=0.8, label="speed [m/s]")
        single.savefig(out / f"figure2_{runs[f].get('folder') or f}.png", dpi=150)
        plt.close(single)
    if sc is not None:
        fig.colorbar(sc, ax=axes.ravel().tolist(), shrink=0.6, label="speed [m/s]")
    fig.suptitle("dam break with a slope downstream (paper Figure 2): particles coloured by speed", fontsize=10)
    fig.savefig(out / "figure2.png", dpi=150)

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 3.8))
    for k, f in enumerate(forms):
        with open(out / "runs" / (runs[f].get("folder") or f) / "series.csv") as fs:
            rows = list(csv.DictReader(fs))
        T = [float(r["T"]) for r in rows]
        a1.plot(T, [float(r["runup"]) for r in rows], color=f"C{k}", label=f)
        a2.plot(T, [float(r["Z"]) for r in rows], color=f"C{k}", label=f)
    a1.axhline(2.0, color="0.6", lw=0.8)
    a1.text(0.2, 2.03, "top of the slope (at the far wall)", color="0.4", fontsize=8)
    a1.set_xlabel(r"$T = t\,\sqrt{2g/L}$")
    a1.set_ylabel("runup: highest fluid touching the slope [m]")
    a2.set_xlabel(r"$T = t\,\sqrt{2g/L}$")
    a2.set_ylabel(r"$Z$ = front / L")
    a1.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "runup.png", dpi=130)
    print(f"figures: {out / 'figure2.png'}, {out / 'runup.png'} and one per formulation")

    if args.paper:
        if quick:
            print("plot.py: --paper refused: out/ holds quick-mode data", file=sys.stderr)
            return 1
        dest = HERE.parents[1] / "paper" / "figures"
        dest.mkdir(parents=True, exist_ok=True)
        walls = (out / "walls").read_text().strip() if (out / "walls").exists() else "lennard-jones"
        suffix = "" if walls == "lennard-jones" else f"_{walls}_walls"
        shutil.copy(out / "figure2.png", dest / f"dam_break_slope_figure2{suffix}.png")
        shutil.copy(out / "runup.png", dest / f"dam_break_slope_runup{suffix}.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
