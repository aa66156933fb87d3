"""What limits the order-6 Verner method with the smooth viscosity switch (issue 13 item 3).

paper/convergence.md measured, with the C^2 quintic ramp (`av_switch=smooth-c2`, the smooth switch
until 2026-12-18), rk4 at 4.0 and Dormand-Prince at 5.0 but Verner at 4.2-4.9 on the drop, and read
it as the ramp's limit: Pi_ij is C^2 in mu_ij, its third derivative jumps at mu_ij = -w, and each
step across such a jump makes a local error O(dt^4) whatever the method. The test of that reading
is a ramp smooth to a higher order, the degree-9 smoothstep (C^4; `av_switch=smooth` since), which
should move Verner up while rk4 and Dormand-Prince stay. The kernel sets a second limit: the cubic spline's second
derivative jumps at q = 1 and 2 (with no viscosity at all, Verner measured 5.20 on it and 6.06 on
Wendland C2), so each ramp runs on the cubic spline, Wendland C2 and Wendland C4.

For each (switch, kernel): an arkstep-verner reference at rtol 1e-14 and a check at 1e-13 (their
distance is the floor), then each method at dt = DT0 / 2^k until its error is below 3x the floor;
the error is the max-norm distance of final positions and velocities (experiment 04's measure);
orders are those of consecutive pairs above 3x the floor, and a least-squares fit over them.

usage: /usr/bin/python3 ramp_order.py [--quick] [--out DIR]   (writes DIR/ramp_order.csv, prints a table)
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "lib"))
import molsphexp as mx  # noqa: E402

SWITCHES = ["smooth-c2", "smooth"]
KERNELS = ["cubic-spline", "wendland-c2", "wendland-c4"]
METHODS = {"rk4": 4, "dormand-prince": 5, "verner": 6}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="300 particles, two rungs (CI), seconds")
    ap.add_argument("--out", type=Path, default=HERE / "out")
    a = ap.parse_args()
    particles, t_end, dt0, rungs = (300, 2e-4, 2e-5, 2) if a.quick else (1308, 1e-3, 4e-5, 6)
    kernels = ["cubic-spline"] if a.quick else KERNELS
    a.out.mkdir(parents=True, exist_ok=True)
    common = ["--set", f"particles={particles}", "--t-end", repr(t_end), "--output-every", repr(t_end)]
    rows = []
    for switch in SWITCHES:
        for kernel in kernels:
            variant = [*common, "--set", f"av_switch={switch}", "--kernel", kernel]
            finals = {}
            for label, rtol in (("ref", 1e-14), ("check", 1e-13)):
                d = a.out / "ramp_runs" / switch / kernel / label
                res = mx.run("elliptical-drop", d, [*variant, "--integrator", "arkstep-verner", "--rtol", repr(rtol),
                                                    "--initial-dt", "1e-7"], timeout=1800)
                if res["status"] != "ok":
                    raise SystemExit(f"ramp_order.py: reference {switch}/{kernel} {label}: {res['message']}")
                finals[label] = mx.read_final(d)
            floor = mx.state_error(finals["check"], finals["ref"], 1.0, 100.0)["err"]
            for method, order in METHODS.items():
                dts, errs = [], []
                for k in range(rungs):
                    dt = dt0 / 2 ** k
                    d = a.out / "ramp_runs" / switch / kernel / f"{method}_{k}"
                    res = mx.run("elliptical-drop", d, [*variant, "--integrator", method, "--dt", repr(dt)])
                    err = mx.state_error(mx.read_final(d) if res["status"] == "ok" else None, finals["ref"], 1.0, 100.0)["err"]
                    dts.append(dt)
                    errs.append(err)
                    if math.isfinite(err) and err < 3 * floor:
                        break
                above = [(t, e) for t, e in zip(dts, errs) if math.isfinite(e) and e > 3 * floor]
                pairs = [math.log(e0 / e1) / math.log(t0 / t1) for (t0, e0), (t1, e1) in zip(above, above[1:])]
                fit, used = mx.fit_order([t for t, _ in above], [e for _, e in above])
                rows.append(dict(switch=switch, kernel=kernel, integrator=method, theoretical_order=order,
                                 particles=particles, t_end=t_end, floor=floor,
                                 dts=" ".join(f"{t:g}" for t in dts), errors=" ".join(f"{e:.3g}" for e in errs),
                                 pair_orders=" ".join(f"{p:.2f}" for p in pairs), fit=fit, rungs_used=used,
                                 last_pair=pairs[-1] if pairs else math.nan))
                print(f"{switch:10} {kernel:13} {method:15} theory {order}  pairs {rows[-1]['pair_orders']:28} "
                      f"fit {fit:5.2f}  floor {floor:.2g}", flush=True)
    mx.write_table(a.out / "ramp_order.csv", list(rows[0].keys()), rows)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
