"""VTU output read back with VTK's reader: every value, the point count, TimeValue and the PVD.

Run by CTest as: /usr/bin/python3 test_vtu_roundtrip.py <path-to-mpspd> <source-dir>.
Drives tests/vtu_sample_writer (built beside mpspd), which writes known fields
(see tests/io/vtu_sample_writer.cpp for the formulas repeated here).
"""
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from vtu_reader import read_pvd, read_vtu  # noqa: E402

N = 1000
TIMES = [0.0, 0.05]


def expected(step):
    k = np.arange(N)
    i = k.astype(np.float64)
    dp, half = 0.0625, 0.03125
    points = np.stack([dp * (k % 10) + half, dp * ((k // 10) % 10) + half, dp * (k // 100) + half], 1)
    fields = {
        "velocity": np.stack([i * 0.5, -i * 0.25, i / 3.0], 1),
        "pressure": 1000.0 + i * 0.125 * (step + 1),
        "type": (k % 4 - 1).astype(np.int32),
        "id": k.astype(np.int32),
    }
    return points, fields


def check(cond, message, failures):
    if not cond:
        failures.append(message)


def main():
    if len(sys.argv) < 2:
        print("usage: test_vtu_roundtrip.py <path-to-mpspd> [source-dir]")
        return 2
    writer = os.path.join(os.path.dirname(os.path.abspath(sys.argv[1])), "tests", "vtu_sample_writer")
    if not os.access(writer, os.X_OK):
        print(f"FAIL: helper program {writer} not found (build target vtu_sample_writer)")
        return 1
    failures = []
    with tempfile.TemporaryDirectory(prefix="mpspd-vtu-") as out:
        subprocess.run([writer, out], check=True)
        series = read_pvd(os.path.join(out, "sample.pvd"))
        check([t for t, _ in series] == TIMES, f"PVD times {[t for t, _ in series]} != {TIMES}", failures)
        for step, (t, path) in enumerate(series):
            d = read_vtu(path)
            name = os.path.basename(path)
            points, fields = expected(step)
            check(d["points"].shape == (N, 3), f"{name}: points shape {d['points'].shape}", failures)
            check(d["time"] == t, f"{name}: TimeValue {d['time']} != {t} in the PVD", failures)
            check(np.array_equal(d["points"], points), f"{name}: point coordinates differ", failures)
            check(sorted(d["fields"]) == sorted(fields),
                  f"{name}: fields {sorted(d['fields'])}, expected {sorted(fields)}", failures)
            for key, want in fields.items():
                got = d["fields"].get(key)
                if got is None:
                    continue
                check(got.shape == want.shape, f"{name}: {key} shape {got.shape} != {want.shape}", failures)
                check(got.dtype == want.dtype, f"{name}: {key} dtype {got.dtype} != {want.dtype}", failures)
                if got.shape == want.shape:
                    bad = np.flatnonzero((got != want).reshape(N, -1).any(1))
                    check(bad.size == 0, f"{name}: {key} differs at {bad.size} particles, first {bad[:5]}",
                          failures)
    if failures:
        print("FAIL: VTU round trip through VTK's reader")
        for f in failures:
            print("  " + f)
        return 1
    print(f"OK: {len(TIMES)} VTU files, {N} points, fields velocity/pressure/type/id and TimeValue read back exactly")
    return 0


if __name__ == "__main__":
    sys.exit(main())
