"""Checks that every file a molsph run left in its folder is whole, whatever moment the run was
killed at. Run with /usr/bin/python3:

    check_outputs.py RUN_DIR

CSV files (series.csv, final.csv): end with a newline, every row has the header's number of
columns, every field after the header is a number. summary.json parses as JSON with a status.
config.toml parses as TOML. particles.pvd and vtk/*.vtp parse as XML with a VTKFile root (a .vtp
with one Piece whose NumberOfPoints is positive, and every DataArray's base64 text decodes).
Temporaries NAME.tmpPID (a write the kill cut short, never renamed into place) are not run
files and are only counted. The checkpoint is binary and checked by the caller (its checksum).
Prints one line of counts; exits non-zero with a message for each problem.
"""
import base64
import json
import os
import re
import sys
import tomllib
import xml.etree.ElementTree as ET

problems = []
checked = 0
temporaries = 0


def check_csv(path):
    with open(path, "rb") as f:
        text = f.read().decode()
    if not text.endswith("\n"):
        problems.append(f"{path}: no newline at the end (partial last line)")
        return
    lines = text.split("\n")[:-1]
    if not lines:
        problems.append(f"{path}: empty")
        return
    columns = lines[0].count(",") + 1
    for k, line in enumerate(lines[1:], start=2):
        fields = line.split(",")
        if len(fields) != columns:
            problems.append(f"{path}:{k}: {len(fields)} fields, header has {columns}")
            return
        try:
            [float(x) for x in fields]
        except ValueError:
            problems.append(f"{path}:{k}: a field is not a number")
            return


def check_vtk(path):
    root = ET.parse(path).getroot()
    if root.tag != "VTKFile":
        problems.append(f"{path}: root is {root.tag}, not VTKFile")
        return
    if path.endswith(".vtp"):
        pieces = root.findall("./PolyData/Piece")
        if len(pieces) != 1 or int(pieces[0].get("NumberOfPoints")) <= 0:
            problems.append(f"{path}: no piece with points")
        for a in root.iter("DataArray"):
            if a.get("format") == "binary":
                base64.b64decode(a.text.strip(), validate=True)


def check(path):
    global checked, temporaries
    name = os.path.basename(path)
    if re.search(r"\.tmp\d+$", name):
        temporaries += 1
        return
    try:
        if name.endswith(".csv"):
            check_csv(path)
        elif name.endswith(".json"):
            with open(path) as f:
                if "status" not in json.load(f):
                    problems.append(f"{path}: no status")
        elif name.endswith(".toml"):
            with open(path, "rb") as f:
                tomllib.load(f)
        elif name.endswith(".vtp") or name.endswith(".pvd"):
            check_vtk(path)
        elif name in ("checkpoint", "molsph.lock"):
            pass
        else:
            problems.append(f"{path}: unexpected file")
            return
        checked += 1
    except Exception as e:  # any parse failure is a broken file
        problems.append(f"{path}: {type(e).__name__}: {e}")


run = sys.argv[1]
for folder in (run, os.path.join(run, "vtk")):
    if os.path.isdir(folder):
        for name in sorted(os.listdir(folder)):
            p = os.path.join(folder, name)
            if os.path.isfile(p):
                check(p)
print(f"{checked} files whole, {temporaries} temporaries")
for p in problems:
    print(p)
sys.exit(1 if problems else 0)
