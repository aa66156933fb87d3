"""The runs behind the paper's Figure 2: the dam break with a slope downstream (sec. 7.2), one
`molsph run dam-break-slope` per formulation `molsph list` reports, ParaView output on
(plot.py draws the figure from the .vtp files).

  OUT/runs/<formulation>/       each run's outputs (summary.json, series.csv, particles.pvd, vtk/);
                                full mode adds <formulation>_cfl0.1/ for the corrected ones
  OUT/runs.csv                  per run: status, message, T reached, largest runup, penetrated,
                                escaped, steps, wall time, with provenance
  OUT/mode                      "quick" or "full"

usage: /usr/bin/python3 sweep.py [--quick] [--out DIR] [--molsph BINARY]
  --quick  dx = 0.05 and T = 6, for CI
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
SQRT_2G_OVER_L = math.sqrt(2.0 * 9.81 / 1.0)  # default g and L
PROVENANCE = ["git_commit", "command_line", "molsph_version", "sundials_version", "eigen_version",
              "nanoflann_version", "fmt_version"]


def formulations(molsph):
    out = subprocess.run([molsph, "list"], capture_output=True, text=True, check=True).stdout
    names, section = [], None
    for line in out.splitlines():
        if not line.startswith(" "):
            section = line.split(":")[0].strip() if line.strip() else None
            continue
        if section == "formulations":
            names.append(line.split()[0])
    return names


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=str(HERE / "out"))
    ap.add_argument("--molsph", default=os.environ.get("MOLSPH", str(ROOT / "build" / "release" / "molsph")))
    ap.add_argument("--reuse", action="store_true", help="keep finished runs made by the same binary commit")
    args = ap.parse_args()
    out = Path(args.out)
    (out / "runs").mkdir(parents=True, exist_ok=True)
    forms = formulations(args.molsph)
    (out / "mode").write_text("quick\n" if args.quick else "full\n")

    def one(f, folder, label, extra):
        run = out / "runs" / folder
        if args.reuse and (run / "summary.json").exists():
            old = json.load(open(run / "summary.json"))
            version = subprocess.run([args.molsph, "--version"], capture_output=True, text=True).stdout
            if old.get("git_commit", "?") in version and old.get("status") != "interrupted":
                print(f"  {label:20s} reused ({old.get('status')})", flush=True)
                return row_of(f, folder, label, old, 0 if old.get("status") == "ok" else 1)
        if run.exists():
            shutil.rmtree(run)
        cmd = [args.molsph, "run", "dam-break-slope", "--formulation", f, "--output", str(run), "--quiet",
               "--output-every", f"{0.1 / SQRT_2G_OVER_L:.17g}", *extra]
        if args.quick:
            cmd += ["--set", "dx=0.05", "--t-end", f"{6.0 / SQRT_2G_OVER_L:.17g}"]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        summary = json.load(open(run / "summary.json")) if (run / "summary.json").exists() else {}
        return row_of(f, folder, label, summary, proc.returncode)

    def row_of(f, folder, label, summary, returncode):
        run = out / "runs" / folder
        series = []
        if (run / "series.csv").exists():
            with open(run / "series.csv") as fs:
                series = list(csv.DictReader(fs))
        row = {"formulation": f, "label": label, "folder": folder, "status": summary.get("status", "crash"),
               "exit_code": returncode, "message": summary.get("message", ""),
               "T_reached": round(float(summary.get("t_reached", 0.0)) * SQRT_2G_OVER_L, 3),
               "particles": summary.get("particles", ""), "boundary_particles": summary.get("boundary_particles", ""),
               "max_runup_m": summary.get("max_runup", ""),
               "max_penetrated": max((float(s["penetrated"]) for s in series), default=float("nan")),
               "max_escaped": max((float(s["escaped"]) for s in series), default=float("nan")),
               "nonfinite_values_in_series": sum(1 for s in series for v in s.values() if not math.isfinite(float(v))),
               "steps": summary.get("steps", ""), "wall_seconds": summary.get("wall_seconds", ""),
               "nproc": len(os.sched_getaffinity(0)), **{k: summary.get(k, "") for k in PROVENANCE}}
        print(f"  {label:20s} {row['status']:9s} T reached {row['T_reached']:5.2f}, runup {row['max_runup_m']}, "
              f"penetrated {row['max_penetrated']:.0f}, escaped {row['max_escaped']:.0f}", flush=True)
        return row

    rows = [one(f, f, f, []) for f in forms]
    if not args.quick:
        # The corrected formulations also at a step inside their stability limit on this scene
        # (modified Euler's largest stable CFL number on the dam break: 0.19 corrected, 0.31
        # standard-corrected; paper/stability.md), so that the figure shows their flow, not
        # only their failure at the default step.
        rows += [one(f, f"{f}_cfl0.1", f"{f}, CFL 0.1", ["--cfl", "0.1"]) for f in forms if f != "standard"]
    with open(out / "runs.csv", "w", newline="") as fcsv:
        w = csv.DictWriter(fcsv, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)

    # Defects: a crash, a non-finite value, or a run that finished `ok` with a particle through a
    # wall or over it (the scene stops such a run as unstable, naming the particle). An unstable
    # run is a finding, printed here and reported in paper/dam_break.md.
    bad = [r for r in rows if r["exit_code"] not in (0, 1) or r["nonfinite_values_in_series"] or
           (r["status"] == "ok" and (r["max_penetrated"] or r["max_escaped"]))]
    for r in rows:
        if r["status"] != "ok":
            print(f"note: {r['label']}: {r['status']}: {r.get('message', '')}", file=sys.stderr)
    for r in bad:
        print(f"DEFECT: {r}", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
