#!/usr/bin/env python3
"""Density diffusion (issue 11 item 1): the drop and the flat dam break with and without the
delta-SPH term of Antuono et al. (2010). Usage: run.py MOLSPH OUTDIR [drop|dam|all] [T_END_DAM].
Writes OUTDIR/results.csv (one row per run, from summary.json); two runs at a time."""
import csv, json, os, subprocess, sys
from concurrent.futures import ThreadPoolExecutor

molsph, out = sys.argv[1], sys.argv[2]
which = sys.argv[3] if len(sys.argv) > 3 else "all"
t_dam = sys.argv[4] if len(sys.argv) > 4 else "8"
jobs = []
if which in ("drop", "all"):
    for f in ("standard", "corrected", "standard-corrected"):
        for cfl in ("0.3", "0.1"):
            for dd in ("off", "antuono2010"):
                jobs.append(("elliptical-drop", f, cfl, dd, []))
if which in ("dam", "all"):
    for f in ("corrected", "standard-corrected"):
        for cfl in ("0.1", "0.3"):
            for dd in ("off", "antuono2010"):
                jobs.append(("dam-break", f, cfl, dd, ["--set", "dx=0.05", "--t-end", t_dam, "--output-every", "0.1"]))

def run(job):
    scene, f, cfl, dd, extra = job
    d = os.path.join(out, f"{scene}_{f}_cfl{cfl}_{dd}")
    cmd = [molsph, "run", scene, "--formulation", f, "--cfl", cfl, "--set", f"density_diffusion={dd}",
           "--vtk", "off", "--quiet", "--output", d] + extra
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(d, "summary.json")) as fh:
        s = json.load(fh)
    keys = ["status", "t_reached", "max_a_error", "a_error", "max_ab_error", "ab_error", "largest_energy_rise",
            "energy_scale", "steps", "wall_seconds", "message"]
    return dict(scene=scene, formulation=f, cfl=cfl, density_diffusion=dd, **{k: s.get(k, "") for k in keys})

os.makedirs(out, exist_ok=True)
with ThreadPoolExecutor(2) as ex:
    rows = list(ex.map(run, jobs))
path = os.path.join(out, f"results_{which}.csv")
with open(path, "w", newline="") as fh:
    w = csv.DictWriter(fh, fieldnames=list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)
for r in rows:
    print(",".join(str(v) for v in r.values()))
