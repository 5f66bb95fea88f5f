#!/usr/bin/python3
"""Plots every column of an mpspd CSV (probes.csv, energy.csv) against time into a PNG.

usage: /usr/bin/python3 scripts/plot_csv.py RUN/probes.csv [out.png]
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    path = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else path.rsplit(".", 1)[0] + ".png"
    with open(path) as f:
        rows = list(csv.reader(f))
    header, data = rows[0], [[float(v) for v in r] for r in rows[1:] if r]
    if not data:
        sys.exit(f"{path}: no rows yet")
    cols = len(header) - 1
    fig, axes = plt.subplots(cols, 1, figsize=(8, 2.2 * max(cols, 1)), sharex=True, squeeze=False)
    t = [r[0] for r in data]
    for k in range(cols):
        ax = axes[k][0]
        ax.plot(t, [r[k + 1] for r in data])
        ax.set_ylabel(header[k + 1])
        ax.grid(True, alpha=0.3)
    axes[-1][0].set_xlabel("time [s]")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
