"""Validation of the dam break (paper sec. 7.2, flat floor) against Martin and Moyce (1952).

Runs `molsph run dam-break` for every formulation `molsph list` reports, at three particle
spacings, to the scene's default end T = t sqrt(2 g / L) = 8, and writes under OUT:

  runs/<formulation>_dx<dx>/          each run's own outputs (summary.json, series.csv, ...)
  front_deviation.csv                 per run: relative deviation of Z = front / L from the
                                      measurements, over the measured points before the front
                                      reaches the far wall (Z_exp < tank_length / L = 4)
  front_series.csv                    per run and output time: T, Z, eta
  front_convergence.csv               per formulation and spacing: largest |Z_dx - Z_finest|
  stability.csv                       per run: status, message, largest penetrated / escaped,
                                      non-finite values found in series.csv
  performance.csv                     (full mode) the default case under `perf record`:
                                      particles, steps, wall time, share of neighbour search

  crashes.txt                         defects only (see the end of main)

Every row carries the provenance of its run(s): git commit, full command line, core count and
library versions, copied from summary.json. The runs go through experiments/lib/molsphexp.py
(binary: $MOLSPH, default build/release/molsph), as in the other sweeps.

usage: /usr/bin/python3 sweep.py [--quick] [--out DIR] [--reuse] [--formulations A,B]
                                 [--spacings DX,DX] [--T-end T] [--walls lennard-jones|dummy]
  --quick   two coarse spacings (0.1, 0.05) and T = 4 only: a smoke test for CI (~1 min)
  --formulations, --spacings, --T-end: a subset, e.g. the corrected formulations at dx = 0.04 and
            0.02 to T = 4 (their dx = 0.01 runs at their default step take hours on one core)
  --walls   the wall model of every run (default lennard-jones, the paper's); `dummy` adds
            `--set walls=dummy` and names it in the runs' folders and the CSVs' settings column
"""
import argparse
import csv
import math
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(HERE.parent / "lib"))
import molsphexp as mx  # noqa: E402

# Martin and Moyce (1952), digitised (the header of the file cites it); a copy ships with the
# experiment so that it runs in any clone, the shared/ original is preferred where present.
DATA = next((p for p in (ROOT.parent / "shared" / "validation" / "martin_moyce_1952_surge_front.csv",
                         ROOT / "experiments" / "02_dam_break_validation" / "data" / "martin_moyce_1952_surge_front.csv") if p.exists()),
            ROOT / "experiments" / "02_dam_break_validation" / "data" / "martin_moyce_1952_surge_front.csv")
PROVENANCE = ["git_commit", "command_line", "nproc", "molsph_version", "sundials_version", "eigen_version",
              "nanoflann_version", "fmt_version"]
L, TANK = 1.0, 4.0  # the scene's default column width and tank length (Z of the far wall = 4)
SQRT_2G_OVER_L = math.sqrt(2.0 * 9.81 / L)


def read_data(path):
    rows = [line for line in open(path) if line.strip() and not line.startswith("#")]
    reader = csv.DictReader(rows)
    return [(float(r["T"]), float(r["Z"])) for r in reader]


def provenance(summary):
    p = {k: summary.get(k, "") for k in PROVENANCE if k != "nproc"}
    p["nproc"] = len(os.sched_getaffinity(0))
    return p


