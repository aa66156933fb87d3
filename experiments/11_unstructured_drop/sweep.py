"""The elliptical drop on the paper's "unstructured" particles (issue 11 item 6): does the
ranking of the formulations hold when the layout is irregular?

Every run is the drop at the scene's defaults (the paper's parameters: unit circle,
v0 = (-100 x, 100 y), gamma = 7, B = 2.857e8 Pa, rho0 = 1000 kg/m^3, density from the exact
pressure, cubic spline, h = 1.3 dx, t_end = 0.008 s), the paper's modified Euler at each
formulation's default step rule, for each formulation (standard, corrected, standard-corrected)
on each layout: rings (the default), the square lattice, and the jittered lattice
(layout=jittered, jitter 0.2, seeds 1, 2, 3; --quick: seed 1 only).

Writes, under OUT (default out/):
  runs.csv        one row per run: the errors of the semi-axis a at t_end and the largest over
                  the run, from the second moments (a_error, max_a_error) and from the extreme
                  particles (a_extent_error, max_a_extent_error), the same for |ab - 1|, cost
  timeseries.csv  one row per output time and run: a, a_exact, a_extent and both errors of a
  crashes.txt     defects only (a crash, NaN in the outputs of an ok run)
Every row carries the provenance of its run (git commit, full command line, nproc, library
versions).

usage: /usr/bin/python3 sweep.py [--quick] [--out DIR]
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "lib"))
import molsphexp as mx  # noqa: E402

FULL_N, QUICK_N = 1308, 300
FULL_SEEDS, QUICK_SEEDS = [1, 2, 3], [1]
JITTER = 0.2  # the key's default
FORMULATIONS = ["standard", "corrected", "standard-corrected"]
OUTPUT_EVERY = 8e-5  # 100 outputs to t_end: the largest error over the run is a maximum over these
T_END = 0.008

SUMMARY_KEYS = ["particles", "h", "t_reached", "a_error", "max_a_error", "a_extent_error", "max_a_extent_error",
                "ab_error", "max_ab_error", "ab_extent_error", "max_ab_extent_error", "steps", "rhs_evaluations",
                "wall_seconds", "layout"]
RUN_COLUMNS = ["label", "formulation", "layout_kind", "seed", "jitter", "target_particles", "status", "message",
               *SUMMARY_KEYS, "defect"]
SERIES_COLUMNS = ["label", "formulation", "layout_kind", "seed", "particles", "t", "a", "a_exact", "a_extent",
                  "a_error", "a_extent_error"]


def layouts(seeds):
    """(kind, seed, --set assignments) of every layout of the sweep."""
    out = [("rings", "", ["layout=rings"]), ("lattice", "", ["layout=lattice"])]
    out += [("jittered", s, ["layout=jittered", f"jitter={JITTER}", f"seed={s}"]) for s in seeds]
    return out


def one(form, kind, seed, sets, n, out, crashes, logs):
    label = f"{form}_{kind}{seed}_N{n}"
    d = out / "runs" / label
    args = ["--formulation", form, "--set", f"particles={n}", "--output-every", repr(OUTPUT_EVERY),
            "--t-end", repr(T_END)]
    for s in sets:
        args += ["--set", s]
    res = mx.run("elliptical-drop", d, args, crashes, timeout=3600)
    s = res["summary"]
    prov = mx.provenance(res)
    common = {"label": label, "formulation": form, "layout_kind": kind, "seed": seed}
    logs["runs"].add({**common, "jitter": JITTER if kind == "jittered" else "", "target_particles": n,
                      "status": res["status"], "message": res["message"], "defect": res["defect"],
                      **{k: s.get(k, "") for k in SUMMARY_KEYS}, **prov})
    ser = mx.read_series(d)
    if "t" in ser:
        a_err = np.abs(ser["a"] - ser["a_exact"]) / ser["a_exact"]
        ext_err = np.abs(ser["a_extent"] - ser["a_exact"]) / ser["a_exact"]
        for k in range(len(ser["t"])):
            logs["series"].add({**common, "particles": s.get("particles", ""), "t": float(ser["t"][k]),
                                "a": float(ser["a"][k]), "a_exact": float(ser["a_exact"][k]),
                                "a_extent": float(ser["a_extent"][k]), "a_error": float(a_err[k]),
                                "a_extent_error": float(ext_err[k]), **prov})
    (d / "final.csv").unlink(missing_ok=True)
    nan = float("nan")
    print(f"[{time.strftime('%H:%M:%S')}] {label}: {res['status']} at t = {s.get('t_reached', nan):.4g} s, "
          f"max a error {100 * s.get('max_a_error', nan):.4f} % (moments), "
          f"{100 * s.get('max_a_extent_error', nan):.4f} % (extreme particles), "
          f"{s.get('steps', '-')} steps, {s.get('wall_seconds', nan):.1f} s wall", flush=True)
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="CI size: 300 particles, one seed")
    ap.add_argument("--out", type=Path, default=HERE / "out")
    a = ap.parse_args()
    out = a.out
    out.mkdir(parents=True, exist_ok=True)
    (out / "crashes.txt").unlink(missing_ok=True)
    crashes = mx.Crashes(out / "crashes.txt")
    logs = {"runs": mx.CsvLog(out / "runs.csv", RUN_COLUMNS),
            "series": mx.CsvLog(out / "timeseries.csv", SERIES_COLUMNS)}
    n = QUICK_N if a.quick else FULL_N
    for form in FORMULATIONS:
        for kind, seed, sets in layouts(QUICK_SEEDS if a.quick else FULL_SEEDS):
            one(form, kind, seed, sets, n, out, crashes, logs)
    return 3 if crashes.count else 0


if __name__ == "__main__":
    sys.exit(main())
