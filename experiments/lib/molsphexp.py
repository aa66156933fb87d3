"""Shared helpers of the convergence, work-precision and stability experiments (issue 5).

Runs the molsph binary one process at a time, reads what each run wrote (summary.json,
series.csv, final.csv), detects defects (a crash: an exit code other than 0/1/2, a missing
summary.json, NaN or Inf in an output of a run that reported `ok`), and appends CSV rows that
carry the provenance every row needs (binary commit, repository head, binary hash, full command
line, core count, library versions).

Only the Python standard library and numpy; matplotlib is imported by the plot scripts alone.
Always run with /usr/bin/python3.
"""
from __future__ import annotations

import csv
import hashlib
import json
import math
import os
import resource
import shlex
import shutil
import subprocess
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2

PROVENANCE_COLUMNS = [
    "git_commit", "repo_head", "molsph_sha256", "command_line", "nproc", "molsph_version",
    "sundials_version", "eigen_version", "nanoflann_version", "fmt_version",
]

# the binary, and the registry from `molsph list --json` (molsph_listing.py)
from molsph_listing import listing, molsph_binary, registry, stages  # noqa: E402,F401 (re-exported)


def _git(*args: str) -> str:
    try:
        return subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True,
                              check=True).stdout.strip()
    except Exception:  # noqa: BLE001 - provenance is best effort
        return "unknown"


_STATIC: dict | None = None
_SHA: tuple = (None, "missing")


def binary_sha() -> str:
    """First 12 hex digits of the binary's SHA-256, recomputed when the file changes (someone
    may rebuild build/release/molsph during a sweep; the column then shows it)."""
    global _SHA
    binary = Path(molsph_binary())
    try:
        st = binary.stat()
    except OSError:
        return "missing"
    key = (st.st_mtime_ns, st.st_size, st.st_ino)
    if _SHA[0] != key:
        _SHA = (key, hashlib.sha256(binary.read_bytes()).hexdigest()[:12])
    return _SHA[1]


def static_provenance() -> dict:
    """Machine and source facts: core count, repository head (with -dirty when tracked files
    differ from it), and the binary's hash."""
    global _STATIC
    if _STATIC is None:
        head = _git("rev-parse", "--short=12", "HEAD")
        dirty = _git("status", "--porcelain", "--untracked-files=no")
        _STATIC = {"repo_head": head + ("-dirty" if dirty and dirty != "unknown" else ""),
                   "nproc": len(os.sched_getaffinity(0))}  # what `nproc` prints
    return {**_STATIC, "molsph_sha256": binary_sha()}


# --------------------------------------------------------------------------------------------
# one run

class Crashes:
    """Collects defects (crashes, NaN outputs) with their exact command lines."""

    def __init__(self, path: Path):
        self.path = path
        self.count = 0
        self.notes = set()

    def record(self, cmd: str, reason: str):
        self.count += 1
        with open(self.path, "a") as f:
            f.write(f"{time.strftime('%Y-%m-%d %H:%M:%S')}\t{reason}\t{cmd}\n")
        print(f"DEFECT: {reason}: {cmd}", flush=True)

    def note(self, cmd: str, what: str):
        """Not a defect, but worth a line once per kind (written to notes.txt beside)."""
        if what in self.notes:
            return
        self.notes.add(what)
        with open(self.path.with_name("notes.txt"), "a") as f:
            f.write(f"{what}\t{cmd}\n")


def temporal_sweep():
    """experiments/04_temporal_convergence/sweep.py as a module: its problems (FULL, QUICK), the
    reference runs and the error measure that experiments 06 share."""
    import importlib.util
    path = Path(__file__).resolve().parent.parent / "04_temporal_convergence" / "sweep.py"
    spec = importlib.util.spec_from_file_location("temporal_sweep", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def sweep_start(doc: str, quick_help: str, default_out: Path):
    """The common start of a sweep.py: parses --quick and --out (default `default_out`), creates
    the output folder, clears its crashes.txt. Returns (args, out, crashes)."""
    import argparse
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help=quick_help)
    ap.add_argument("--out", type=Path, default=default_out)
    args = ap.parse_args()
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    (out / "crashes.txt").unlink(missing_ok=True)
    return args, out, Crashes(out / "crashes.txt")


def nonfinite_columns(path: Path) -> dict:
    """Columns of a CSV output holding NaN or Inf: {column: 'nan' | 'inf'}."""
    found = {}
    if not path.exists():
        return found
    with open(path) as f:
        header = next(f, "").strip().split(",")
        for line in f:
            for col, cell in zip(header, line.strip().split(",")):
                low = cell.strip().lower().lstrip("+-")
                if low == "nan":
                    found[col] = "nan"
                elif low in ("inf", "infinity") and found.get(col) != "nan":
                    found[col] = "inf"
    return found


