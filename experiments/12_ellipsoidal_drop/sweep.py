"""The ellipsoidal drop (issue 14 item 3): every formulation's error against the exact
semi-axes at three resolutions, and the convergence rate they give.

Every run is the scene at its defaults (unit sphere of water, v0 = A0 (-x/2, -y/2, z),
A0 = 100 1/s, Tait gamma = 7, B = 2.857e8 Pa, rho0 = 1000 kg/m^3, density from the exact pressure,
cubic spline, h = 1.5 dx on a cubic lattice, t_end = 0.008 s), the paper's modified Euler at each
formulation's default step rule, for standard, corrected and standard-corrected SPH, at target
counts 4000, 13500 and 32000 (lattice spacing dx about 0.10, 0.067, 0.05; --quick: 300, 600, 1000).
Full mode repeats the sweep with h = 2 dx: on this flow the lattice stretches to 1.9 dx along z,
where h = 1.5 dx leaves one neighbour each way (paper/ellipsoidal_drop.md).

Writes, under OUT (default out/):
  runs.csv        one row per run: the largest error over the run and the one at t_end of the
                  semi-axes (the largest of the three relative errors) from the second moments
                  (max_axes_error, axes_error) and from the extreme particles (max_axes_extent_error,
                  axes_extent_error), the same for |abc - 1|, the particle count, dx and the cost
  timeseries.csv  one row per output time and run: a, c, their exact values and both errors
  crashes.txt     defects only (a crash, NaN in the outputs of an ok run)
Every row carries the provenance of its run (git commit, full command line, nproc, library versions).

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

FULL_N, QUICK_N = [4000, 13500, 32000], [300, 600, 1000]
FORMULATIONS = ["standard", "corrected", "standard-corrected"]
FULL_H, QUICK_H = [1.5, 2.0], [1.5]  # h_factor; 1.5 is the scene's default (not passed, so runs are reused)
OUTPUT_EVERY = 8e-5  # 100 outputs to t_end: the largest error over the run is a maximum over these
T_END = 0.008

SUMMARY_KEYS = ["particles", "h", "t_reached", "axes_error", "max_axes_error", "axes_extent_error",
                "max_axes_extent_error", "abc_error", "max_abc_error", "abc_extent_error", "max_abc_extent_error",
                "a_error", "c_error", "steps", "rhs_evaluations", "wall_seconds", "integration_seconds", "layout"]
RUN_COLUMNS = ["label", "formulation", "h_factor", "target_particles", "dx", "status", "message", *SUMMARY_KEYS, "defect"]
SERIES_COLUMNS = ["label", "formulation", "h_factor", "particles", "t", "a", "a_exact", "c", "c_exact", "axes_error",
                  "axes_extent_error"]


def one(form, n, hf, out, crashes, logs):
    label = f"{form}_N{n}" + ("" if hf == 1.5 else f"_h{hf:g}")
    d = out / "runs" / label
    args = ["--formulation", form, "--set", f"particles={n}", "--output-every", repr(OUTPUT_EVERY),
            "--t-end", repr(T_END)]
    if hf != 1.5:
        args += ["--set", f"h_factor={hf:g}"]
    res = mx.run("ellipsoidal-drop", d, args, crashes, timeout=7200, reuse=True)
    s = res["summary"]
    prov = mx.provenance(res)
    particles = s.get("particles", float("nan"))
    dx = (4.0 * math.pi / 3.0 / particles) ** (1.0 / 3.0) if particles == particles else float("nan")
    logs["runs"].add({"label": label, "formulation": form, "h_factor": hf, "target_particles": n, "dx": dx,
                      "status": res["status"], "message": res["message"], "defect": res["defect"],
                      **{k: s.get(k, "") for k in SUMMARY_KEYS}, **prov})
    ser = mx.read_series(d)
    if "t" in ser:
        for k in range(len(ser["t"])):
            logs["series"].add({"label": label, "formulation": form, "h_factor": hf, "particles": particles,
                                **{c: float(ser[c][k]) for c in ["t", "a", "a_exact", "c", "c_exact", "axes_error",
                                                                 "axes_extent_error"]}, **prov})
    (d / "final.csv").unlink(missing_ok=True)
    nan = float("nan")
    print(f"[{time.strftime('%H:%M:%S')}] {label}: {res['status']} at t = {s.get('t_reached', nan):.4g} s, "
          f"max semi-axis error {100 * s.get('max_axes_error', nan):.4f} % (moments), "
          f"{100 * s.get('max_axes_extent_error', nan):.4f} % (extreme particles), "
          f"{s.get('steps', '-')} steps, {s.get('wall_seconds', nan):.1f} s wall", flush=True)
    return res


def main():
    a, out, crashes = mx.sweep_start(__doc__, "CI size: 300, 600 and 1000 particles", HERE / "out")
    logs = {"runs": mx.CsvLog(out / "runs.csv", RUN_COLUMNS),
            "series": mx.CsvLog(out / "timeseries.csv", SERIES_COLUMNS)}
    for hf in QUICK_H if a.quick else FULL_H:
        for n in QUICK_N if a.quick else FULL_N:
            for form in FORMULATIONS:
                one(form, n, hf, out, crashes, logs)
    return 3 if crashes.count else 0


if __name__ == "__main__":
    sys.exit(main())
