"""Work-precision data for every integrator and formulation (issue 5, experiment 3).

Same problems, end times and references as experiments/04_temporal_convergence (whose fixed-step
dt ladders are the fixed-step half of the diagrams, read from its out/temporal.csv). This sweep
adds:
  * every adaptive integrator (every ERK table with an embedding through ERKStep, the ARKStep
    duplicates that are a different code path, cvode-adams) over a tolerance sweep;
  * every fixed-step integrator at the code's default step rule, CFL 0.3, and the paper's
    modified-Euler scheme also at CFL 0.1, 0.2, 0.5.
Errors are against 04's reference final state, in the same max-norm measure. Timing: minimum of
two runs when a run takes less than 0.5 s, else one run.

Writes OUT/wp.csv (one row per run, with provenance) and OUT/crashes.txt (defects only).

usage: /usr/bin/python3 sweep.py [--quick] [--out DIR] [--temporal-out DIR]
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "lib"))
import molsphexp as mx  # noqa: E402

T04 = HERE.parent / "04_temporal_convergence"
ts = mx.temporal_sweep()

# tolerance sweeps by order: a second-order pair at rtol 1e-9 would take ~1e5 steps for nothing
FULL_RTOL = {2: [1e-3, 1e-4, 1e-5, 1e-6], 3: [1e-3, 1e-5, 1e-7, 1e-8], 4: [1e-3, 1e-5, 1e-7, 1e-9]}
QUICK_RTOL = {2: [1e-3, 1e-5], 3: [1e-3, 1e-5, 1e-7], 4: [1e-3, 1e-5, 1e-7]}


def tolerances(table, order):
    return table[min(max(order, 2), 4)]
QUICK_ADAPTIVE = ["bogacki-shampine", "dormand-prince", "verner", "cvode-adams"]
PAPER_CFLS = [0.1, 0.2, 0.3, 0.5]
DEFAULT_CFL = 0.3

COLUMNS = ["mode", "scene", "formulation", "integrator", "kind", "setting", "t_end", "theoretical_order",
           "status", "message", "steps", "rhs_evaluations", "rejected_steps", "wall_seconds_min",
           "integration_seconds_min", "repeats", "err", "err_x", "err_v", "err_x_rms", "err_v_rms", "ref_floor",
           "a_error", "ab_error", "defect"]


def ensure_temporal(quick: bool, temporal_out: Path):
    """04's output in the same mode, running 04's sweep when it is missing or of the other mode."""
    csv_path = temporal_out / "temporal.csv"
    want = "quick" if quick else "full"
    if csv_path.exists():
        rows = mx.read_csv(csv_path)
        if rows and all(r["mode"] == want for r in rows):
            return
    print(f"06: running experiments/04 ({want}) first, for its references and dt ladders", flush=True)
    cmd = ["/usr/bin/python3", str(T04 / "sweep.py"), "--out", str(temporal_out)] + (["--quick"] if quick else [])
    subprocess.run(cmd, check=False)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=str(HERE / "out"))
    ap.add_argument("--temporal-out", default=str(T04 / "out"))
    ap.add_argument("--formulations", default="", help="comma-separated subset (development)")
    opt = ap.parse_args()
    out, tout = Path(opt.out), Path(opt.temporal_out)
    out.mkdir(parents=True, exist_ok=True)
    ensure_temporal(opt.quick, tout)
    for stale in ("crashes.txt", "notes.txt"):
        (out / stale).unlink(missing_ok=True)
    crashes = mx.Crashes(out / "crashes.txt")
    reg = mx.registry()
    configs = ts.QUICK if opt.quick else ts.FULL
    refs = mx.read_csv(tout / "references.csv")
    ints = reg["integrators"]
    adaptive = [n for n, i in ints.items() if i["adaptive"] and not i["alias_of"]]
    fixed = [n for n, i in ints.items() if i["fixed"] and not i["alias_of"]]
    if opt.quick:
        adaptive = [n for n in adaptive if n in QUICK_ADAPTIVE]
        fixed = [n for n in fixed if n in ts.QUICK_METHODS]
    rtols = QUICK_RTOL if opt.quick else FULL_RTOL
    cap = {"elliptical-drop": 20000, "dam-break": 40000}
    log = mx.CsvLog(out / "wp.csv", COLUMNS)
    t0 = time.time()
    forms = [f for f in reg["formulations"] if not opt.formulations or f in opt.formulations.split(",")]
    for scene, cfg in configs.items():
        if scene not in reg["scenes"]:
            continue
        for form in forms:
            ref_dir = tout / "runs" / scene / form / "default" / f"ref_{cfg['ref_rtol'][0]:g}"
            ref = mx.read_final(ref_dir)
            floor = next((mx.fnum(r["floor_err"]) for r in refs if r["scene"] == scene and r["formulation"] == form
                          and r["variant"] == "default" and r["floor_err"] != ""), float("nan"))
            jobs = [(n, "adaptive", r, ["--rtol", repr(r), "--initial-dt", repr(cfg["initial_dt"]),
                                        "--max-steps", str(cap[scene])])
                    for n in adaptive for r in tolerances(rtols, ints[n]["order"])]
            jobs += [(n, "cfl", DEFAULT_CFL, ["--cfl", repr(DEFAULT_CFL)]) for n in fixed]
            jobs += [("modified-euler", "cfl", c, ["--cfl", repr(c)]) for c in PAPER_CFLS if c != DEFAULT_CFL]
            for name, kind, setting, extra in jobs:
                d = out / "runs" / scene / form / f"{name}_{kind}_{setting:g}"
                res = mx.run_best_of(scene, d, [*ts.common(cfg), "--formulation", form, "--integrator", name, *extra],
                                     crashes, repeats=2, repeat_below=0.5)
                s = res["summary"]
                e = mx.state_error(mx.read_final(d) if res["status"] == "ok" else None, ref, cfg["length"],
                                   cfg["speed"])
                log.add({"mode": "quick" if opt.quick else "full", "scene": scene, "formulation": form,
                         "integrator": name, "kind": kind, "setting": setting, "t_end": cfg["T"],
                         "theoretical_order": ints[name]["order"], "status": res["status"], "message": res["message"],
                         "steps": s.get("steps", ""), "rhs_evaluations": s.get("rhs_evaluations", ""),
                         "rejected_steps": s.get("rejected_steps", ""), "wall_seconds_min": res["wall_min"],
                         "integration_seconds_min": res["integration_min"], "repeats": res["repeats"], **e,
                         "ref_floor": floor, "a_error": s.get("a_error", ""), "ab_error": s.get("ab_error", ""),
                         "defect": res["defect"], **mx.provenance(res)})
                print(f"[{time.strftime('%H:%M:%S')}] {scene} {form} {name} {kind}={setting:g}: {res['status']} "
                      f"err={e['err']:.3g} rhs={s.get('rhs_evaluations', '-')} wall={res['wall_min']:.3g}", flush=True)
                (d / "final.csv").unlink(missing_ok=True)
    print(f"sweep finished in {time.time() - t0:.0f} s; {crashes.count} defect(s)", flush=True)
    return 3 if crashes.count else 0


if __name__ == "__main__":
    sys.exit(main())