def output_defect(outdir: Path) -> tuple[str, str]:
    """(defect, note) for the outputs of an ok run. A defect: NaN anywhere, or Inf in final.csv.
    A note only: Inf in a series.csv column (e.g. a minimum over no evaluations yet at t = 0)."""
    defect, notes = [], []
    for name in ("final.csv", "series.csv"):
        for col, kind in nonfinite_columns(outdir / name).items():
            if kind == "nan" or name == "final.csv":
                defect.append(f"{kind} in {name}:{col}")
            else:
                notes.append(f"{kind} in {name}:{col}")
    return "; ".join(defect), "; ".join(notes)


def run(scene: str, outdir: Path, args: list[str], crashes: Crashes | None = None,
        timeout: float = 900.0, vtk: bool = False, prefix: tuple = (), reuse: bool = False) -> dict:
    """Runs `molsph run SCENE --output OUTDIR --quiet --vtk off ARGS` and reads the result.

    vtk: ParaView output on (`--vtk on`) instead. prefix: a command the run goes under (e.g.
    `perf record -o FILE --`). reuse: keep a finished run in OUTDIR whose summary.json records
    the same command line and the binary's commit, instead of running it again.

    Returns a dict with rc, status ('ok', 'unstable', 'error', 'bad-input', 'crash', 'timeout'),
    message, summary (the parsed summary.json or {}), cmd (the exact command line), wall (our
    own clock), cpu (user + system seconds of the run; NaN when reused) and defect (a reason
    string or '').
    """
    outdir = Path(outdir)
    cmd = [*prefix, molsph_binary(), "run", scene, "--output", str(outdir), "--quiet", "--vtk",
           "on" if vtk else "off", *args]
    cmd_text = shlex.join(cmd)
    if reuse and (old := _reusable(outdir, cmd[len(prefix) + 1:])):
        return {"rc": EXIT_OK if old.get("status") == "ok" else EXIT_FAILED, "status": old.get("status", "?"),
                "message": old.get("message", ""), "summary": old, "cmd": cmd_text,
                "wall": float(old.get("wall_seconds", math.nan)), "cpu": math.nan, "defect": "", "dir": outdir,
                "reused": True}
    if outdir.exists():
        shutil.rmtree(outdir)
    outdir.parent.mkdir(parents=True, exist_ok=True)
    cpu0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    for attempt in range(60):  # someone may be relinking the binary (EACCES / ETXTBSY): wait
        t0 = time.perf_counter()
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
            rc, stderr = proc.returncode, proc.stderr.strip()
            break
        except subprocess.TimeoutExpired as exc:
            rc, stderr = None, f"timeout after {timeout:.0f} s"
            stderr += (" " + exc.stderr.decode() if isinstance(exc.stderr, bytes) else "")
            break
        except OSError as exc:
            if attempt == 59:
                raise
            print(f"molsphexp: cannot start the binary ({exc}); retrying in 10 s", flush=True)
            time.sleep(10)
    wall = time.perf_counter() - t0
    cpu1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    # CPU time of the run (user + system): on a shared machine a steadier measure than wall time.
    cpu = (cpu1.ru_utime - cpu0.ru_utime) + (cpu1.ru_stime - cpu0.ru_stime)
    summary_path = outdir / "summary.json"
    summary = {}
    defect = note = ""
    if summary_path.exists():
        try:
            summary = json.loads(summary_path.read_text())
        except json.JSONDecodeError as exc:
            defect = f"unreadable summary.json ({exc})"
    if rc is None:
        status = "timeout"
    elif rc == EXIT_BAD_INPUT:
        status = "bad-input"
    elif rc not in (EXIT_OK, EXIT_FAILED):
        status, defect = "crash", f"exit code {rc}"
    elif not summary:
        status, defect = "crash", defect or f"exit code {rc} but no summary.json"
    else:
        status = summary.get("status", "?")
        if (rc == EXIT_OK) != (status == "ok"):
            defect = f"exit code {rc} with status {status}"
        if status == "ok":
            bad, note = output_defect(outdir)
            defect = defect or (f"ok run with {bad}" if bad else "")
    if defect and crashes is not None:
        crashes.record(cmd_text, defect)
    if status == "ok" and note and crashes is not None:
        crashes.note(cmd_text, note)
    message = summary.get("message") or (stderr.splitlines()[-1] if stderr else "")
    return {"rc": rc, "status": status, "message": message, "summary": summary, "cmd": cmd_text,
            "wall": wall, "cpu": cpu, "defect": defect, "dir": outdir, "reused": False}


def _reusable(outdir: Path, argv: list[str]) -> dict | None:
    """The summary of a finished run in outdir made by this binary's commit with these
    arguments (summary.json's command_line is the argv as typed, after the program name), or None."""
    try:
        old = json.loads((outdir / "summary.json").read_text())
    except (OSError, json.JSONDecodeError):
        return None
    version = subprocess.run([molsph_binary(), "--version"], capture_output=True, text=True).stdout
    same = old.get("command_line") == " ".join(["molsph", *argv]) and old.get("git_commit", "?") in version
    return old if same and old.get("status") not in (None, "interrupted") else None


