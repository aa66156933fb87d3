"""Runs on MPI ranks (issue 15, first stage: system/distributed_rhs.hpp): strong and weak scaling of
`mpirun -n R molsph run ...` on this machine's loopback ranks, against the same command line on one
process, and the communication a right-hand-side evaluation costs.

Each case runs the same command line on 1 process (no mpirun), on 2 ranks, and with 2 OpenMP threads
in one process (the alternative on one node), each with --threads 1 a rank and --vtk off; the measure
is integration_seconds of summary.json, the fastest of --repeat interleaved runs. Strong scaling: efficiency = t(1) / (R t(R)). Weak scaling:
the drop with N particles on one process against 2 N on 2 ranks, efficiency = t(1, N) / t(2, 2N).
Every 2-rank final.csv is compared with the one-process one (they must be the same bytes).

Communication in this stage: at each evaluation rank 0 broadcasts the state, (2 Dim + 1) N doubles,
and gathers the derivative, (2 Dim + 1) N (R - 1) / R doubles; with a corrected formulation each
step adds the state's broadcast again and N (R - 1) / R amplification values (the step rule).
Written as bytes per evaluation beside the measured halo (rank 0's local particles minus its block,
at the end of the run: the load balance may have moved the blocks, `rebalances` times).

usage: /usr/bin/python3 ranks.py [--quick] [--out DIR]   (writes DIR/ranks.csv, prints a table)
Needs a molsph built with MPI and mpirun (MPIRUN, default mpirun); without them it says so, exit 0.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent


def molsph() -> str:
    return os.environ.get("MOLSPH", str(ROOT / "build" / "release" / "molsph"))


# Open MPI's shared-memory transport moves a large message by one copy through the kernel (CMA,
# process_vm_readv) by default; on this machine's virtual CPUs that copy measured slower than the
# two copies through shared memory it otherwise makes (rank 0 at 1e5 particles: 1.3 s against
# 0.8 s of broadcast and gather in a 7 s run). Each strong case also runs on 2 ranks with it off,
# a launcher setting that changes no result (the final.csv is compared too).
NO_SINGLE_COPY = {"OMPI_MCA_btl_vader_single_copy_mechanism": "none"}


def launch(ranks: int, threads: int, args: list[str], work: Path, extra_env: dict | None = None) -> dict:
    cmd = [molsph(), "run", *args, "--threads", str(threads), "--vtk", "off", "--quiet", "--output", str(work)]
    env = dict(os.environ)
    env.update(extra_env or {})
    if ranks > 1:
        cmd = [os.environ.get("MPIRUN", "mpirun"), "-n", str(ranks), *cmd]
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    done = subprocess.run(cmd, capture_output=True, text=True, env=env)
    summary = json.loads((work / "summary.json").read_text()) if (work / "summary.json").exists() else {}
    if done.returncode != 0 or summary.get("status") != "ok":
        raise SystemExit(f"ranks.py: {' '.join(cmd)} failed ({done.returncode}): {done.stderr.strip()[-400:]}")
    return summary


BREAKDOWN_KEYS = ("rank0_serial_s", "rank0_evaluation_s", "slowest_evaluation_s", "rank0_communication_s")


def breakdown(summary: dict) -> dict:
    """Where a 2-rank run's time went (summary.json): rank 0's serial work (the integrator, the
    step rule, outputs: every other rank waits through it), its own evaluations, the slowest
    rank's evaluations, and rank 0's broadcast, gather and waiting for the slowest rank."""
    inside = summary.get("rank0_distributed_seconds", 0.0)
    evaluations = summary.get("rank_evaluation_seconds", [0.0])
    return dict(rank0_serial_s=summary["integration_seconds"] - inside, rank0_evaluation_s=evaluations[0],
                slowest_evaluation_s=max(evaluations), rank0_communication_s=inside - evaluations[0])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small cases (CI), seconds")
    ap.add_argument("--out", type=Path, default=HERE / "out")
    ap.add_argument("--repeat", type=int, default=None, help="runs of each case, fastest kept (default 3, quick 1)")
    a = ap.parse_args()
    a.repeat = a.repeat or (1 if a.quick else 3)
    a.out.mkdir(parents=True, exist_ok=True)
    if shutil.which(os.environ.get("MPIRUN", "mpirun")) is None:
        print("ranks.py: no mpirun on PATH: nothing measured")
        return 0
    n_drop, t_drop = (5_000, 0.0004) if a.quick else (100_000, 0.0004)
    dx_dam, t_dam = (0.04, 0.1) if a.quick else (0.005, 0.01)
    morton = ["--set", "particle_order=morton"]
    cases = [
        ("drop standard", "strong", ["elliptical-drop", "--set", f"particles={n_drop}", "--t-end", f"{t_drop:g}", *morton]),
        ("drop standard, ring order", "strong",
         ["elliptical-drop", "--set", f"particles={n_drop}", "--t-end", f"{t_drop:g}"]),
        ("drop corrected", "strong", ["elliptical-drop", "--formulation", "corrected", "--set", f"particles={n_drop}",
                                      "--t-end", f"{t_drop / 2:g}", *morton]),
        ("dam break standard", "strong", ["dam-break", "--set", f"dx={dx_dam:g}", "--t-end", f"{t_dam:g}", *morton]),
    ]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        for name, kind, args in cases:
            # Interleaved repeats, the fastest of each kept (the machine is shared: a slow run
            # is contention, not the code).
            runs = {"one": [], "two": [], "two_copy": [], "threads": []}
            for _ in range(a.repeat):
                runs["one"].append(launch(1, 1, args, work / "one"))
                runs["two"].append(launch(2, 1, args, work / "two"))
                runs["two_copy"].append(launch(2, 1, args, work / "two_copy", NO_SINGLE_COPY))
                runs["threads"].append(launch(1, 2, args, work / "threads"))
            one, two, two_copy, threads = (min(runs[k], key=lambda s: s["integration_seconds"])
                                           for k in ("one", "two", "two_copy", "threads"))
            one_bytes = (work / "one" / "final.csv").read_bytes()
            same = one_bytes == (work / "two" / "final.csv").read_bytes() == (work / "two_copy" / "final.csv").read_bytes()
            n = one["particles"]
            dim = 3 if "z" in (work / "one" / "final.csv").read_text().split("\n", 1)[0].split(",") else 2
            evals = two["rhs_evaluations"]
            bytes_per_eval = 8 * (2 * dim + 1) * n * (1 + 1 / 2)
            rows.append(dict(case=name, kind=kind, particles=n, steps=two["steps"], rhs_evaluations=evals,
                             t_one=one["integration_seconds"], t_two_ranks=two["integration_seconds"],
                             t_two_threads=threads["integration_seconds"],
                             efficiency_ranks=one["integration_seconds"] / (2 * two["integration_seconds"]),
                             efficiency_threads=one["integration_seconds"] / (2 * threads["integration_seconds"]),
                             t_two_ranks_no_single_copy=two_copy["integration_seconds"],
                             efficiency_ranks_no_single_copy=one["integration_seconds"] / (2 * two_copy["integration_seconds"]),
                             **breakdown(two), **{k + "_no_single_copy": v for k, v in breakdown(two_copy).items()},
                             rank0_local=two.get("rank0_local_particles"),
                             rank0_particles=two.get("rank0_particles"),
                             rank0_halo=two.get("rank0_local_particles", 0) - two.get("rank0_particles", 0),
                             rebalances=two.get("rank_rebalances"),
                             halo_selections=two.get("rank0_halo_selections"),
                             mbytes_per_evaluation=bytes_per_eval / 1e6, identical=same))
        # Weak scaling: N on one process against 2 N on 2 ranks.
        half = ["elliptical-drop", "--set", f"particles={n_drop // 2}", "--t-end", f"{t_drop:g}", *morton]
        whole = ["elliptical-drop", "--set", f"particles={n_drop}", "--t-end", f"{t_drop:g}", *morton]
        one = min((launch(1, 1, half, work / "weak_one") for _ in range(a.repeat)),
                  key=lambda s: s["integration_seconds"])
        two = min((launch(2, 1, whole, work / "weak_two") for _ in range(a.repeat)),
                  key=lambda s: s["integration_seconds"])
        # The step count grows with N (the CFL step shrinks with dx): compare the time per step.
        per_one = one["integration_seconds"] / one["steps"]
        per_two = two["integration_seconds"] / two["steps"]
        rows.append(dict(case="drop standard, N per rank fixed", kind="weak", particles=f"{one['particles']}/{two['particles']}",
                         steps=f"{one['steps']}/{two['steps']}", rhs_evaluations=two["rhs_evaluations"],
                         t_one=one["integration_seconds"], t_two_ranks=two["integration_seconds"], t_two_threads="",
                         efficiency_ranks=per_one / per_two, efficiency_threads="", t_two_ranks_no_single_copy="",
                         efficiency_ranks_no_single_copy="", **{k: "" for k in BREAKDOWN_KEYS},
                         **{k + "_no_single_copy": "" for k in BREAKDOWN_KEYS}, rank0_local=two.get("rank0_local_particles"),
                         rank0_particles=two.get("rank0_particles"), rank0_halo="", rebalances=two.get("rank_rebalances"),
                         halo_selections=two.get("rank0_halo_selections"), mbytes_per_evaluation="",
                         identical=""))
    with open(a.out / "ranks.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    print(f"{'case':34} {'kind':6} {'N':>13} {'t1 s':>8} {'2 ranks':>8} {'2 thr':>8} {'eff R':>6} {'eff T':>6} "
          f"{'halo':>7} {'MB/eval':>8} same  eff R (no CMA)  rank 0: serial / eval / comm s")
    for r in rows:
        def fmt(v, spec):
            return format(v, spec) if isinstance(v, (int, float)) else str(v)
        print(f"{r['case']:34} {r['kind']:6} {fmt(r['particles'], '>13')} {fmt(r['t_one'], '8.2f')} "
              f"{fmt(r['t_two_ranks'], '8.2f')} {fmt(r['t_two_threads'], '>8.2f') if r['t_two_threads'] != '' else '':>8} "
              f"{fmt(r['efficiency_ranks'], '6.2f')} {fmt(r['efficiency_threads'], '6.2f') if r['efficiency_threads'] != '' else '':>6} "
              f"{fmt(r['rank0_halo'], '>7')} {fmt(r['mbytes_per_evaluation'], '8.2f') if r['mbytes_per_evaluation'] != '' else '':>8} "
              f"{r['identical']!s:5} {fmt(r['efficiency_ranks_no_single_copy'], '13.2f'):>13}  "
              f"{fmt(r['rank0_serial_s'], '.2f')} / {fmt(r['rank0_evaluation_s'], '.2f')} / {fmt(r['rank0_communication_s'], '.2f')}")
    if any(r["identical"] is False for r in rows):
        print("ranks.py: a 2-rank final.csv differs from the one-process run's")
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
