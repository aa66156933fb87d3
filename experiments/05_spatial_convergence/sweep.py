"""Spatial convergence of the elliptical drop against its exact solution (issue 5, experiment 2).

The drop of the paper (unit circle, v0 = (-100 x, 100 y), gamma = 7, B = 2.857e8 Pa, density from
the exact pressure) at a growing number of particles, each formulation, with the paper's
modified-Euler scheme at the default CFL number 0.3. The errors are the scene's own measures:
a_error = |a - a_exact| / a_exact with a from the mass-weighted second moments, ab_error =
|ab - 1|, max_ab_error = its maximum over time, and the extent-based a_extent_error (PySPH's).

The paper's end time is t = 0.008 s. A formulation that does not survive it at the paper's 1308
particles is run to a common comparison time instead (80 % of the earliest failure, on a 0.5 ms
grid), and every formulation's errors are also read at that time from series.csv, so the
formulations are compared at one time. A control at 1308 particles repeats each formulation at
CFL 0.1; where its a_error differs from the CFL-0.3 run's by more than 10 %, the time step
contaminates the spatial error and that formulation gets a second series at CFL 0.1 (up to 20000
particles, for the budget).

Writes OUT/spatial.csv (one row per run, with provenance) and OUT/crashes.txt (defects only).

usage: /usr/bin/python3 sweep.py [--quick] [--out DIR]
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

FULL_N = [500, 1308, 3000, 8000, 20000, 50000]
QUICK_N = [100, 300, 800]
PAPER_N, PAPER_T = 1308, 0.008
CONTROL_CFL = 0.1
SECOND_SERIES_MAX_N = 20000
OUTPUT_EVERY = 1e-4  # 80 outputs to the paper's end time; every multiple of 0.5 ms is an output time

COLUMNS = ["mode", "formulation", "target_particles", "particles", "dx_mean", "h", "cfl", "t_end", "t_reached",
           "t_compare", "status", "message", "steps", "rhs_evaluations", "wall_seconds",
           "a_error", "b_error", "ab_error", "max_a_error", "max_ab_error", "a_extent_error", "b_extent_error",
           "a_error_at_t_compare", "ab_error_at_t_compare", "max_ab_error_to_t_compare",
           "ke_max_ratio", "stable", "layout", "defect"]


def expected_steps(n, cfl, t_end):
    """Steps of a stable run (measured: 700 at 1308 particles, CFL 0.3, t = 0.008 s; ~ sqrt(N) / CFL)."""
    return 700 * math.sqrt(n / 1308) * (0.3 / cfl) * (t_end / PAPER_T)


def at_time(series: dict, key: str, t: float) -> float:
    ts = series.get("t")
    if ts is None or key not in series:
        return math.nan
    i = int(np.argmin(abs(ts - t)))
    return float(series[key][i]) if abs(ts[i] - t) < 1e-9 else math.nan


def one(form, n, cfl, t_end, quick, out, crashes):
    d = out / "runs" / form / f"N{n}_cfl{cfl:g}_t{t_end:g}"
    # the step cap (1.5 times the steps of a stable run, plus 200) ends a run whose step collapses
    # (a blow-up) before the collapse burns the budget; a stable run never reaches it
    cap = int(1.5 * expected_steps(n, cfl, t_end)) + 200
    res = mx.run("elliptical-drop", d, ["--formulation", form, "--set", f"particles={n}", "--cfl", repr(cfl),
                                        "--t-end", repr(t_end), "--output-every", repr(OUTPUT_EVERY),
                                        "--max-steps", str(cap)], crashes, timeout=3600)
    (d / "final.csv").unlink(missing_ok=True)
    ser = mx.read_series(d)
    ke = ser.get("kinetic_energy")
    ke_ratio = (float(np.max(ke) / ke[0]) if ke is not None and ke.size and ke[0] > 0 and np.isfinite(ke).all()
                else math.nan)
    res.update({"form": form, "n": n, "cfl": cfl, "t_end": t_end, "series": ser, "ke_ratio": ke_ratio,
                "stable": int(res["status"] == "ok" and ke_ratio <= 1.5)})
    s = res["summary"]
    print(f"[{time.strftime('%H:%M:%S')}] {form} N={s.get('particles', '?')} cfl={cfl} t_end={t_end:g}: "
          f"{res['status']} (t = {s.get('t_reached', math.nan):.4g}) a_error={s.get('a_error', math.nan):.3g} "
          f"steps={s.get('steps', '-')} wall={s.get('wall_seconds', math.nan):.1f}", flush=True)
    return res


def log_row(res, t_compare, quick, log):
    s, ser = res["summary"], res["series"]
    particles = s.get("particles", math.nan)
    ok = res["status"] == "ok"
    row = {"mode": "quick" if quick else "full", "formulation": res["form"], "target_particles": res["n"],
           "particles": particles,
           "dx_mean": math.sqrt(math.pi / particles) if particles and particles == particles else math.nan,
           "h": s.get("h", ""), "cfl": res["cfl"], "t_end": res["t_end"], "t_reached": s.get("t_reached", ""),
           "t_compare": t_compare, "status": res["status"], "message": res["message"], "steps": s.get("steps", ""),
           "rhs_evaluations": s.get("rhs_evaluations", ""), "wall_seconds": s.get("wall_seconds", ""),
           "a_error_at_t_compare": at_time(ser, "a_error", t_compare),
           "ab_error_at_t_compare": at_time(ser, "ab_error", t_compare),
           "ke_max_ratio": res["ke_ratio"], "stable": res["stable"],
           "layout": s.get("layout", ""), "defect": res["defect"], **mx.provenance(res)}
    ts, ab = ser.get("t"), ser.get("ab_error")
    row["max_ab_error_to_t_compare"] = (float(np.max(ab[ts <= t_compare + 1e-12])) if ts is not None and ab is not None
                                        and (ts >= t_compare - 1e-12).any() else math.nan)
    for k in ("a_error", "b_error", "ab_error", "max_a_error", "max_ab_error", "a_extent_error", "b_extent_error"):
        row[k] = s.get(k, math.nan) if ok else math.nan
    log.add(row)
    return row


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=str(HERE / "out"))
    ap.add_argument("--formulations", default="", help="comma-separated subset (development)")
    opt = ap.parse_args()
    out = Path(opt.out)
    out.mkdir(parents=True, exist_ok=True)
    for stale in ("crashes.txt", "notes.txt"):
        (out / stale).unlink(missing_ok=True)
    crashes = mx.Crashes(out / "crashes.txt")
    reg = mx.registry()
    forms = [f for f in reg["formulations"] if not opt.formulations or f in opt.formulations.split(",")]
    log = mx.CsvLog(out / "spatial.csv", COLUMNS)
    t0 = time.time()
    ns = QUICK_N if opt.quick else FULL_N
    n_probe = ns[1] if opt.quick else PAPER_N
    # 1. each formulation at the paper's resolution to the paper's end time: which ones survive it?
    probes = {form: one(form, n_probe, 0.3, PAPER_T, opt.quick, out, crashes) for form in forms}
    reached = {f: (PAPER_T if r["stable"] else min(mx.fnum(r["summary"].get("t_reached")), PAPER_T - 1e-9))
               for f, r in probes.items()}
    # 2. the comparison time: the paper's end time if every formulation survives it, otherwise
    #    80 % of the earliest failure, on the 0.5 ms grid; formulations that fail run to it only
    earliest = min(reached.values())
    t_compare = PAPER_T if earliest >= PAPER_T else max(0.0005, math.floor(0.8 * earliest / 0.0005) * 0.0005)
    print(f"comparison time {t_compare:g} s (earliest end at {n_probe} particles: {earliest:.4g} s)", flush=True)
    t_end = {f: PAPER_T if reached[f] >= PAPER_T else t_compare for f in forms}
    main_at_probe = {}
    for form, r in probes.items():
        row = log_row(r, t_compare, opt.quick, log)  # a failed probe stays in the table as its record
        if t_end[form] == PAPER_T:
            main_at_probe[form] = mx.fnum(row["a_error_at_t_compare"])
    for form in forms:
        if t_end[form] < PAPER_T:  # the formulation's run to the comparison time at the probe resolution
            row = log_row(one(form, n_probe, 0.3, t_end[form], opt.quick, out, crashes), t_compare, opt.quick, log)
            main_at_probe[form] = mx.fnum(row["a_error_at_t_compare"])
    # 3. the control at CFL 0.1 at the probe's resolution. Where it differs from CFL 0.3 by more
    #    than 10 % of its own error, the time step contaminates the spatial error, and that
    #    formulation gets a second series at CFL 0.1 (up to SECOND_SERIES_MAX_N, for the budget)
    contaminated = set()
    for form in forms:
        ctrl = log_row(one(form, n_probe, CONTROL_CFL, t_end[form], opt.quick, out, crashes), t_compare,
                       opt.quick, log)
        e01, e03 = mx.fnum(ctrl["a_error_at_t_compare"]), main_at_probe.get(form, math.nan)
        if not (math.isfinite(e01) and math.isfinite(e03)) or abs(e03 - e01) > 0.1 * e01:
            contaminated.add(form)
    print(f"formulations with a CFL {CONTROL_CFL} series: {sorted(contaminated) or 'none'}", flush=True)
    # 4. every other resolution, smallest first
    for n in ns:
        if n == n_probe:
            continue
        for form in forms:
            log_row(one(form, n, 0.3, t_end[form], opt.quick, out, crashes), t_compare, opt.quick, log)
            if form in contaminated and n <= SECOND_SERIES_MAX_N:
                log_row(one(form, n, CONTROL_CFL, t_end[form], opt.quick, out, crashes), t_compare, opt.quick, log)
    print(f"sweep finished in {time.time() - t0:.0f} s; {crashes.count} defect(s)", flush=True)
    return 3 if crashes.count else 0


if __name__ == "__main__":
    sys.exit(main())
