"""SPHERIC test 2 (issue 14 item 2): the 3-D dam break with an obstacle against the pressure the
experiment of Kleefsman et al. (2005) measured at P1, the obstacle's face towards the water.

Every run is `molsph run dam-break-3d` at the scene's defaults (standard SPH with density
diffusion, modified Euler at the CFL rule, h = 1.5 dx, alpha = 0.1, c0 = 10 sqrt(2 g H)) with
--probe P1=2.42,0.5,0.021 and outputs every 0.005 s (Delta T = 0.021, about 1 % of the impact
time), at:
  dx = 0.04 m, Lennard-Jones walls and dummy walls, to t = 6 s (the scene's end, T = 25);
  dx = 0.02 m, Lennard-Jones walls, to t = 1 s (T = 4.2: the impact and the decay after it);
  --quick: dx = 0.1 m, both wall models, to t = 1 s.

Writes, under OUT (default out/):
  runs.csv      one row per run: status, particles, steps, cost, penetrated and escaped, the
                impact time (first crossing of P = 0.5 by linear interpolation, P = p / (rho g H)),
                its deviation from the experiment's, the impact peak, the plateau (mean P over
                T in [4, 8]) with its deviation from the experiment's mean there and the
                simulated P's standard deviation about its own mean there
  probe.csv     one row per output and run: T, P
  crashes.txt   defects only
Every row carries the provenance of its run. The experiment's P1 record is
data/spheric_test2_kleefsman_2005_p1.csv (copied from the shared validation set; its header cites it).

usage: /usr/bin/python3 sweep.py [--quick] [--out DIR]
"""
from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "lib"))
import molsphexp as mx  # noqa: E402

DATA = HERE / "data" / "spheric_test2_kleefsman_2005_p1.csv"
G, H, RHO = 9.81, 0.55, 1000.0
T_SCALE = math.sqrt(G / H)  # T = t sqrt(g / H)
PROBE = "P1=2.42,0.5,0.021"
IMPACT_LEVEL = 0.5  # P at which the rise is timed
PLATEAU = (4.0, 8.0)  # T window of the plateau
FULL = [(0.02, "lennard-jones", 1.0), (0.04, "lennard-jones", 6.0), (0.04, "dummy", 6.0)]
QUICK = [(0.1, "lennard-jones", 1.0), (0.1, "dummy", 1.0)]
OUTPUT_EVERY = 0.005

RUN_COLUMNS = ["label", "dx", "walls", "t_end", "status", "message", "particles", "steps", "wall_seconds",
               "max_penetrated", "max_escaped", "impact_T", "impact_T_exp", "impact_deviation", "peak_P",
               "peak_T", "peak_P_exp", "plateau_P", "plateau_P_exp", "plateau_deviation", "plateau_std",
               "defect"]
PROBE_COLUMNS = ["label", "dx", "walls", "T", "P"]


def read_data():
    rows = [line for line in open(DATA) if line.strip() and not line.startswith("#")]
    vals = [tuple(map(float, r.split(","))) for r in rows[1:]]
    return np.array([v[0] for v in vals]), np.array([v[1] for v in vals])


def first_crossing(T, P, level):
    """First T at which P rises through `level`, linearly interpolated; NaN if it never does."""
    for k in range(1, len(P)):
        if P[k - 1] < level <= P[k]:
            return float(T[k - 1] + (level - P[k - 1]) * (T[k] - T[k - 1]) / (P[k] - P[k - 1]))
    return math.nan


def window(T, P, lo, hi):
    sel = (T >= lo) & (T <= hi)
    return P[sel]


def measures(T, P, T_exp, P_exp):
    out = {"impact_T": first_crossing(T, P, IMPACT_LEVEL), "impact_T_exp": first_crossing(T_exp, P_exp, IMPACT_LEVEL)}
    out["impact_deviation"] = (out["impact_T"] - out["impact_T_exp"]) / out["impact_T_exp"]
    k = int(np.argmax(P)) if len(P) else 0
    out["peak_P"], out["peak_T"] = (float(P[k]), float(T[k])) if len(P) else (math.nan, math.nan)
    out["peak_P_exp"] = float(P_exp.max())
    sim, exp = window(T, P, *PLATEAU), window(T_exp, P_exp, *PLATEAU)
    out["plateau_P"] = float(sim.mean()) if len(sim) else math.nan
    out["plateau_P_exp"] = float(exp.mean())
    out["plateau_deviation"] = (out["plateau_P"] - out["plateau_P_exp"]) / out["plateau_P_exp"]
    out["plateau_std"] = float(sim.std()) if len(sim) else math.nan
    return out


def main():
    a, out, crashes = mx.sweep_start(__doc__, "CI size: dx = 0.1 m to t = 1 s", HERE / "out")
    runs = mx.CsvLog(out / "runs.csv", RUN_COLUMNS)
    probe = mx.CsvLog(out / "probe.csv", PROBE_COLUMNS)
    T_exp, P_exp = read_data()
    for dx, walls, t_end in QUICK if a.quick else FULL:
        label = f"dx{dx:g}_{walls}"
        d = out / "runs" / label
        args = ["--set", f"dx={dx:g}", "--set", f"walls={walls}", "--t-end", f"{t_end:g}", "--output-every",
                f"{OUTPUT_EVERY:g}", "--probe", PROBE]
        res = mx.run("dam-break-3d", d, args, crashes, timeout=4 * 3600, reuse=True)
        s = res["summary"]
        ser = mx.read_series(d)
        m = {}
        if "T" in ser and "p_P1" in ser:
            T, P = ser["T"], ser["p_P1"] / (RHO * G * H)
            m = measures(T, P, T_exp, P_exp)
            for k in range(len(T)):
                probe.add({"label": label, "dx": dx, "walls": walls, "T": float(T[k]), "P": float(P[k]),
                           **mx.provenance(res)})
        runs.add({"label": label, "dx": dx, "walls": walls, "t_end": t_end, "status": res["status"],
                  "message": res["message"], "defect": res["defect"],
                  **{k: s.get(k, "") for k in ["particles", "steps", "wall_seconds", "max_penetrated",
                                               "max_escaped"]}, **m, **mx.provenance(res)})
        (d / "final.csv").unlink(missing_ok=True)
        nan = math.nan
        print(f"[{time.strftime('%H:%M:%S')}] {label}: {res['status']} at t = {s.get('t_reached', nan):.4g} s, "
              f"impact T = {m.get('impact_T', nan):.3f} (experiment {m.get('impact_T_exp', nan):.3f}), "
              f"plateau P = {m.get('plateau_P', nan):.3f} (experiment {m.get('plateau_P_exp', nan):.3f}), "
              f"{s.get('steps', '-')} steps, {s.get('wall_seconds', nan):.0f} s wall", flush=True)
    return 3 if crashes.count else 0


if __name__ == "__main__":
    sys.exit(main())
