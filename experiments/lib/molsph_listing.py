"""What a molsph binary can run, from `molsph list --json` (src/app/listing.hpp): the registry
helpers of experiments/lib/molsphexp.py (which re-exports them as mx.listing, mx.registry and
mx.stages). Only the Python standard library. Always run with /usr/bin/python3.
"""
from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def molsph_binary() -> str:
    return os.environ.get("MOLSPH", str(ROOT / "build" / "release" / "molsph"))


def listing() -> dict:
    """`molsph list --json` as parsed: scenes (with their --set keys), formulations (with
    theirs), integrators, kernels, neighbour searches and the defaults (README.md, molsph list)."""
    out = subprocess.run([molsph_binary(), "list", "--json"], capture_output=True, text=True, check=True).stdout
    return json.loads(out)


def registry() -> dict:
    """Scene, formulation, kernel and neighbour-search names, and the integrators, from
    `molsph list --json`.

    Integrators: name -> {order, embedded (None without an error estimate), steps ('fixed',
    'adaptive', 'fixed/adaptive'), evaluations (per step, as text), family, description, fixed
    (bool), adaptive (bool), misread, alias_of}. `misread` marks a table that SUNDIALS 6.4's
    ERKStep misreads as FSAL, which molsph therefore runs through ARKStep under its plain name
    (family ARKStep); `alias_of` names the plain table an `arkstep-NAME` entry duplicates: for
    those `NAME` and `arkstep-NAME` are the same code path (the experiments check this bit for
    bit once).
    """
    lst = listing()
    reg = {"scenes": [s["name"] for s in lst["scenes"]], "formulations": [f["name"] for f in lst["formulations"]],
           "kernels": list(lst["kernels"]), "neighbour_searches": list(lst["neighbour_searches"]),
           "integrators": {}}
    for i in lst["integrators"]:
        steps = "fixed/adaptive" if i["fixed_step"] and i["adaptive"] else "adaptive" if i["adaptive"] else "fixed"
        reg["integrators"][i["name"]] = {
            "order": i["order"], "embedded": i["embedded_order"], "steps": steps, "evaluations": i["evaluations"],
            "family": i["family"], "description": i["description"], "fixed": i["fixed_step"],
            "adaptive": i["adaptive"], "alias_of": None,
            "misread": i["family"] == "ARKStep" and not i["name"].startswith("arkstep-")}
    ints = reg["integrators"]
    for name, info in ints.items():
        if name.startswith("arkstep-") and ints.get(name[8:], {}).get("misread"):
            info["alias_of"] = name[8:]
    return reg


def stages(info: dict) -> int:
    """Evaluations per step from the registry's text ('7 (6 with FSAL)' -> 7; '~1-2' -> 1)."""
    text = info["evaluations"].split()[0] if info["evaluations"] else "1"
    try:
        return int(text)
    except ValueError:
        return 1
