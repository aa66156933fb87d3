"""3-D performance (issue 14 item 5): pair interactions per second, cost per step from 1e4 to 1e6
particles and bytes per particle, for the ellipsoidal drop (every formulation) and the SPHERIC
dam break (standard SPH with its default density diffusion, both wall models), through the
`molsph` binary.

Each case runs `molsph run SCENE --dt DT --t-end 5 DT --output-every 5 DT --vtk off` (five modified
Euler steps, six right-hand sides with the first) under /usr/bin/time; the cost of a right-hand
side is integration_seconds / rhs_evaluations (CPU of the one thread: the runs use --threads 1),
the pair count the number of fluid pairs closer than 2h in the initial lattice, counted exactly
on its occupancy grid (the lattice moves by < 1e-4 dx in five steps, so the lists are those of
the run). Fluid-fluid pairs only: with dummy walls the fluid-wall pairs and the walls' pressure
extrapolation are work on top, so that rate understates the loops' throughput.
Bytes per particle: (peak RSS at N2 - peak RSS at N1) / (N2 - N1) of the same runs.

usage: /usr/bin/python3 three_d.py [--quick] [--out DIR]   (writes DIR/three_d.csv, prints a table)
"""
from __future__ import annotations

import argparse
import itertools
import json
import math
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "lib"))
import molsphexp as mx  # noqa: E402

DROP_N = [10_000, 100_000, 1_000_000]
QUICK_DROP_N = [2_000, 10_000]
DAM_DX = [0.04, 0.02, 0.01]  # 1.1e4, 8.5e4, 6.8e5 fluid particles
QUICK_DAM_DX = [0.1]
DT = 1e-7


def lattice_pairs(points: np.ndarray, spacing: np.ndarray, radius: float) -> int:
    """Ordered pairs (i, j), i != j, of lattice points closer than radius: each point's neighbours
    counted on the occupancy grid of the lattice (points are cell centres of `spacing`)."""
    idx = np.rint(points / spacing - 0.5).astype(np.int64)
    idx -= idx.min(axis=0)
    grid = np.zeros(idx.max(axis=0) + 1, dtype=bool)
    grid[tuple(idx.T)] = True
    reach = np.ceil(radius / spacing).astype(int)
    total = 0
    for off in itertools.product(*[range(-r, r + 1) for r in reach]):
        off = np.array(off)
        if not off.any() or np.linalg.norm(off * spacing) >= radius:
            continue
        j = idx + off
        ok = ((j >= 0) & (j < grid.shape)).all(axis=1)
        total += int(grid[tuple(j[ok].T)].sum())
    return total


def run_case(scene, sets, formulation, work):
    out = work / "run"
    cmd = ["/usr/bin/time", "-f", "%M", "-o", str(work / "rss"), mx.molsph_binary(), "run", scene,
           "--formulation", formulation, "--dt", f"{DT:g}", "--t-end", f"{5 * DT:g}", "--output-every", f"{5 * DT:g}",
           "--vtk", "off", "--threads", "1", "--quiet", "--output", str(out)]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, capture_output=True)
    summary = json.loads((out / "summary.json").read_text())
    final = np.loadtxt(out / "final.csv", delimiter=",", skiprows=1)
    return summary, final, int((work / "rss").read_text().split()[-1]) * 1024


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", type=Path, default=HERE / "out")
    a = ap.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    cases = []
    for f in ["standard", "corrected", "standard-corrected"]:
        for n in QUICK_DROP_N if a.quick else DROP_N:
            if f != "standard" and n > 100_000:
                continue  # the corrected formulations' 1e6 run takes ~10 minutes per step pair; left out
            cases.append(("ellipsoidal-drop", [f"particles={n}"], f))
    for walls in ["lennard-jones", "dummy"]:
        for dx in QUICK_DAM_DX if a.quick else DAM_DX:
            cases.append(("dam-break-3d", [f"dx={dx:g}", f"walls={walls}"], "standard"))
    rows = []
    for scene, sets, form in cases:
        with tempfile.TemporaryDirectory() as tmp:
            s, final, rss = run_case(scene, sets, form, Path(tmp))
        n = int(s["particles"])
        h = float(s["h"])
        pts = final[:, 1:4]
        if scene == "ellipsoidal-drop":
            dx = h / 1.5
            spacing = np.array([dx, dx, dx])
        else:
            cells = [int(v) for v in s["layout"].split(" lattice")[0].split("on a ")[1].split(" x ")]
            spacing = np.array([1.228 / cells[0], 1.0 / cells[1], 0.55 / cells[2]])
        pairs = lattice_pairs(pts - pts.min(axis=0) + spacing / 2, spacing, 2.0 * h)
        per_rhs = float(s["integration_seconds"]) / int(s["rhs_evaluations"])
        row = {"scene": scene, "settings": " ".join(sets), "formulation": form, "particles": n,
               "pairs_per_particle": pairs / n, "seconds_per_rhs": per_rhs, "fluid_pairs_per_second": pairs / per_rhs,
               "seconds_per_step_modified_euler": 2 * per_rhs, "peak_rss_bytes": rss,
               "git_commit": s.get("git_commit", ""), "command_line": s.get("command_line", "")}
        rows.append(row)
        print(f"{scene} {' '.join(sets)} {form}: N = {n}, {pairs / n:.1f} pairs a particle, {per_rhs:.4g} s a "
              f"right-hand side, {pairs / per_rhs:.3g} fluid pairs/s, peak RSS {rss / 2**20:.0f} MiB", flush=True)
    # Bytes per particle between the two largest runs of each scene/formulation/settings family.
    fam = {}
    for r in rows:
        key = (r["scene"], r["formulation"], r["settings"].split(" ")[-1] if r["scene"] == "dam-break-3d" else "")
        fam.setdefault(key, []).append(r)
    for key, rs in fam.items():
        rs.sort(key=lambda r: r["particles"])
        if len(rs) >= 2:
            r1, r2 = rs[-2], rs[-1]
            bpp = (r2["peak_rss_bytes"] - r1["peak_rss_bytes"]) / (r2["particles"] - r1["particles"])
            for r in rs:
                r["bytes_per_particle"] = bpp
            print(f"{key}: {bpp:.0f} bytes a particle (peak RSS between N = {r1['particles']} and {r2['particles']})")
            # the log-log slope of the cost per step against N
            slope = math.log(rs[-1]["seconds_per_rhs"] / rs[0]["seconds_per_rhs"]) / math.log(
                rs[-1]["particles"] / rs[0]["particles"])
            for r in rs:
                r["cost_slope"] = slope
            print(f"{key}: cost per step ~ N^{slope:.3f} from N = {rs[0]['particles']} to {rs[-1]['particles']}")
    cols = ["scene", "settings", "formulation", "particles", "pairs_per_particle", "seconds_per_rhs",
            "fluid_pairs_per_second", "seconds_per_step_modified_euler", "peak_rss_bytes", "bytes_per_particle",
            "cost_slope", "git_commit", "command_line"]
    mx.write_table(a.out / "three_d.csv", cols, rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
