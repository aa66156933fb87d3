"""Temporal convergence of every fixed-step method, per formulation (issue 5, experiment 1).

For each scene and formulation: a tight-tolerance reference (arkstep-verner at rtol 1e-14 for the
drop, 1e-13 for the dam break, and a second one ten times looser whose distance to the first is
the reference's error floor), then every
integrator that can run at a fixed step over a ladder dt0 / 2^k, k = 0, 1, ... (the ARKStep
twins of the tables ERKStep runs correctly get two rungs, enough to show that both steppers give
the same numbers; the ARKStep names of the tables molsph already runs through ARKStep are
aliases, checked bit for bit once, out/aliases.csv). The error is the
max-norm distance of the final positions and velocities to the reference (ids matched), scaled by
the scene's length and speed. A ladder stops early once the error is below twice the floor.

Writes OUT/temporal.csv (one row per run), OUT/references.csv, OUT/aliases.csv and
OUT/crashes.txt (defects only). The fits are made by plot.py.

usage: /usr/bin/python3 sweep.py [--quick] [--out DIR]
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "lib"))
import molsphexp as mx  # noqa: E402

FULL = {
    "elliptical-drop": dict(args=[], T=1e-3, dt0=1e-5, levels=4, low_order_levels=5,
                            length=1.0, speed=100.0, initial_dt=1e-7, ref_rtol=(1e-14, 1e-13)),
    "dam-break": dict(args=["--set", "dx=0.05"], T=0.05, dt0=2.5e-4, levels=4, low_order_levels=4,
                      length=2.0, speed=math.sqrt(2 * 9.81 * 2.0), initial_dt=1e-6, ref_rtol=(1e-13, 1e-12)),
}
QUICK = {
    "elliptical-drop": dict(args=["--set", "particles=300"], T=2e-4, dt0=1e-5, levels=3, low_order_levels=3,
                            length=1.0, speed=100.0, initial_dt=1e-7, ref_rtol=(1e-11, 1e-10)),
    "dam-break": dict(args=["--set", "dx=0.1"], T=0.01, dt0=5e-4, levels=3, low_order_levels=3,
                      length=2.0, speed=math.sqrt(2 * 9.81 * 2.0), initial_dt=1e-6, ref_rtol=(1e-11, 1e-10)),
}
QUICK_METHODS = ["modified-euler", "midpoint", "verlet", "rk4", "dormand-prince"]
# the order-reduction diagnosis (full mode, drop, standard formulation): the same ladder with
# the artificial viscosity off (no v.r < 0 switch), with the C2-smoother Wendland kernel, and
# with the viscosity kept but its switch smoothed (issue 13 item 3): the C^2 ramp of mu_ij
# (av_switch=smooth-c2, the smooth switch until 2026-12-18; paper/data/temporal_orders.md) on the
# cubic spline and on Wendland C2 (the spline alone limits Verner to ~5.2), and the C^4 ramp
# (av_switch=smooth since; its orders also by ramp_order.py)
DIAG_METHODS = ["rk4", "dormand-prince", "verner"]
DIAG_VARIANTS = {
    "alpha=0": ["--set", "alpha=0"],
    "alpha=0,wendland-c2": ["--set", "alpha=0", "--kernel", "wendland-c2"],
    "av_switch=smooth-c2": ["--set", "av_switch=smooth-c2"],
    "av_switch=smooth-c2,wendland-c2": ["--set", "av_switch=smooth-c2", "--kernel", "wendland-c2"],
    "av_switch=smooth": ["--set", "av_switch=smooth"],
}

COLUMNS = ["mode", "scene", "formulation", "variant", "integrator", "theoretical_order", "dt", "t_end",
           "status", "message", "steps", "rhs_evaluations", "rejected_steps", "wall_seconds_min",
           "integration_seconds_min", "repeats", "err", "err_x", "err_v", "err_x_rms", "err_v_rms",
           "ref_floor", "a_error", "ab_error", "defect"]
REF_COLUMNS = ["mode", "scene", "formulation", "variant", "integrator", "rtol", "t_end", "status", "message",
               "steps", "rhs_evaluations", "rejected_steps", "wall_seconds", "floor_err", "floor_err_x",
               "floor_err_v", "defect"]
ALIAS_COLUMNS = ["mode", "scene", "formulation", "alias", "target", "dt", "status_alias", "status_target",
                 "max_abs_difference", "rhs_alias", "rhs_target", "defect"]


def common(cfg):
    return [*cfg["args"], "--t-end", repr(cfg["T"]), "--output-every", repr(cfg["T"])]


def reference(scene, form, variant_args, cfg, quick, out, crashes, refs_log, variant):
    """Runs the reference and its check; returns (final array or None, floor)."""
    rtol, check = cfg["ref_rtol"]
    tag = f"{scene}/{form}/{variant}"
    rows = {}
    for label, r in (("ref", rtol), ("check", check)):
        d = out / "runs" / scene / form / variant / f"{label}_{r:g}"
        res = mx.run(scene, d, [*common(cfg), "--formulation", form, *variant_args, "--integrator",
                                "arkstep-verner", "--rtol", repr(r), "--initial-dt", repr(cfg["initial_dt"])],
                     crashes, timeout=1800)
        rows[label] = (res, d, r)
    ref_res, ref_dir, _ = rows["ref"]
    ref = mx.read_final(ref_dir) if ref_res["status"] == "ok" else None
    chk = mx.read_final(rows["check"][1]) if rows["check"][0]["status"] == "ok" else None
    fl = mx.state_error(chk, ref, cfg["length"], cfg["speed"])
    for label, (res, d, r) in rows.items():
        s = res["summary"]
        refs_log.add({"mode": "quick" if quick else "full", "scene": scene, "formulation": form, "variant": variant,
                      "integrator": "arkstep-verner", "rtol": r, "t_end": cfg["T"], "status": res["status"],
                      "message": res["message"], "steps": s.get("steps", ""),
                      "rhs_evaluations": s.get("rhs_evaluations", ""), "rejected_steps": s.get("rejected_steps", ""),
                      "wall_seconds": s.get("wall_seconds", ""),
                      "floor_err": fl["err"] if label == "ref" else "", "floor_err_x": fl["err_x"] if label == "ref" else "",
                      "floor_err_v": fl["err_v"] if label == "ref" else "", "defect": res["defect"],
                      **mx.provenance(res)})
    print(f"[{time.strftime('%H:%M:%S')}] reference {tag}: {ref_res['status']}, floor {fl['err']:.3g}", flush=True)
    return ref, fl["err"]


def ladder(scene, form, variant, variant_args, name, info, cfg, quick, out, crashes, log, ref, floor):
    low = info["order"] <= 2
    n = cfg["low_order_levels"] if low else cfg["levels"]
    if name.startswith("arkstep-"):
        n = min(n, 2)  # the same table as its ERKStep twin: two steps show the two agree
    for k in range(n):
        dt = cfg["dt0"] / 2 ** k
        d = out / "runs" / scene / form / variant / f"{name}_{k}"
        res = mx.run_best_of(scene, d, [*common(cfg), "--formulation", form, *variant_args, "--integrator", name,
                                        "--dt", repr(dt)], crashes, repeats=2, repeat_below=0.5)
        s = res["summary"]
        e = mx.state_error(mx.read_final(d) if res["status"] == "ok" else None, ref, cfg["length"], cfg["speed"])
        log.add({"mode": "quick" if quick else "full", "scene": scene, "formulation": form, "variant": variant,
                 "integrator": name, "theoretical_order": info["order"], "dt": dt, "t_end": cfg["T"],
                 "status": res["status"], "message": res["message"], "steps": s.get("steps", ""),
                 "rhs_evaluations": s.get("rhs_evaluations", ""), "rejected_steps": s.get("rejected_steps", ""),
                 "wall_seconds_min": res["wall_min"], "integration_seconds_min": res["integration_min"],
                 "repeats": res["repeats"], **e, "ref_floor": floor, "a_error": s.get("a_error", ""),
                 "ab_error": s.get("ab_error", ""), "defect": res["defect"], **mx.provenance(res)})
        print(f"[{time.strftime('%H:%M:%S')}]   {scene} {form} {variant} {name} dt={dt:.3g}: {res['status']} "
              f"err={e['err']:.3g} rhs={s.get('rhs_evaluations', '-')} wall={res['wall_min']:.3g}", flush=True)
        (d / "final.csv").unlink(missing_ok=True)
        if math.isfinite(e["err"]) and math.isfinite(floor) and e["err"] < 2 * floor and k >= 1:
            break


def check_aliases(reg, scene, form, cfg, quick, out, crashes, log):
    """`arkstep-NAME` for the tables molsph already runs through ARKStep: the same code path as
    `NAME`; checked once, bit for bit, at dt0."""
    for alias, info in reg["integrators"].items():
        target = info["alias_of"]
        if not target:
            continue
        dirs, res = {}, {}
        for name in (alias, target):
            dirs[name] = out / "runs" / scene / form / "alias" / name
            res[name] = mx.run(scene, dirs[name], [*common(cfg), "--formulation", form, "--integrator", name,
                                                    "--dt", repr(cfg["dt0"])], crashes)
        a, b = mx.read_final(dirs[alias]), mx.read_final(dirs[target])
        diff = float(abs(a - b).max()) if a is not None and b is not None and a.shape == b.shape else math.nan
        log.add({"mode": "quick" if quick else "full", "scene": scene, "formulation": form, "alias": alias,
                 "target": target, "dt": cfg["dt0"], "status_alias": res[alias]["status"],
                 "status_target": res[target]["status"], "max_abs_difference": diff,
                 "rhs_alias": res[alias]["summary"].get("rhs_evaluations", ""),
                 "rhs_target": res[target]["summary"].get("rhs_evaluations", ""),
                 "defect": res[alias]["defect"] or res[target]["defect"], **mx.provenance(res[alias])})
        print(f"  alias {alias} vs {target}: max |difference| = {diff:.3g}", flush=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=str(HERE / "out"))
    ap.add_argument("--scenes", default="", help="comma-separated subset of scenes (development)")
    ap.add_argument("--formulations", default="", help="comma-separated subset of formulations (development)")
    ap.add_argument("--no-diagnosis", action="store_true", help="skip the diagnosis ladders (DIAG_VARIANTS)")
    ap.add_argument("--diagnosis-only", action="append", default=[], metavar="VARIANT",
                    help="a DIAG_VARIANTS entry to run alone, repeatable (no default ladders, no alias check)")
    opt = ap.parse_args()
    out = Path(opt.out)
    out.mkdir(parents=True, exist_ok=True)
    for stale in ("crashes.txt", "notes.txt"):
        (out / stale).unlink(missing_ok=True)
    crashes = mx.Crashes(out / "crashes.txt")
    reg = mx.registry()
    configs = QUICK if opt.quick else FULL
    scenes = [s for s in configs if s in reg["scenes"]]
    if opt.scenes:
        scenes = [s for s in scenes if s in opt.scenes.split(",")]
    log = mx.CsvLog(out / "temporal.csv", COLUMNS)
    refs_log = mx.CsvLog(out / "references.csv", REF_COLUMNS)
    alias_log = mx.CsvLog(out / "aliases.csv", ALIAS_COLUMNS)
    methods = {n: i for n, i in reg["integrators"].items() if i["fixed"] and not i["alias_of"]}
    if opt.quick:
        methods = {n: i for n, i in methods.items() if n in QUICK_METHODS}
    only = opt.diagnosis_only
    unknown = [v for v in only if v not in DIAG_VARIANTS]
    if unknown:
        ap.error(f"unknown diagnosis variant(s) {unknown}; known: {list(DIAG_VARIANTS)}")
    t0 = time.time()
    for scene in scenes:
        cfg = configs[scene]
        for form in [f for f in reg["formulations"] if not only and (not opt.formulations or f in opt.formulations.split(","))]:
            ref, floor = reference(scene, form, [], cfg, opt.quick, out, crashes, refs_log, "default")
            for name, info in methods.items():
                ladder(scene, form, "default", [], name, info, cfg, opt.quick, out, crashes, log, ref, floor)
        if scene == "elliptical-drop" and not opt.quick and not opt.no_diagnosis:
            if not only:
                check_aliases(reg, scene, "standard", cfg, opt.quick, out, crashes, alias_log)
            for variant, vargs in DIAG_VARIANTS.items():
                if only and variant not in only:
                    continue
                ref, floor = reference(scene, "standard", vargs, cfg, opt.quick, out, crashes, refs_log, variant)
                for name in DIAG_METHODS:
                    ladder(scene, "standard", variant, vargs, name, reg["integrators"][name], cfg, opt.quick, out,
                           crashes, log, ref, floor)
    print(f"sweep finished in {time.time() - t0:.0f} s; {crashes.count} defect(s)", flush=True)
    return 3 if crashes.count else 0


if __name__ == "__main__":
    sys.exit(main())