def read_series(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def interpolate(ts, zs, t):
    for k in range(1, len(ts)):
        if ts[k] >= t:
            w = (t - ts[k - 1]) / (ts[k] - ts[k - 1])
            return zs[k - 1] + w * (zs[k] - zs[k - 1])
    return float("nan")


def dam_break(out, formulation, dx, t_end, crashes, prefix=(), settings=(), reuse=False):
    """One `molsph run dam-break` through mx.run, with its series read. A setting "KEY=VALUE" is
    passed as --set KEY=VALUE, "--flag=VALUE" as --flag VALUE. reuse: see mx.run."""
    folder = out / "runs" / (f"{formulation}_dx{dx:g}" + "".join(f"_{s.lstrip('-')}" for s in settings))
    args = ["--formulation", formulation, "--set", f"dx={dx:g}"]
    for s in settings:
        args += s.split("=", 1) if s.startswith("--") else ["--set", s]
    if t_end is not None:
        args += ["--t-end", f"{t_end:.17g}"]
    # Output every Delta T = 0.05: the front is interpolated between outputs.
    args += ["--output-every", f"{0.05 / SQRT_2G_OVER_L:.17g}"]
    res = mx.run("dam-break", folder, args, crashes, timeout=7200, prefix=prefix, reuse=reuse)
    summary = res["summary"]
    series = read_series(folder / "series.csv") if (folder / "series.csv").exists() else []
    crashed = res["rc"] not in (0, 1) or not summary
    if crashed:
        print(f"  {formulation} dx={dx:g}: CRASH (exit {res['rc']}) {res['message']}", file=sys.stderr)
    done = "reused" if res["reused"] else f"{res['wall']:.1f} s"
    print(f"  {formulation:20s} dx={dx:<6g} {' '.join(settings):12s} {summary.get('status', 'crash'):9s} T reached "
          f"{float(summary.get('t_reached', 0.0)) * SQRT_2G_OVER_L:5.2f}, {summary.get('steps', 0)} steps, "
          f"{done}", flush=True)
    return {"folder": folder, "summary": summary, "series": series, "crashed": crashed, "returncode": res["rc"],
            "cpu_seconds": res["cpu"], "cmd": res["cmd"]}


def perf_shares(perf_data):
    """Self-time shares by symbol from `perf report`, grouped into the parts of a step."""
    rep = subprocess.run(["perf", "report", "-i", str(perf_data), "--stdio", "--no-children", "--sort", "symbol"],
                         capture_output=True, text=True).stdout
    groups = {"cell_list_build": 0.0, "verlet_check_and_rhs_self": 0.0, "wall_force_with_grid_search": 0.0,
              "formulation_pair_loops": 0.0, "other": 0.0}
    for line in rep.splitlines():
        m = re.match(r"\s*([0-9.]+)%\s+\[[.k]\]\s+(.*)", line)
        if not m:
            continue
        share, sym = float(m.group(1)), m.group(2)
        if "CellListSearch" in sym or "NanoflannSearch" in sym:
            groups["cell_list_build"] += share
        elif "SphSystem<2>::rhs" in sym or "VerletList" in sym:
            groups["verlet_check_and_rhs_self"] += share
        elif "LennardJonesWall" in sym or "StaticPointGrid" in sym:
            groups["wall_force_with_grid_search"] += share
        elif "::evaluate" in sym:
            groups["formulation_pair_loops"] += share
        else:
            groups["other"] += share
    return groups


def write_csv(path, rows):
    if not rows:
        return
    keys = list(rows[0].keys())
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=str(HERE / "out"))
    ap.add_argument("--reuse", action="store_true",
                    help="keep finished runs with the same command line and binary commit (add cases cheaply)")
    ap.add_argument("--formulations", help="comma-separated subset of the formulations (default: all)")
    ap.add_argument("--spacings", help="comma-separated dx values (default: 0.04,0.02,0.01; quick 0.1,0.05)")
    ap.add_argument("--T-end", type=float, dest="T_end",
                    help="dimensionless end time T = t sqrt(2 g / L) (default: the scene's 8; quick 4); the "
                         "compared points end at T = 2.55, so T = 4 gives the same deviation table")
    ap.add_argument("--walls", choices=["lennard-jones", "dummy"], default="lennard-jones",
                    help="wall model of every run (--set walls=...)")
    args = ap.parse_args()
    walls = () if args.walls == "lennard-jones" else (f"walls={args.walls}",)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "mode").write_text("quick\n" if args.quick else "full\n")
    crashes = mx.Crashes(out / "crashes.txt")
    data = read_data(DATA)
    compared = [(T, Z) for T, Z in data if Z < TANK / L]  # before the front reaches the far wall

    spacings = [0.1, 0.05] if args.quick else [0.04, 0.02, 0.01]
    if args.spacings:
        spacings = [float(v) for v in args.spacings.split(",")]
    t_end = 4.0 / SQRT_2G_OVER_L if args.quick else None  # None: the scene's default, T = 8
    if args.T_end is not None:
        t_end = args.T_end / SQRT_2G_OVER_L
    use_perf = not args.quick and shutil.which("perf") is not None
    forms = mx.registry()["formulations"]
    if args.formulations:
        unknown = set(args.formulations.split(",")) - set(forms)
        if unknown:
            sys.exit(f"sweep.py: unknown formulation(s) {', '.join(sorted(unknown))} (molsph list has {', '.join(forms)})")
        forms = [f for f in forms if f in args.formulations.split(",")]
    print(f"formulations: {', '.join(forms)}; spacings: {spacings}; compared points: {len(compared)}")

    runs = {}
    for f in forms:
        for dx in spacings:
            prefix = ()
            if use_perf and f == "standard" and dx == 0.02:
                # The default case doubles as the performance measurement: sampled at 499 Hz in
                # user space (perf's overhead at this rate is well under 1 %).
                prefix = ("perf", "record", "-q", "-F", "499", "--all-user", "-o", str(out / "perf.data"), "--")
            runs[(f, dx, " ".join(walls))] = dam_break(out, f, dx, t_end, crashes, prefix, walls,
                                                       reuse=args.reuse and not prefix)
    # Sensitivity of the front to the scene's choice alpha = 0.1: the default case at the paper's 0.01.
    # (The corrected formulations run at their own default step: since issue 11 the step rule
    # divides by the correction's amplification, so the CFL 0.1 runs this sweep added are gone.)
    if not args.quick and "standard" in forms and 0.02 in spacings and not walls:
        runs[("standard", 0.02, "alpha=0.01")] = dam_break(out, "standard", 0.02, t_end, crashes, (), ("alpha=0.01",),
                                                           reuse=args.reuse)

    deviation, series_rows, stability, convergence = [], [], [], []
    for (f, dx, settings), r in runs.items():
        s, rows = r["summary"], r["series"]
        prov = provenance(s)
        ts = [float(x["T"]) for x in rows]
        zs = [float(x["Z"]) for x in rows]
        nonfinite = sum(1 for x in rows for v in x.values() if not math.isfinite(float(v)))
        t_wall = float(s.get("T_front_at_far_wall", -1.0))
        t_reached = float(s.get("t_reached", 0.0)) * SQRT_2G_OVER_L
        devs = []
        for T, Z in compared:
            if T > t_reached or (t_wall > 0 and T > t_wall):
                continue
            devs.append((interpolate(ts, zs, T) - Z) / Z)
        deviation.append({
            "formulation": f, "dx": dx, "settings": settings, "particles": s.get("particles", ""), "status": s.get("status", "crash"),
            "T_reached": round(t_reached, 4), "points_compared": len(devs), "points_available": len(compared),
            "max_rel_deviation": max((abs(d) for d in devs), default=float("nan")),
            "mean_rel_deviation": sum(abs(d) for d in devs) / len(devs) if devs else float("nan"),
            "mean_signed_deviation": sum(devs) / len(devs) if devs else float("nan"),
            "T_front_at_far_wall": t_wall, "steps": s.get("steps", ""), "wall_seconds": s.get("wall_seconds", ""),
            "cpu_seconds": round(r["cpu_seconds"], 2),
            **prov})
        for x in rows:
            series_rows.append({"formulation": f, "dx": dx, "settings": settings, "T": x["T"], "Z": x["Z"], "eta": x["eta"],
                                "penetrated": x["penetrated"], "escaped": x["escaped"], **prov})
        stability.append({
            "formulation": f, "dx": dx, "settings": settings, "status": s.get("status", "crash"), "exit_code": r["returncode"],
            "crashed": r["crashed"], "message": s.get("message", ""), "T_reached": round(t_reached, 4),
            "max_penetrated": max((float(x["penetrated"]) for x in rows), default=float("nan")),
            "max_escaped": max((float(x["escaped"]) for x in rows), default=float("nan")),
            "nonfinite_values_in_series": nonfinite, **prov})

    # Convergence of the front: each spacing against the finest, over the common outputs before
    # the finest front reaches the far wall.
    finest = min(spacings)
    for f in forms:
        ref = runs[(f, finest, " ".join(walls))]
        rt = [float(x["T"]) for x in ref["series"]]
        rz = [float(x["Z"]) for x in ref["series"]]
        t_lim = float(ref["summary"].get("T_front_at_far_wall", -1.0))
        for dx in spacings:
            if dx == finest:
                continue
            r = runs[(f, dx, " ".join(walls))]
            diffs = []
            for x in r["series"]:
                T = float(x["T"])
                if T <= (rt[-1] if rt else -1) and (t_lim < 0 or T <= t_lim) and T > 0:
                    diffs.append(abs(float(x["Z"]) - interpolate(rt, rz, T)))
            convergence.append({
                "formulation": f, "dx": dx, "reference_dx": finest, "outputs_compared": len(diffs),
                "max_abs_Z_difference": max(diffs, default=float("nan")),
                "mean_abs_Z_difference": sum(diffs) / len(diffs) if diffs else float("nan"),
                **{k: f"{v} | {provenance(ref['summary'])[k]}" for k, v in provenance(r["summary"]).items()}})

    write_csv(out / "front_deviation.csv", deviation)
    write_csv(out / "front_series.csv", series_rows)
    write_csv(out / "front_convergence.csv", convergence)
    write_csv(out / "stability.csv", stability)

    if use_perf and (out / "perf.data").exists():
        r = runs[("standard", 0.02, " ".join(walls))]
        s = r["summary"]
        shares = perf_shares(out / "perf.data")
        write_csv(out / "performance.csv", [{
            "scene": "dam-break", "formulation": "standard", "integrator": s.get("integrator", ""), "dx": 0.02,
            "particles": s.get("particles", ""), "boundary_particles": s.get("boundary_particles", ""),
            "T_end": round(float(s.get("t_end", 0.0)) * SQRT_2G_OVER_L, 6), "steps": s.get("steps", ""), "rhs_evaluations": s.get("rhs_evaluations", ""),
            "neighbour_builds": s.get("neighbour_builds", ""), "wall_seconds": s.get("wall_seconds", ""),
            "integration_seconds": s.get("integration_seconds", ""), "cpu_seconds": round(r["cpu_seconds"], 2),
            "load_average_1min_at_end": round(os.getloadavg()[0], 2), "threads": s.get("threads", ""),
            **{f"share_{k}_percent": round(v, 2) for k, v in shares.items()},
            "share_neighbour_search_percent": round(shares["cell_list_build"] + shares["verlet_check_and_rhs_self"], 2),
            **provenance(s)}])

    print("\nfront against Martin & Moyce (1952), relative deviation of Z over the measured points with Z < 4:")
    for d in deviation:
        print(f"  {d['formulation']:20s} dx={d['dx']:<6g} {d['settings']:10s} {d['status']:9s} points {d['points_compared']}/"
              f"{d['points_available']}  max {100 * d['max_rel_deviation']:6.1f} %  mean "
              f"{100 * d['mean_rel_deviation']:6.1f} %  (signed {100 * d['mean_signed_deviation']:+6.1f} %)")
    # A defect: a crash, a non-finite value in any run, or a run that finished `ok` with a particle
    # through a wall or over it (the scene ends such a run as unstable at the step it happens,
    # naming the particle: wall_failure = stop, its default). An `unstable` run is a finding,
    # reported in stability.csv and paper/dam_break.md, not a defect.
    # mx.run has recorded the crashes (and NaN in an ok run's outputs) in crashes.txt already;
    # the scene-specific defects are added there with the run's command line.
    cmds = [r["cmd"] for r in runs.values()]  # in the order of `stability`
    defects = [(s, c) for s, c in zip(stability, cmds) if s["crashed"] or s["nonfinite_values_in_series"] or
               (s["status"] == "ok" and (s["max_penetrated"] or s["max_escaped"]))]
    for s, cmd in defects:
        print(f"DEFECT: {s['formulation']} dx={s['dx']}: {s}", file=sys.stderr)
        if not s["crashed"]:
            crashes.record(cmd, f"non-finite values in series.csv: {s['nonfinite_values_in_series']}, "
                                f"penetrated {s['max_penetrated']:g}, escaped {s['max_escaped']:g}")
    for s in stability:
        if s["status"] != "ok":
            print(f"note: {s['formulation']} dx={s['dx']} {s['settings']}: {s['status']} at T = {s['T_reached']}: "
                  f"{s['message']}", file=sys.stderr)
    return 3 if defects or crashes.count else 0


if __name__ == "__main__":
    sys.exit(main())