def provenance(res: dict) -> dict:
    s = res.get("summary", {}) or {}
    row = {k: s.get(k, "") for k in ("git_commit", "molsph_version", "sundials_version", "eigen_version",
                                     "nanoflann_version", "fmt_version")}
    row["command_line"] = res["cmd"]  # the full path of the binary; summary.json has the argv as typed
    row.update(static_provenance())
    return row


def run_best_of(scene, outdir, args, crashes=None, repeats=1, repeat_below=1.5, timeout=900.0):
    """One run; repeated up to `repeats` times in all when its wall time is below `repeat_below`
    seconds, keeping the minimum wall and integration times (the outputs are deterministic)."""
    res = run(scene, outdir, args, crashes, timeout)
    walls = [res["summary"].get("wall_seconds", math.nan)] if res["summary"] else [math.nan]
    integ = [res["summary"].get("integration_seconds", math.nan)] if res["summary"] else [math.nan]
    n = 1
    while n < repeats and res["status"] == "ok" and walls[0] < repeat_below:
        again = run(scene, outdir, args, None, timeout)
        if again["status"] != "ok":
            break
        walls.append(again["summary"]["wall_seconds"])
        integ.append(again["summary"]["integration_seconds"])
        res = again
        n += 1
    res["wall_min"] = float(np.nanmin(walls)) if np.isfinite(walls).any() else math.nan
    res["integration_min"] = float(np.nanmin(integ)) if np.isfinite(integ).any() else math.nan
    res["repeats"] = n
    return res


# --------------------------------------------------------------------------------------------
# outputs of a run

def read_final(run_dir: Path) -> np.ndarray | None:
    """final.csv as an array sorted by id (columns id,x,y,vx,vy,rho,p,m), or None."""
    path = Path(run_dir) / "final.csv"
    if not path.exists():
        return None
    try:
        a = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except ValueError:
        return None
    return a[np.argsort(a[:, 0])]


def read_series(run_dir: Path) -> dict:
    path = Path(run_dir) / "series.csv"
    if not path.exists():
        return {}
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    out = {}
    for key in rows[0]:
        try:
            out[key] = np.array([float(r[key]) for r in rows])
        except (TypeError, ValueError):
            pass
    return out


def state_error(run_final, ref_final, length: float, speed: float) -> dict:
    """Differences of final positions and velocities against a reference, ids matched.

    err_x = max_i |x_i - x_i^ref| / length, err_v = max_i |v_i - v_i^ref| / speed (Euclidean
    norm per particle, max over particles); the _rms forms average the squares over particles;
    err = max(err_x, err_v) is the measure the experiments fit and plot.
    """
    nan = {k: math.nan for k in ("err", "err_x", "err_v", "err_x_rms", "err_v_rms")}
    if run_final is None or ref_final is None or run_final.shape != ref_final.shape:
        return nan
    if not np.array_equal(run_final[:, 0], ref_final[:, 0]) or not np.isfinite(run_final).all():
        return nan
    dx = np.hypot(*(run_final[:, 1:3] - ref_final[:, 1:3]).T) / length
    dv = np.hypot(*(run_final[:, 3:5] - ref_final[:, 3:5]).T) / speed
    out = {"err_x": dx.max(), "err_v": dv.max(), "err_x_rms": math.sqrt(np.mean(dx ** 2)),
           "err_v_rms": math.sqrt(np.mean(dv ** 2))}
    out["err"] = max(out["err_x"], out["err_v"])
    return out


def fit_order(dts, errs, floor: float = 0.0):
    """Least-squares slope of log(err) against log(dt) over the finite points above `floor`.

    Returns (slope, number of points used); NaN with fewer than two points."""
    pts = [(d, e) for d, e in zip(dts, errs) if np.isfinite(e) and e > floor and e > 0]
    if len(pts) < 2:
        return math.nan, len(pts)
    x = np.log([p[0] for p in pts])
    y = np.log([p[1] for p in pts])
    return float(np.polyfit(x, y, 1)[0]), len(pts)


# --------------------------------------------------------------------------------------------
# CSV with provenance

class CsvLog:
    """Appends one row per run, flushing each row, so a sweep that is stopped keeps its rows."""

    def __init__(self, path: Path, columns: list[str]):
        self.path = Path(path)
        self.columns = list(columns) + [c for c in PROVENANCE_COLUMNS if c not in columns]
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with open(self.path, "w", newline="") as f:
            csv.writer(f).writerow(self.columns)

    def add(self, row: dict):
        with open(self.path, "a", newline="") as f:
            csv.writer(f).writerow([_fmt(row.get(c, "")) for c in self.columns])


def _fmt(v):
    if isinstance(v, float):
        return "nan" if math.isnan(v) else repr(v)
    return v


def read_csv(path: Path) -> list[dict]:
    with open(path) as f:
        return list(csv.DictReader(f))


def fnum(x) -> float:
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


def write_table(path: Path, columns: list[str], rows: list[dict]):
    """A small summary table (no provenance columns) for paper/data."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow([_fmt(r.get(c, "")) for c in columns])


def markdown_table(columns: list[str], rows: list[list]) -> str:
    lines = ["| " + " | ".join(columns) + " |", "| " + " | ".join("---" for _ in columns) + " |"]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)
