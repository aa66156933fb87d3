"""Work-precision with the smooth artificial-viscosity switch (issue 13 item 3): at which tolerance
does a high-order adaptive method beat the paper's modified Euler in wall time for the same error,
with the sharp switch of eq. 24 and with `--set av_switch=smooth`?

Standard SPH on experiment 04's problems (full: the drop, 1308 particles, t = 1e-3 s, and the
flat dam break, dx = 0.05 m, t = 0.05 s; --quick: 04's quick problems). For each switch, its own
reference (arkstep-verner at 04's reference tolerance, and its check one decade looser: the floor),
then
  * the paper's modified Euler at CFL 0.1, 0.2, 0.3 (default), 0.5 and on a dt ladder;
  * the adaptive 5(4), 6(5), 8(7) pairs and CVODE's Adams method over a tolerance sweep.
Error: 04's max-norm of the final positions and velocities against the reference, relative to the
scene's length and speed. Cost: integration seconds of the run (one thread; minimum of two runs
below 0.5 s) and RHS evaluations.

Crossover: for a run of an adaptive method with error e and time T, the time modified Euler needs
for the same error, T_ME(e): interpolated log-log along the lower envelope of its runs, below its
smallest error extrapolated along the envelope's last segment (its measured order), above its
largest error the time of its cheapest run (CFL 0.5, the stability limit: it cannot be cheaper).
The adaptive run wins when T < T_ME(e). The crossover tolerance of a method is the loosest rtol
from which on every tighter run of the sweep wins; the table names the error there, the time
ratio, and how T_ME was found.

Writes OUT/smooth_switch.csv (one row per run), OUT/smooth_switch_crossover.csv and
OUT/work_precision_switch.png.

usage: /usr/bin/python3 smooth_switch.py [--quick] [--out DIR]
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "lib"))
import molsphexp as mx  # noqa: E402

ts = mx.temporal_sweep()

SWITCHES = {"sharp": [], "smooth": ["--set", "av_switch=smooth"]}
ADAPTIVE = ["dormand-prince", "verner", "fehlberg-78", "cvode-adams"]
FULL_RTOL = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9]
QUICK_RTOL = [1e-3, 1e-5, 1e-7]
CFLS = [0.1, 0.2, 0.3, 0.5]
COLUMNS = ["mode", "scene", "switch", "integrator", "kind", "setting", "status", "steps", "rhs_evaluations",
           "integration_seconds_min", "err", "err_x", "err_v", "ref_floor"]


def me_time_at(me_rows, err):
    """modified Euler's time for error err, and how it was found: interpolated log-log along the
    lower envelope of its runs ("interpolated"); below its smallest error, extrapolated along the
    envelope's last segment, i.e. at its measured order ("extrapolated"); above its largest error
    (less accurate than its cheapest, stability-limited run at CFL 0.5) the time of that run ("cheapest")."""
    pts = sorted((r["err"], r["integration_seconds_min"]) for r in me_rows
                 if math.isfinite(r["err"]) and r["err"] > 0 and math.isfinite(r["integration_seconds_min"]))
    front = []  # by increasing error, each cheaper than every more accurate run
    for e, t in pts:
        if not front or t < front[-1][1]:
            front.append((e, t))
    if len(front) < 2:
        return math.nan, "none"
    le, lt = np.log([p[0] for p in front]), np.log([p[1] for p in front])
    x = math.log(err)
    if x > le[-1]:
        return float(front[-1][1]), "cheapest"
    if x >= le[0]:
        return float(np.exp(np.interp(x, le, lt))), "interpolated"
    slope = (lt[1] - lt[0]) / (le[1] - le[0])
    return float(np.exp(lt[0] + slope * (x - le[0]))), "extrapolated"


def crossover(rows):
    """Per (scene, switch, adaptive method): the crossover rtol, its error and T / T_ME there."""
    out = []
    keys = sorted({(r["scene"], r["switch"]) for r in rows})
    for scene, switch in keys:
        me = [r for r in rows if (r["scene"], r["switch"]) == (scene, switch) and r["integrator"] == "modified-euler"]
        me_min = min((r["err"] for r in me if math.isfinite(r["err"])), default=math.nan)
        for name in ADAPTIVE:
            runs = sorted((r for r in rows if (r["scene"], r["switch"], r["integrator"]) == (scene, switch, name)
                           and r["status"] == "ok"), key=lambda r: -r["setting"])  # loosest first
            wins = []
            for r in runs:
                tme, how = me_time_at(me, r["err"])
                wins.append((r, math.isfinite(tme) and r["integration_seconds_min"] < tme, tme, how))
            k = len(wins)
            while k > 0 and wins[k - 1][1]:
                k -= 1
            row = {"scene": scene, "switch": switch, "integrator": name, "crossover_rtol": math.nan,
                   "err_at_crossover": math.nan, "seconds": math.nan, "modified_euler_seconds_same_error": math.nan,
                   "ratio": math.nan, "modified_euler_time_by": "", "modified_euler_smallest_error": me_min,
                   "best_ratio": min((w[0]["integration_seconds_min"] / w[2] for w in wins if math.isfinite(w[2])),
                                     default=math.nan)}
            if k < len(wins):
                r, _, tme, how = wins[k]
                row.update({"crossover_rtol": r["setting"], "err_at_crossover": r["err"],
                            "seconds": r["integration_seconds_min"], "modified_euler_seconds_same_error": tme,
                            "ratio": r["integration_seconds_min"] / tme, "modified_euler_time_by": how})
            out.append(row)
    return out


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    fig, axes = plt.subplots(1, len(scenes), figsize=(6.5 * len(scenes), 5), squeeze=False)
    colours = {"modified-euler": "k", "dormand-prince": "tab:blue", "verner": "tab:orange",
               "fehlberg-78": "tab:green", "cvode-adams": "tab:purple"}
    for ax, scene in zip(axes[0], scenes):
        for switch, style in (("sharp", "--"), ("smooth", "-")):
            for name, c in colours.items():
                pts = sorted((r["integration_seconds_min"], r["err"]) for r in rows
                             if (r["scene"], r["switch"], r["integrator"]) == (scene, switch, name)
                             and r["status"] == "ok" and r["err"] > 0)
                if pts:
                    ax.loglog([p[0] for p in pts], [p[1] for p in pts], style, marker="o" if switch == "smooth" else "x",
                              color=c, ms=4, label=f"{name} ({switch})")
        ax.set_xlabel("integration seconds (1 thread)")
        ax.set_ylabel("max-norm error, relative")
        ax.set_title(f"{scene}, standard SPH: sharp (dashed) and smooth (solid) switch")
        ax.grid(True, which="both", alpha=0.3)
    axes[0][0].legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    print(f"figure: {path}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", type=Path, default=HERE / "out")
    opt = ap.parse_args()
    out = opt.out
    out.mkdir(parents=True, exist_ok=True)
    crashes = mx.Crashes(out / "crashes_switch.txt")
    refs_log = mx.CsvLog(out / "smooth_switch_references.csv", ts.REF_COLUMNS)
    log = mx.CsvLog(out / "smooth_switch.csv", COLUMNS)
    configs = ts.QUICK if opt.quick else ts.FULL
    rtols = QUICK_RTOL if opt.quick else FULL_RTOL
    rows = []
    t0 = time.time()
    for scene, cfg in configs.items():
        for switch, sargs in SWITCHES.items():
            ref, floor = ts.reference(scene, "standard", sargs, cfg, opt.quick, out / "switch", crashes, refs_log,
                                      switch)
            jobs = [("modified-euler", "cfl", c, ["--cfl", repr(c)]) for c in CFLS]
            jobs += [("modified-euler", "dt", cfg["dt0"] / 2 ** k, ["--dt", repr(cfg["dt0"] / 2 ** k)])
                     for k in range(cfg["low_order_levels"])]
            jobs += [(n, "rtol", r, ["--rtol", repr(r), "--initial-dt", repr(cfg["initial_dt"])])
                     for n in ADAPTIVE for r in rtols]
            for name, kind, setting, extra in jobs:
                d = out / "switch" / "runs" / scene / switch / f"{name}_{kind}_{setting:g}"
                res = mx.run_best_of(scene, d, [*ts.common(cfg), *sargs, "--threads", "1", "--integrator", name, *extra],
                                     crashes, repeats=2, repeat_below=0.5)
                s = res["summary"]
                e = mx.state_error(mx.read_final(d) if res["status"] == "ok" else None, ref, cfg["length"],
                                   cfg["speed"])
                row = {"mode": "quick" if opt.quick else "full", "scene": scene, "switch": switch, "integrator": name,
                       "kind": kind, "setting": setting, "status": res["status"], "steps": s.get("steps", ""),
                       "rhs_evaluations": s.get("rhs_evaluations", ""),
                       "integration_seconds_min": res["integration_min"], **e, "ref_floor": floor}
                log.add({**row, **mx.provenance(res)})
                rows.append(row)
                print(f"[{time.strftime('%H:%M:%S')}] {scene} {switch} {name} {kind}={setting:g}: {res['status']} "
                      f"err={e['err']:.3g} rhs={s.get('rhs_evaluations', '-')} t={res['integration_min']:.3g}",
                      flush=True)
                (d / "final.csv").unlink(missing_ok=True)
    cross = crossover(rows)
    keys = list(cross[0].keys())
    mx.write_table(out / "smooth_switch_crossover.csv", keys, cross)
    print("crossover (loosest rtol from which every tighter run beats modified Euler's time at equal error):")
    for c in cross:
        print(f"  {c['scene']:16s} {c['switch']:6s} {c['integrator']:15s} rtol {c['crossover_rtol']:<8g} "
              f"err {c['err_at_crossover']:.3g} T/T_ME {c['ratio']:.3g} ({c['modified_euler_time_by']}; ME's "
              f"smallest error {c['modified_euler_smallest_error']:.3g}; best T/T_ME {c['best_ratio']:.3g})")
    plot(rows, out / "work_precision_switch.png")
    print(f"smooth_switch.py finished in {time.time() - t0:.0f} s; {crashes.count} defect(s)")
    return 3 if crashes.count else 0


if __name__ == "__main__":
    sys.exit(main())
