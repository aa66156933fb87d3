"""Particles kept in order during a run (issue 13 item 2): what a shuffled start costs over a whole
run with and without re-numbering (`--set resort_every=K`), and what re-numbering does for a flow
that mixes its particles (the dam break), through the `molsph` binary.

Each case is one `molsph run` with --threads 1 and --vtk off; the measure is integration_seconds of
its summary.json (the time inside the integrator loop, outputs included). Ratios are to the sorted
case of the same scene measured in the same invocation of this script (the machine is noisy:
compare within one table only).

  drop       elliptical-drop, standard SPH, modified Euler at the CFL rule, N particles, t_end chosen
             for about 100 steps, 20 outputs: morton (sorted at set-up), shuffled (a fixed random
             numbering, never re-numbered), shuffled + resort_every (re-numbered along Morton at the
             first output after every K neighbour-list builds).
  dam-break  the flat dam break at dx, to t_end: the cell order at set-up with and without
             re-numbering along the cells, and shuffled with and without it.

usage: /usr/bin/python3 resort.py [--quick] [--out DIR]   (writes DIR/resort.csv, prints a table)
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent


def molsph() -> str:
    return os.environ.get("MOLSPH", str(ROOT / "build" / "release" / "molsph"))


def run(scene: str, sets: list[str], t_end: float, outputs: int, work: Path) -> dict:
    args = [molsph(), "run", scene, "--threads", "1", "--vtk", "off", "--quiet", "--t-end", f"{t_end:g}",
            "--output-every", f"{t_end / outputs:.17g}", "--output", str(work)]
    for s in sets:
        args += ["--set", s]
    done = subprocess.run(args, capture_output=True, text=True)
    summary = json.loads((work / "summary.json").read_text()) if (work / "summary.json").exists() else {}
    if done.returncode != 0 or summary.get("status") != "ok":
        raise SystemExit(f"resort.py: {' '.join(args)} failed ({done.returncode}): {done.stderr.strip()}")
    return summary


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small cases (CI), seconds")
    ap.add_argument("--out", type=Path, default=HERE / "out")
    a = ap.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    if a.quick:
        drop = (5_000, 0.0008)
        dam = (0.05, 0.2)
    else:
        drop = (100_000, 0.00025)
        dam = (0.01, 0.5)
    cases = [
        ("drop", "elliptical-drop", [f"particles={drop[0]}"], drop[1], "morton", ["particle_order=morton"]),
        ("drop", "elliptical-drop", [f"particles={drop[0]}"], drop[1], "shuffled", ["particle_order=shuffled"]),
        ("drop", "elliptical-drop", [f"particles={drop[0]}"], drop[1], "shuffled + resort_every=1",
         ["particle_order=shuffled", "resort_every=1"]),
        ("drop", "elliptical-drop", [f"particles={drop[0]}"], drop[1], "shuffled + resort_every=4",
         ["particle_order=shuffled", "resort_every=4"]),
        ("dam-break", "dam-break", [f"dx={dam[0]:g}"], dam[1], "cells", ["particle_order=cells"]),
        ("dam-break", "dam-break", [f"dx={dam[0]:g}"], dam[1], "cells + resort_every=4",
         ["particle_order=cells", "resort_every=4", "resort_order=cells"]),
        ("dam-break", "dam-break", [f"dx={dam[0]:g}"], dam[1], "shuffled", ["particle_order=shuffled"]),
        ("dam-break", "dam-break", [f"dx={dam[0]:g}"], dam[1], "shuffled + resort_every=4",
         ["particle_order=shuffled", "resort_every=4", "resort_order=cells"]),
    ]
    rows = []
    base: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for k, (label, scene, sets, t_end, order, extra) in enumerate(cases):
            s = run(scene, sets + extra, t_end, 20, Path(tmp) / f"case{k}")
            secs = float(s["integration_seconds"])
            base.setdefault(label, secs)  # the first case of each scene is its sorted reference
            rows.append({"scene": label, "particles": s["particles"], "order": order, "t_end": t_end,
                         "steps": s["steps"], "neighbour_builds": s["neighbour_builds"],
                         "resorts": s["particle_resorts"], "integration_seconds": secs,
                         "ratio_to_sorted": secs / base[label]})
            print(f"{label:10s} N={s['particles']:>7} {order:26s} steps={s['steps']:>5} builds={s['neighbour_builds']:>4} "
                  f"resorts={s['particle_resorts']:>3} {secs:8.2f} s  x{secs / base[label]:.3f}", flush=True)
    keys = list(rows[0].keys())
    with open(a.out / "resort.csv", "w") as f:
        f.write(",".join(keys) + "\n")
        for r in rows:
            f.write(",".join(f"{r[k]:.6g}" if isinstance(r[k], float) else str(r[k]) for k in keys) + "\n")
    print(f"table: {a.out / 'resort.csv'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
