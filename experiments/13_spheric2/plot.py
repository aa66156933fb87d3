"""Table and figure of SPHERIC test 2 from OUT/runs.csv and OUT/probe.csv (sweep.py).

usage: /usr/bin/python3 plot.py [--out DIR] [--paper]
  writes DIR/summary.md (the table), DIR/summary.csv (its numbers) and DIR/spheric2_p1.png
  (P1 against T for every run beside the experiment; right: the impact, T in [1, 4]);
  --paper copies the PNG to paper/figures/ and summary.csv to paper/data/spheric2.csv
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
import sweep  # noqa: E402

PAPER = HERE.parents[1] / "paper"
COLUMNS = ["label", "dx", "walls", "t_end", "status", "particles", "steps", "wall_seconds", "max_penetrated",
           "max_escaped", "impact_T", "impact_T_exp", "impact_deviation", "peak_P", "peak_T", "peak_P_exp",
           "plateau_P", "plateau_P_exp", "plateau_deviation", "plateau_std"]


def f(x, fmt):
    v = mx.fnum(x)
    return "-" if math.isnan(v) else format(v, fmt)


def pct(x, fmt):
    v = mx.fnum(x)
    return "-" if math.isnan(v) else format(100 * v, fmt) + " %"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=HERE / "out")
    ap.add_argument("--paper", action="store_true")
    a = ap.parse_args()
    runs = mx.read_csv(a.out / "runs.csv")
    if not runs:
        print("plot.py: no runs in runs.csv", file=sys.stderr)
        return 1
    mx.write_table(a.out / "summary.csv", COLUMNS, [{k: r.get(k, "") for k in COLUMNS} for r in runs])
    lines = ["# SPHERIC test 2: pressure at P1 against Kleefsman et al. (2005)", "",
             f"P = p / (rho g H), T = t sqrt(g / H), H = {sweep.H} m. Impact: first rise through P = "
             f"{sweep.IMPACT_LEVEL} (linear interpolation); plateau: mean P over T in {list(sweep.PLATEAU)}, with the",
             "simulated signal's standard deviation about its mean there.", "",
             mx.markdown_table(["run", "status", "N", "steps", "wall s", "penetrated / escaped", "impact T",
                                "experiment", "deviation", "peak P (at T)", "experiment peak", "plateau P",
                                "experiment", "deviation", "std"],
                               [[r["label"], r["status"], r["particles"], r["steps"], f(r["wall_seconds"], ".0f"),
                                 f"{r['max_penetrated']} / {r['max_escaped']}", f(r["impact_T"], ".3f"),
                                 f(r["impact_T_exp"], ".3f"), pct(r["impact_deviation"], "+.1f"),
                                 f"{f(r['peak_P'], '.2f')} ({f(r['peak_T'], '.2f')})", f(r["peak_P_exp"], ".2f"),
                                 f(r["plateau_P"], ".3f"), f(r["plateau_P_exp"], ".3f"),
                                 pct(r["plateau_deviation"], "+.0f"), f(r["plateau_std"], ".3f")]
                                for r in runs])]
    (a.out / "summary.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    T_exp, P_exp = sweep.read_data()
    probe = mx.read_csv(a.out / "probe.csv")
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.6))
    for ax, (lo, hi) in zip(axes, [(0.0, 26.0), (1.0, 4.0)]):
        ax.plot(T_exp, P_exp, "ko-", ms=3, lw=1.5, label="experiment (Kleefsman et al. 2005)")
        for r in runs:
            pts = [(mx.fnum(p["T"]), mx.fnum(p["P"])) for p in probe if p["label"] == r["label"]]
            ax.plot([p[0] for p in pts], [p[1] for p in pts], lw=0.9, label=r["label"])
        ax.set_xlim(lo, hi)
        ax.set_ylim(-1.0, 4.0)
        ax.set_xlabel("T = t sqrt(g/H)")
        ax.set_ylabel("P1 / (rho g H)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("SPHERIC test 2: pressure at P1, standard SPH with density diffusion (molsph dam-break-3d)")
    fig.tight_layout()
    png = a.out / "spheric2_p1.png"
    fig.savefig(png, dpi=110)
    plt.close(fig)
    if a.paper:
        if all(mx.fnum(r["dx"]) >= 0.1 for r in runs):
            print("plot.py: --paper copies full-mode data only (this is a --quick run); nothing copied", file=sys.stderr)
            return 1
        (PAPER / "figures").mkdir(exist_ok=True)
        shutil.copy(png, PAPER / "figures" / png.name)
        shutil.copy(a.out / "summary.csv", PAPER / "data" / "spheric2.csv")
    return 0


if __name__ == "__main__":
    sys.exit(main())
