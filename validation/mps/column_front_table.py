#!/usr/bin/env python3
"""Surge front of a column-collapse run against the three experiments it can be compared with:
Martin and Moyce (1952) series 1 and 2 (shared/data/reference/) and Koshizuka and Oka (1996)
(validation/data/, the experiment of the case's own geometry). Prints, per experimental point
with t sqrt(2g/a) <= T_MAX, the run's front (probe `front`, interpolated in time) and its error.
Reads only; report.py makes the section's table and plot from the Martin-Moyce series.

    column_front_table.py RUN_DIR [A=0.146] [T_MAX=3.0]
"""
import os
import sys

import numpy as np

run = sys.argv[1]
a = float(sys.argv[2]) if len(sys.argv) > 2 else 0.146
t_max = float(sys.argv[3]) if len(sys.argv) > 3 else 3.0
root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
ref = os.path.join(root, "..", "shared", "data", "reference")
if not os.path.isdir(ref):
    ref = "/work/shared/data/reference"
g = 9.81
d = np.genfromtxt(os.path.join(run, "probes.csv"), delimiter=",", names=True)
T, Z = d["time"] * np.sqrt(2 * g / a), d["front"] / a
sets = [("Martin & Moyce 1", os.path.join(ref, "martin_moyce1952_front_1.csv")),
        ("Martin & Moyce 2", os.path.join(ref, "martin_moyce1952_front_2.csv")),
        ("Koshizuka & Oka", os.path.join(root, "validation", "data", "koshizuka_oka1996_front_exp.csv"))]
print("| experiment | t sqrt(2g/a) | z/a experiment | z/a run | error |")
print("|---|---|---|---|---|")
for name, path in sets:
    rows = [r.strip().split(",") for r in open(path) if r.strip() and not r.startswith("#")][1:]  # after the header
    for t, z in ((float(r[0]), float(r[1])) for r in rows):
        if t <= t_max and t <= T[-1]:
            zs = float(np.interp(t, T, Z))
            print(f"| {name} | {t:.3f} | {z:.3f} | {zs:.3f} | {100 * (zs - z) / z:+.1f} % |")
