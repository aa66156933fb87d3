"""The runs behind the paper's Figure 2: the dam break with a slope downstream (sec. 7.2), one
`molsph run dam-break-slope` per formulation `molsph list` reports, ParaView output on
(plot.py draws the figure from the .vtp files).

  OUT/runs/<formulation>/       each run's outputs (summary.json, series.csv, particles.pvd, vtk/);
  OUT/runs.csv                  per run: status, message, T reached, largest runup, penetrated,
                                escaped, steps, wall time, with provenance
  OUT/mode                      "quick" or "full"
  OUT/crashes.txt               defects only (see the end of main)

The runs go through experiments/lib/molsphexp.py (binary: $MOLSPH, default
build/release/molsph), as in the other sweeps.

usage: /usr/bin/python3 sweep.py [--quick] [--out DIR] [--reuse] [--walls lennard-jones|dummy]
  --quick  dx = 0.05 and T = 6, for CI
  --walls  the wall model of every run (default lennard-jones, the paper's); recorded in OUT/walls,
           from which plot.py --paper names its copies (dam_break_slope_*_dummy_walls.png)
"""
import argparse
import csv
import math
import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "lib"))
import molsphexp as mx  # noqa: E402

SQRT_2G_OVER_L = math.sqrt(2.0 * 9.81 / 1.0)  # default g and L
PROVENANCE = ["git_commit", "command_line", "molsph_version", "sundials_version", "eigen_version",
              "nanoflann_version", "fmt_version"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=str(HERE / "out"))
    ap.add_argument("--reuse", action="store_true",
                    help="keep finished runs with the same command line and binary commit")
    ap.add_argument("--walls", choices=["lennard-jones", "dummy"], default="lennard-jones",
                    help="wall model of every run (--set walls=...)")
    args = ap.parse_args()
    out = Path(args.out)
    (out / "runs").mkdir(parents=True, exist_ok=True)
    forms = mx.registry()["formulations"]
    crashes = mx.Crashes(out / "crashes.txt")
    (out / "mode").write_text("quick\n" if args.quick else "full\n")
    (out / "walls").write_text(args.walls + "\n")

    def one(f, folder, label, extra):
        walls = ["--set", f"walls={args.walls}"] if args.walls != "lennard-jones" else []
        extra = ["--formulation", f, "--output-every", f"{0.1 / SQRT_2G_OVER_L:.17g}", *walls, *extra]
        if args.quick:
            extra += ["--set", "dx=0.05", "--t-end", f"{6.0 / SQRT_2G_OVER_L:.17g}"]
        # ParaView output on: plot.py draws the figure from the .vtp files.
        res = mx.run("dam-break-slope", out / "runs" / folder, extra, crashes, timeout=7200, vtk=True,
                     reuse=args.reuse)
        if res["reused"]:
            print(f"  {label:20s} reused ({res['status']})", flush=True)
        return row_of(f, folder, label, res["summary"], res["rc"]), res["cmd"]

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

    # Every formulation at its own default step: since issue 11 the step rule divides by the
    # correction's amplification (paper/methods.md), so the corrected formulations no longer need
    # the CFL 0.1 runs this experiment used to add for them.
    done = [one(f, f, f, []) for f in forms]
    rows = [r for r, _ in done]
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
    # mx.run has recorded crashes (and NaN in an ok run's outputs) in crashes.txt; the
    # scene-specific defects are added there with the run's command line.
    cmds = {r["folder"]: cmd for r, cmd in done}
    for r in bad:
        print(f"DEFECT: {r}", file=sys.stderr)
        if r["exit_code"] in (0, 1):
            crashes.record(cmds[r["folder"]], f"non-finite values in series.csv: {r['nonfinite_values_in_series']}, "
                                              f"penetrated {r['max_penetrated']:g}, escaped {r['max_escaped']:g}")
    return 3 if bad or crashes.count else 0


if __name__ == "__main__":
    sys.exit(main())
