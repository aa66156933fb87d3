"""A roofline reading of standard SPH's pair loops (issue 13 item 5): achieved GFLOP/s and bytes per
pair against the machine's ceilings, from molsph_benchmark's rhs.csv (pair loops alone and inside
a run, 2-D drop and dam break, one thread).

Flops and bytes per pair are counted from the source of the two tiled passes every standard-SPH
evaluation runs (this VM exposes no hardware counters, so they are counts, not measurements):

  XSPH pass (physics/xsph_monaghan1989.hpp, XsphMonaghan1989::prepare), per pair:
    distance 3D-1, sqrt 1, cubic-spline W 11 (q, 2-q, 1-q, cubes, combination), weight
    m_j W / ((rho_i + rho_j) / 2) 4, sum of w (v_j - v_i) 3D                     -> 6D + 15
    gathered: x_j, v_j (8D each), m_j, rho_j (8 each), the index j (4)           -> 16D + 20 B
  main pass (formulation/standard_sph.hpp, tiled_pass), per pair:
    distance 3D-1, sqrt 1, gradient factor 9 (both branches: the lanes compute the select),
    gradient D, p_i/rho_i^2 + p_j/rho_j^2 1, viscosity 3D+13 (v_ij . r_ij, mu_ij, Pi_ij of eq. 24
    with its mean c and rho and one divide), m_j (...) 1, acceleration 2D (FMAs), (u_i - u_j) . grad
    3D-1, V_j (...) 2                                                             -> 12D + 25
    gathered: x_j, v_j, u_j (8D each), p_j/rho_j^2, m_j, rho_j, V_j, c_j (8 each), j (4) -> 24D + 44 B
  (an FMA counts 2, every other operation 1.) In 2-D: 76 flops and 144 bytes a pair.

The bytes are what the loops load per pair from the cache hierarchy (the neighbour's data, gathered);
with particles in spatial order the same data serve ~20 pairs, so the traffic from memory is far
smaller (a particle's state is ~100 B against ~20 x 144 B of loads). Ceilings: FP64 peak 57.5
GFLOP/s a core (one 512-bit FMA a cycle, ../shared/performance-notes.md) and the same notes'
calibration loop (a padded 8-lane gather loop of about 57 flops, 3.2e8 pairs/s: 18 GFLOP/s, the
gather-bound ceiling a loop of this shape reached here); the memory line is a triad measured by this
script with numpy on 8e7-byte arrays (one thread; five streams of 8 bytes an element counted).

usage: /usr/bin/python3 roofline.py --out DIR      (reads DIR/rhs.csv; writes DIR/roofline.csv, .png)
"""
from __future__ import annotations

import argparse
import csv
import sys
import time
from pathlib import Path

import numpy as np

PEAK_GFLOPS = 57.5         # ../shared/performance-notes.md
CALIBRATION_PAIRS = 3.2e8  # same notes: padded 8-lane gather loop, ~57 flops a pair
CALIBRATION_FLOPS = 57


def counts(dim: int) -> tuple[int, int]:
    """(flops, bytes) a pair of standard SPH's two tiled passes (module docstring)."""
    flops = (6 * dim + 15) + (12 * dim + 25)
    nbytes = (16 * dim + 20) + (24 * dim + 44)
    return flops, nbytes


def triad_gbs() -> float:
    """a = b + s c over 1e7 doubles (three 80 MB streams), best of 5: bytes moved / second."""
    n = 10_000_000
    b, c = np.random.rand(n), np.random.rand(n)
    a = np.empty_like(b)
    best = float("inf")
    for _ in range(5):
        t0 = time.perf_counter()
        np.multiply(c, 3.0, out=a)
        np.add(a, b, out=a)
        best = min(best, time.perf_counter() - t0)
    return 5 * 8 * n / best / 1e9  # numpy's two passes: read c, write a; read a and b, write a


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True)
    a = ap.parse_args()
    if not (a.out / "rhs.csv").exists():
        print(f"roofline.py: no {a.out / 'rhs.csv'} (run molsph_benchmark's rhs section first)", file=sys.stderr)
        return 2
    rows_in = list(csv.DictReader(open(a.out / "rhs.csv")))
    flops, nbytes = counts(2)
    bandwidth = triad_gbs()
    rows = []
    for r in rows_in:
        if r["formulation"] != "standard":
            continue
        for where, col in (("loops", "pairs_per_second_loops"), ("run", "pairs_per_second_run")):
            pairs = float(r[col])
            rows.append({"scene": r["scene"], "search": r["search"], "particles": r["particles"], "measure": where,
                         "pairs_per_second": pairs, "flops_per_pair": flops, "bytes_per_pair": nbytes,
                         "gflops": pairs * flops / 1e9, "gbytes_per_second": pairs * nbytes / 1e9,
                         "share_of_peak": pairs * flops / 1e9 / PEAK_GFLOPS,
                         "share_of_calibration_loop": pairs / CALIBRATION_PAIRS})
    keys = list(rows[0].keys())
    with open(a.out / "roofline.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys + ["triad_gbytes_per_second"])
        for r in rows:
            w.writerow([f"{r[k]:.4g}" if isinstance(r[k], float) else r[k] for k in keys] + [f"{bandwidth:.3g}"])
    print(f"standard SPH, 2-D: {flops} flops and {nbytes} bytes a pair (counted); intensity {flops / nbytes:.2f} flop/B")
    print(f"ceilings: FP64 peak {PEAK_GFLOPS} GFLOP/s; calibration gather loop "
          f"{CALIBRATION_PAIRS * CALIBRATION_FLOPS / 1e9:.1f} GFLOP/s; numpy triad {bandwidth:.1f} GB/s")
    for r in rows:
        print(f"  {r['scene']:10s} {r['search']:10s} {r['measure']:5s} {r['pairs_per_second']:.3g} pairs/s = "
              f"{r['gflops']:.2f} GFLOP/s ({100 * r['share_of_peak']:.1f} % of peak), {r['gbytes_per_second']:.1f} GB/s "
              f"of loads, {r['share_of_calibration_loop']:.2f} of the calibration loop's pair rate "
              f"({r['gflops'] / (CALIBRATION_PAIRS * CALIBRATION_FLOPS / 1e9):.2f} of its GFLOP/s)")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 5))
    ai = np.logspace(-2, 2, 200)
    ax.loglog(ai, np.minimum(PEAK_GFLOPS, bandwidth * ai), "k-",
              label=f"FP64 peak / numpy triad {bandwidth:.0f} GB/s (as if every load came from memory)")
    ax.axhline(CALIBRATION_PAIRS * CALIBRATION_FLOPS / 1e9, color="grey", ls="--",
               label="calibration 8-lane gather loop (performance notes)")
    intensity = flops / nbytes
    for r in rows:
        if r["search"] != "cell-list":
            continue
        ax.plot(intensity, r["gflops"], "o" if r["measure"] == "loops" else "s",
                label=f"{r['scene']}, {r['measure']}: {r['gflops']:.1f} GFLOP/s")
    ax.set_xlabel("flops per byte loaded (counted, cache traffic)")
    ax.set_ylabel("GFLOP/s (one core)")
    ax.set_title("standard SPH pair loops, 2-D, N = 2e4")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(a.out / "roofline.png", dpi=130)
    print(f"figure: {a.out / 'roofline.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
