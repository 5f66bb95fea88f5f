"""The default case's output opens in VTK's reader with the documented fields.

Runs cases/default.yaml for a few steps (the quick start runs it in full), then reads
every body's .pvd series and VTU frames with vtkXMLUnstructuredGridReader and checks
the fields docs/output.md documents, the times, and that values are finite.
Run by CTest as: /usr/bin/python3 test_default_case_vtu.py <path-to-mpspd> <source-dir>.
"""
import csv
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from vtu_reader import read_pvd, read_vtu  # noqa: E402

# Fields every body of each kind must carry (docs/output.md).
FLUID_FIELDS = {"velocity": 3, "pressure": 1, "id": 1}
STRUCTURE_FIELDS = {"displacement": 3, "velocity": 3, "damage": 1, "id": 1}
WALL_FIELDS = {"pressure": 1, "id": 1}


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def main():
    mpspd, src = sys.argv[1], sys.argv[2]
    case = os.path.join(src, "cases", "default.yaml")
    with tempfile.TemporaryDirectory() as out:
        cmd = [mpspd, "run", case, "-o", out, "-j", "2", "-q",
               "--set", "time.end=0.004", "--set", "output.interval=0.002"]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            fail(f"{' '.join(cmd)} exited {r.returncode}:\n{r.stdout}\n{r.stderr}")
        summary = json.load(open(os.path.join(out, "summary.json")))
        if summary["status"] != "completed":
            fail(f"summary status {summary['status']}: {summary['message']}")
        bodies = summary["bodies"]
        if not bodies:
            fail("summary.json lists no bodies")
        for name, info in bodies.items():
            series = read_pvd(os.path.join(out, name + ".pvd"))
            if len(series) < 2:
                fail(f"{name}.pvd has {len(series)} frames, expected at least 2 (t = 0 and the end)")
            if abs(series[0][0]) > 1e-12:
                fail(f"{name}.pvd starts at t = {series[0][0]}")
            if name == "fluid":
                want = FLUID_FIELDS
            elif name == "walls":
                want = WALL_FIELDS
            else:
                want = STRUCTURE_FIELDS
            for t, path in series:
                d = read_vtu(path)
                if d["points"].shape[0] != info["particles"] and path == series[-1][1]:
                    fail(f"{path}: {d['points'].shape[0]} points, summary says {info['particles']}")
                if d["time"] is None or abs(d["time"] - t) > 1e-9:
                    fail(f"{path}: TimeValue {d['time']} but the .pvd says {t}")
                if not np.all(np.isfinite(d["points"])):
                    fail(f"{path}: non-finite point coordinates")
                for field, ncomp in want.items():
                    if field not in d["fields"]:
                        fail(f"{path}: no field '{field}' (has {sorted(d['fields'])})")
                    a = d["fields"][field]
                    got = 1 if a.ndim == 1 else a.shape[1]
                    if got != ncomp:
                        fail(f"{path}: field '{field}' has {got} components, expected {ncomp}")
                    if not np.all(np.isfinite(a)):
                        fail(f"{path}: field '{field}' has non-finite values")
            print(f"ok   {name}: {len(series)} frames, {info['particles']} particles, fields {sorted(want)}")
        with open(os.path.join(out, "probes.csv")) as f:
            header = next(csv.reader(f))
        if header[0] != "time":
            fail(f"probes.csv starts with column {header[0]!r}, not 'time'")
        with open(os.path.join(out, "energy.csv")) as f:
            if next(csv.reader(f))[0] != "time":
                fail("energy.csv does not start with 'time'")
    print("default case output reads back in VTK with the documented fields")


if __name__ == "__main__":
    main()
