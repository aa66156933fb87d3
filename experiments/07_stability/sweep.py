"""Stability limits (issue 5, experiment 4).

A. The largest stable CFL number C of every fixed-step method (the step rule
   dt = C min_i min(h / (c_i + |v_i|), sqrt(h / |a_i|)), `--cfl C`) for every formulation, on the
   drop (1308 particles, t = 0.004 s) and on the dam break (dx = 0.05 m, t = 0.2 s), by
   bracketing (doubling or halving from C = 0.5, between 1/16 and 16) and then two bisections.
   The ARKStep twins are left out: same tables, same arithmetic (experiment 04 shows equal errors).
B. Every adaptive method at loose tolerances, rtol = 1e-2, 1e-3, 1e-4: the drop over the paper's
   whole run (t = 0.008 s), the dam break over 0.2 s (standard SPH only, for the budget), with the
   paper's scheme at CFL 0.3 as the baseline.
C. The physics extremes, at the code's defaults (modified Euler, CFL 0.3), and for standard SPH
   also with an adaptive method (dormand-prince, rtol 1e-4): drop v0 = 10 .. 1000 (end time
   0.8 / v0, the same A0 t as the paper's run), gamma = 1 .. 7, sound speed 5x .. 100x the flow
   speed A0 R (through B), particle counts 50 .. 200 here (500 .. 50k are experiments/05's runs,
   read from its output), and the dam break with a taller column (H = 2, 4, 8 m, t = 1 s).

A formulation that is itself unstable over a test's time (the paper's modified Euler at CFL 0.1,
a third of the default step, already fails the criterion: a spatial or physical instability, not
a time-step one) is tested over the next shorter candidate time (A: t/2, t/4; B: 0.004, 0.002 s
for the drop), and the time used is recorded.

A run is STABLE when it ends with status ok and its final state and series hold no NaN or Inf.
The criterion is molsph's own, checked after every accepted step: no dt collapse, no
non-finite state, no particle through a wall or out of the tank, and its runaway guard
(driver/runaway_guard.hpp): the total energy never rose above its initial value by more than
energy_growth_limit of the scene's energy scale (the drop: its default 0.5 of the initial total
energy; the dam break: 0.05 of the initial potential energy, passed as --set
energy_growth_limit=0.05, the map's criterion since it was first drawn), and no step crawled
below 1e-3 of the running median. Anything else is UNSTABLE, with molsph's message as reason.

The criterion the map used before molsph had a guard is kept as a check, read from the series
at the outputs: drop: the kinetic energy never exceeds 1.5 times its initial value; dam break:
no particle penetrated or escaped and the total energy (kinetic + potential + wall + internal)
never rose by more than 5 % of the initial potential energy. A run molsph calls ok that fails
that check is a defect of the guard (logged to OUT/crashes.txt); the converse (molsph stops a
run between two outputs that look fine) is counted in `criteria_agree = 0` rows only. A crash (exit code other than 0/1/2, a
missing summary.json, NaN in the outputs of an ok run) is a defect, logged to OUT/crashes.txt.
Every run has a step cap a few times the steps of a stable run, so a collapsing step ends soon.

Writes OUT/stability_runs.csv (every run), OUT/cfl_limits.csv (the bracket of each method),
OUT/crashes.txt.

usage: /usr/bin/python3 sweep.py [--quick] [--out DIR] [--parts ABC]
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

SPATIAL_OUT = HERE.parent / "05_spatial_convergence" / "out"
KE_FACTOR = 1.5
ENERGY_RISE = 0.05
# The code's own bound per scene (energy_growth_limit); None: the scene's default.
GUARD_LIMIT = {"elliptical-drop": None, "dam-break": ENERGY_RISE}

# Part A writes outputs (and checks the criterion) every t_end / 5 only: molsph ends every step
# at an output time, so a finer output grid would cap the step and hide the CFL limit (the rows
# record mean_dt; dt_clipped flags a run whose mean step reached the output interval).
# `horizons`: the candidate end times, longest first. A formulation that is itself unstable over
# the longest (the paper's modified Euler at CFL 0.1 fails the criterion: a physical or
# spatial instability, not a time-step one) is tested over the next; see Sweep.horizon.
FULL = {
    "elliptical-drop": dict(base=[], horizons=(0.004, 0.002, 0.001), bisections=2),
    "dam-break": dict(base=["--set", "dx=0.05"], horizons=(0.2, 0.1, 0.05), bisections=2),
}
QUICK = {
    "elliptical-drop": dict(base=["--set", "particles=300"], horizons=(0.002, 0.001), bisections=1),
    "dam-break": dict(base=["--set", "dx=0.1"], horizons=(0.1, 0.05), bisections=1),
}
# part B: the drop over the paper's whole run where the formulation survives it
B_HORIZONS = {False: {"elliptical-drop": (0.008, 0.004, 0.002), "dam-break": (0.2, 0.1)},
              True: {"elliptical-drop": (0.002, 0.001), "dam-break": (0.1, 0.05)}}
# expected steps of a stable run at CFL 1 per second of simulated time (measured: the drop at
# 1308 particles takes 700 steps to 0.008 s at CFL 0.3; the dam break at dx = 0.05 about 1000
# steps a second at CFL 0.3); runs are capped at a few times that, so a collapsing step ends soon
STEPS_PER_S_AT_CFL1 = {"elliptical-drop": 700 * 0.3 / 0.008, "dam-break": 1000 * 0.3 / 1.0}
QUICK_FIXED = ["modified-euler", "rk4"]
QUICK_ADAPTIVE = ["dormand-prince", "cvode-adams"]
C_START, C_MIN, C_MAX = 0.5, 1.0 / 16, 16.0
LOOSE_RTOL = [1e-2, 1e-3, 1e-4]

COLUMNS = ["mode", "part", "scene", "formulation", "integrator", "axis", "value", "step_control", "t_end",
           "status", "stable", "reason", "message", "steps", "rhs_evaluations", "rejected_steps", "mean_dt",
           "dt_clipped",
           "wall_seconds", "ke_max_ratio", "energy_rise", "largest_energy_rise", "posthoc_stable", "criteria_agree",
           "max_penetrated", "max_escaped", "a_error", "ab_error", "max_ab_error", "particles", "c0", "defect"]
LIMIT_COLUMNS = ["mode", "scene", "formulation", "integrator", "theoretical_order", "stages", "t_end", "cfl_stable",
                 "cfl_unstable", "cfl_per_stage", "runs", "non_monotonic", "reason_at_unstable"]


def posthoc(scene: str, res: dict) -> tuple[dict, list]:
    """The map's criterion before molsph had a guard, from the series at the outputs."""
    s, d = res["summary"], res["dir"]
    out = {"ke_max_ratio": math.nan, "energy_rise": math.nan, "max_penetrated": s.get("max_penetrated", ""),
           "max_escaped": s.get("max_escaped", "")}
    ser = mx.read_series(d)
    reasons = []
    if scene == "elliptical-drop":
        ke = ser.get("kinetic_energy", np.array([]))
        if ke.size and ke[0] > 0:
            out["ke_max_ratio"] = float(np.max(ke) / ke[0])
            if not out["ke_max_ratio"] <= KE_FACTOR:
                reasons.append(f"kinetic energy reached {out['ke_max_ratio']:.3g} x its initial value")
    else:
        parts = [ser.get(k) for k in ("kinetic_energy", "potential_energy", "wall_energy", "internal_energy")]
        if all(p is not None and p.size for p in parts):
            e = sum(parts)
            out["energy_rise"] = float((np.max(e) - e[0]) / parts[1][0])
            if not out["energy_rise"] <= ENERGY_RISE:
                reasons.append(f"total energy rose by {out['energy_rise']:.3g} x the initial potential energy")
        if mx.fnum(s.get("max_penetrated", 0)) > 0:
            reasons.append(f"{s['max_penetrated']:g} particle(s) penetrated a wall")
        if mx.fnum(s.get("max_escaped", 0)) > 0:
            reasons.append(f"{s['max_escaped']:g} particle(s) escaped the tank")
    return out, reasons


