#!/usr/bin/env python3
"""Density diffusion (issue 11 item 1): the drop and the flat dam break with and without the
delta-SPH term of Antuono et al. (2010), modified Euler at CFL 0.3 and 0.1.

usage: /usr/bin/python3 sweep.py [--quick] [--out DIR] [--parts drop,dam] [--t-end-dam T]
Writes DIR/results_drop.csv and DIR/results_dam.csv (one row per run, from summary.json), two
runs at a time. Full: the drop at 1308 particles to 0.008 s, the dam break at dx = 0.05 m to
t = 8 s. --quick (CI): the drop at 300 particles to 0.002 s, the dam break at dx = 0.1 m to 0.2 s.
The binary is $MOLSPH (build/release/molsph by default). Exit status 3 when a run left no
summary.json or exited other than 0/1 (a crash)."""
import argparse, csv, json, os, subprocess, sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

HERE = Path(__file__).resolve().parent
ap = argparse.ArgumentParser()
ap.add_argument("--quick", action="store_true")
ap.add_argument("--out", default=str(HERE / "out"))
ap.add_argument("--parts", default="drop,dam")
ap.add_argument("--t-end-dam", default=None)
opt = ap.parse_args()
molsph = os.environ.get("MOLSPH", str(HERE.parents[1] / "build" / "release" / "molsph"))
out = Path(opt.out)
drop_args = ["--set", "particles=300", "--t-end", "0.002"] if opt.quick else []
t_dam = opt.t_end_dam or ("0.2" if opt.quick else "8")
dam_args = ["--set", "dx=0.1" if opt.quick else "dx=0.05", "--t-end", t_dam, "--output-every",
            "0.02" if opt.quick else "0.1"]
jobs = {"drop": [], "dam": []}
for f in ("standard", "corrected", "standard-corrected"):
    for cfl in ("0.3", "0.1"):
        for dd in ("off", "antuono2010"):
            jobs["drop"].append(("elliptical-drop", f, cfl, dd, drop_args))
for f in ("corrected", "standard-corrected"):
    for cfl in ("0.1", "0.3"):
        for dd in ("off", "antuono2010"):
            jobs["dam"].append(("dam-break", f, cfl, dd, dam_args))
crashes = []


def run(job):
    scene, f, cfl, dd, extra = job
    d = out / "runs" / f"{scene}_{f}_cfl{cfl}_{dd}"
    cmd = [molsph, "run", scene, "--formulation", f, "--cfl", cfl, "--set", f"density_diffusion={dd}",
           "--vtk", "off", "--quiet", "--output", str(d)] + extra
    rc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
    try:
        s = json.loads((d / "summary.json").read_text())
    except (OSError, ValueError):
        s = {}
    if rc not in (0, 1) or not s:
        crashes.append(" ".join(cmd))
    keys = ["status", "t_reached", "max_a_error", "a_error", "max_ab_error", "ab_error", "largest_energy_rise",
            "energy_scale", "steps", "wall_seconds", "message"]
    return dict(scene=scene, formulation=f, cfl=cfl, density_diffusion=dd, **{k: s.get(k, "") for k in keys})


out.mkdir(parents=True, exist_ok=True)
for part in opt.parts.split(","):
    with ThreadPoolExecutor(2) as ex:
        rows = list(ex.map(run, jobs[part]))
    with open(out / f"results_{part}.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    for r in rows:
        print(",".join(str(v) for v in r.values()))
for c in crashes:
    print("CRASH:", c, file=sys.stderr)
sys.exit(3 if crashes else 0)