def judge(scene: str, res: dict, crashes) -> dict:
    """The stability criterion of the module docstring: {'stable': 0/1, 'reason': text, ...}."""
    out, reasons = posthoc(scene, res)
    out["largest_energy_rise"] = res["summary"].get("largest_energy_rise", "")
    out["posthoc_stable"] = int(not reasons)
    if res["status"] != "ok":
        why = res["message"] or res["status"]
        out["criteria_agree"] = int(not out["posthoc_stable"])
        return {**out, "stable": 0, "reason": f"{res['status']}: {why}"[:160]}
    if res["defect"]:
        return {**out, "stable": 0, "reason": f"defect: {res['defect']}", "criteria_agree": ""}
    out["criteria_agree"] = out["posthoc_stable"]
    if reasons:
        crashes.record(res.get("cmd", str(res["dir"])),
                       f"molsph's guard called a run ok that the map's check calls unstable ({'; '.join(reasons)})")
        return {**out, "stable": 0, "reason": "guard missed: " + "; ".join(reasons)}
    return {**out, "stable": 1, "reason": "ok"}


class Sweep:
    def __init__(self, opt):
        self.quick = opt.quick
        self.out = Path(opt.out)
        self.crashes = mx.Crashes(self.out / "crashes.txt")
        self.log = mx.CsvLog(self.out / "stability_runs.csv", COLUMNS)
        self.reg = mx.registry()
        self.n = 0
        self.probes = {}

    def run(self, part, scene, form, name, axis, value, args, step_control, out_every=None, cap=None):
        self.n += 1
        d = self.out / "runs" / f"{self.n:05d}"
        extra = ["--max-steps", str(int(cap))] if cap else []
        if GUARD_LIMIT.get(scene) is not None:
            extra += ["--set", f"energy_growth_limit={GUARD_LIMIT[scene]}"]
        res = mx.run(scene, d, ["--formulation", form, "--integrator", name, *args, *extra], self.crashes,
                     timeout=1800)
        j = judge(scene, res, self.crashes)
        s = res["summary"]
        steps = mx.fnum(s.get("steps"))
        t_reached = mx.fnum(s.get("t_reached"))
        row = {"mode": "quick" if self.quick else "full", "part": part, "scene": scene, "formulation": form,
               "integrator": name, "axis": axis, "value": value, "step_control": step_control,
               "t_end": s.get("t_end", ""), "status": res["status"], "message": res["message"][:200],
               "steps": s.get("steps", ""), "rhs_evaluations": s.get("rhs_evaluations", ""),
               "rejected_steps": s.get("rejected_steps", ""),
               "mean_dt": t_reached / steps if steps and steps == steps and steps > 0 else math.nan,
               "dt_clipped": int(bool(out_every and steps and steps == steps and steps > 0 and
                                      t_reached / steps >= 0.95 * out_every)),
               "wall_seconds": s.get("wall_seconds", ""), "a_error": s.get("a_error", ""),
               "ab_error": s.get("ab_error", ""), "max_ab_error": s.get("max_ab_error", ""),
               "particles": s.get("particles", ""), "c0": s.get("c0", ""), "defect": res["defect"], **j,
               **mx.provenance(res)}
        self.log.add(row)
        print(f"[{time.strftime('%H:%M:%S')}] {part} {scene} {form} {name} {axis}={value}: {res['status']} "
              f"stable={j['stable']} ({j['reason'][:70]}) steps={s.get('steps', '-')}", flush=True)
        for f in ("final.csv", "series.csv"):
            (d / f).unlink(missing_ok=True)
        return row

    # ---- A
    def horizon(self, part, scene, form, base, horizons, every_frac):
        """The longest candidate end time over which the formulation passes the criterion with the
        paper's modified Euler at CFL 0.1 (a third of the default step); None if none does."""
        for T in horizons:
            key = (scene, form, T)
            if key not in self.probes:
                args = [*base, "--t-end", repr(T), "--output-every", repr(T * every_frac)]
                cap = 3 * STEPS_PER_S_AT_CFL1[scene] * T / 0.1 + 500
                self.probes[key] = self.run(part, scene, form, "modified-euler", "probe", T,
                                            [*args, "--cfl", "0.1"], "cfl 0.1 (probe)", cap=cap)
            if self.probes[key]["stable"] == 1:
                return T
        return None

    def cfl_limit(self, scene, form, name, cfg, T, limits):
        tried = {}
        every = T / 5
        args = [*cfg["base"], "--t-end", repr(T), "--output-every", repr(every)]

        def test(c):
            if c not in tried:
                cap = 20 * STEPS_PER_S_AT_CFL1[scene] * T / c + 500
                tried[c] = self.run("A", scene, form, name, "cfl", c, [*args, "--cfl", repr(c)], f"cfl {c:g}",
                                    out_every=every, cap=cap)
            return tried[c]["stable"] == 1

        c = C_START
        if test(c):
            lo, hi = c, None
            while hi is None and c < C_MAX:
                c *= 2
                if test(c):
                    lo = c
                else:
                    hi = c
        else:
            lo, hi = None, c
            while lo is None and c > C_MIN:
                c /= 2
                if test(c):
                    lo = c
                else:
                    hi = c
        if lo is not None and hi is not None:
            for _ in range(cfg["bisections"]):
                mid = 0.5 * (lo + hi)
                if test(mid):
                    lo = mid
                else:
                    hi = mid
        stable_cs = sorted(k for k, r in tried.items() if r["stable"])
        unstable_cs = sorted(k for k, r in tried.items() if not r["stable"])
        non_mono = bool(stable_cs and unstable_cs and min(unstable_cs) < max(stable_cs))
        info = self.reg["integrators"][name]
        st = mx.stages(info)
        if lo is not None and mx.fnum(tried[lo]["steps"]) > 0:  # measured: FSAL tables reuse a stage
            # evaluations a step, measured; the floor drops the few extra evaluations at the start
            # and for the step rule at output times, which a short run does not amortise
            st = math.floor(mx.fnum(tried[lo]["rhs_evaluations"]) / mx.fnum(tried[lo]["steps"]) + 0.05)
        limits.add({"mode": "quick" if self.quick else "full", "scene": scene, "formulation": form,
                    "integrator": name, "theoretical_order": info["order"], "stages": st, "t_end": T,
                    "cfl_stable": lo if lo is not None else math.nan,
                    "cfl_unstable": hi if hi is not None else math.nan,
                    "cfl_per_stage": lo / st if lo is not None else math.nan, "runs": len(tried),
                    "non_monotonic": int(non_mono),
                    "reason_at_unstable": tried[hi]["reason"] if hi is not None else "",
                    # the bracket's provenance: that of its run at the largest stable C (or the
                    # smallest unstable one); every run of the bracket is in stability_runs.csv
                    **{k: tried[lo if lo is not None else hi][k] for k in mx.PROVENANCE_COLUMNS}})

    def part_a(self):
        limits = mx.CsvLog(self.out / "cfl_limits.csv", LIMIT_COLUMNS)
        cfgs = QUICK if self.quick else FULL
        fixed = [n for n, i in self.reg["integrators"].items()
                 if i["fixed"] and not i["alias_of"] and not n.startswith("arkstep-")]
        if self.quick:
            fixed = [n for n in fixed if n in QUICK_FIXED]
        for scene, cfg in cfgs.items():
            if scene not in self.reg["scenes"]:
                continue
            for form in self.reg["formulations"]:
                T = self.horizon("A", scene, form, cfg["base"], cfg["horizons"], 0.2)
                if T is None:
                    for name in fixed:
                        limits.add({"mode": "quick" if self.quick else "full", "scene": scene, "formulation": form,
                                    "integrator": name, "theoretical_order": self.reg["integrators"][name]["order"],
                                    "stages": mx.stages(self.reg["integrators"][name]), "t_end": cfg["horizons"][-1],
                                    "cfl_stable": math.nan, "cfl_unstable": math.nan, "cfl_per_stage": math.nan,
                                    "runs": 0, "non_monotonic": 0,
                                    "reason_at_unstable": "the formulation fails the criterion at CFL 0.1 already"})
                    continue
                for name in fixed:
                    self.cfl_limit(scene, form, name, cfg, T, limits)

    # ---- B
    def part_b(self):
        """Adaptive methods at rtol 1e-2 .. 1e-4: the drop over the paper's whole run (t = 0.008 s)
        or the longest horizon its formulation survives, the dam break over 0.2 s; the paper's
        scheme at CFL 0.3 as the baseline. Outputs every t_end / 10 so that the output grid does not
        cap the step."""
        adaptive = [n for n, i in self.reg["integrators"].items()
                    if i["adaptive"] and not i["alias_of"] and not n.startswith("arkstep-")]
        if self.quick:
            adaptive = [n for n in adaptive if n in QUICK_ADAPTIVE]
        cfgs = QUICK if self.quick else FULL
        for scene, init in (("elliptical-drop", "1e-7"), ("dam-break", "1e-6")):
            if scene not in self.reg["scenes"]:
                continue
            # the budget: the dam break's loose tolerances with standard SPH only
            for form in (self.reg["formulations"] if scene == "elliptical-drop" else ["standard"]):
                T = self.horizon("B", scene, form, cfgs[scene]["base"], B_HORIZONS[self.quick][scene], 0.1)
                if T is None:
                    continue
                every = T / 10
                args = [*cfgs[scene]["base"], "--t-end", repr(T), "--output-every", repr(every)]
                cap = 5 * STEPS_PER_S_AT_CFL1[scene] * T / 0.3 + 1000
                self.run("B", scene, form, "modified-euler", "rtol", "cfl 0.3", [*args, "--cfl", "0.3"], "cfl 0.3",
                         out_every=every, cap=cap)
                for name in adaptive:
                    for r in LOOSE_RTOL:
                        self.run("B", scene, form, name, "rtol", r, [*args, "--rtol", repr(r), "--initial-dt", init],
                                 f"rtol {r:g}", out_every=every, cap=cap)

    # ---- C
    def part_c(self):
        forms = self.reg["formulations"] if not self.quick else ["standard"]
        U, rho0, gamma0 = 100.0, 1000.0, 7.0  # flow speed A0 R, the paper's rho0 and gamma
        axes = []  # (axis, value, args, t_end, step factor: expected steps relative to the default run)
        for v0 in (10, 30, 100, 300, 1000):
            axes.append(("v0", v0, ["--set", f"v0={v0}", "--t-end", repr(0.8 / v0)], 0.8 / v0, 1.0))
        for g in (1, 2, 4, 7):
            axes.append(("gamma", g, ["--set", f"gamma={g}"], 0.008, 1.0))
        for ratio in (5, 10, 20, 50, 100):
            b = (ratio * U) ** 2 * rho0 / gamma0
            axes.append(("c0_over_U", ratio, ["--set", f"B={b:.6g}"], 0.008, ratio / 14.0))
        for n in (50, 100, 200):
            axes.append(("particles", n, ["--set", f"particles={n}"], 0.008, 1.0))
        if self.quick:
            keep = {("v0", 30), ("v0", 1000), ("gamma", 1), ("c0_over_U", 5), ("c0_over_U", 100), ("particles", 50)}
            axes = [(ax, v, [*a, *(["--set", "particles=300"] if ax != "particles" else [])], t, f)
                    for ax, v, a, t, f in axes if (ax, v) in keep]
        controls = [("modified-euler", ["--cfl", "0.3"], "cfl 0.3"),
                    ("dormand-prince", ["--rtol", "1e-4", "--initial-dt", "1e-7"], "rtol 1e-4")]
        for form in forms:
            for axis, value, args, t_end, factor in axes:
                cap = 3 * STEPS_PER_S_AT_CFL1["elliptical-drop"] * t_end / 0.3 * max(1.0, factor) + 1000
                for name, sargs, label in (controls if form == "standard" else controls[:1]):
                    self.run("C", "elliptical-drop", form, name, axis, value,
                             [*args, "--output-every", repr(t_end / 20), *sargs], label, cap=cap)
        if not self.quick:
            self.import_spatial()
        if "dam-break" in self.reg["scenes"]:
            heights, dx, t_end = ((2, 4, 8), "0.05", 1.0) if not self.quick else ((4,), "0.1", 0.2)
            for form in forms:
                for H in heights:
                    args = ["--set", f"dx={dx}", "--set", f"column_height={H}", "--set", f"tank_height={4 * H}",
                            "--t-end", repr(t_end), "--output-every", repr(t_end / 50)]
                    cap = 3 * STEPS_PER_S_AT_CFL1["dam-break"] * t_end / 0.3 * math.sqrt(H / 2) + 1000
                    self.run("C", "dam-break", form, "modified-euler", "column_height", H, [*args, "--cfl", "0.3"],
                             "cfl 0.3", cap=cap)

    def import_spatial(self):
        """Particle counts 500 .. 50k: experiments/05's runs (modified Euler, CFL 0.3, t = 0.008 s),
        judged by the same criterion from the summary and series it kept."""
        path = SPATIAL_OUT / "spatial.csv"
        if not path.exists():
            print("07: experiments/05 has no output; the particle-count axis stops at 200", flush=True)
            return
        for r in mx.read_csv(path):
            if r["mode"] != ("quick" if self.quick else "full") or mx.fnum(r["cfl"]) != 0.3:
                continue
            row = {c: r.get(c, "") for c in COLUMNS}
            row.update({"mode": r["mode"], "part": "C", "scene": "elliptical-drop", "integrator": "modified-euler",
                        "axis": "particles", "value": r["target_particles"], "step_control": "cfl 0.3 (from 05)",
                        "stable": r["stable"], "reason": "ok" if r["stable"] == "1" else
                        (r["message"] or f"kinetic energy {r['ke_max_ratio']} x initial"),
                        "mean_dt": mx.fnum(r["t_reached"]) / mx.fnum(r["steps"]) if mx.fnum(r["steps"]) > 0 else "",
                        "c0": ""})
            row.update({c: r[c] for c in mx.PROVENANCE_COLUMNS})
            self.log.add(row)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=str(HERE / "out"))
    ap.add_argument("--parts", default="ABC")
    opt = ap.parse_args()
    Path(opt.out).mkdir(parents=True, exist_ok=True)
    for stale in ("crashes.txt", "notes.txt"):
        (Path(opt.out) / stale).unlink(missing_ok=True)
    sw = Sweep(opt)
    t0 = time.time()
    if "A" in opt.parts:
        sw.part_a()
    if "B" in opt.parts:
        sw.part_b()
    if "C" in opt.parts:
        sw.part_c()
    print(f"sweep finished in {time.time() - t0:.0f} s; {sw.crashes.count} defect(s)", flush=True)
    return 3 if sw.crashes.count else 0


if __name__ == "__main__":
    sys.exit(main())
