#!/usr/bin/env python3
"""MPS fluid validation report: reads the runs of validation/run_mps.sh, writes the
plots docs/figures/mps_*.png and rewrites the "MPS fluid" section of docs/validation.md.

    report.py OUT_DIR ROOT
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

OUT, ROOT = sys.argv[1], sys.argv[2]
REF = os.path.join(ROOT, "..", "shared", "data", "reference")
if not os.path.isdir(REF):
    REF = "/work/shared/data/reference"
FIG = os.path.join(ROOT, "docs", "figures")
os.makedirs(FIG, exist_ok=True)
G, RHO = 9.81, 1000.0


def read_csv(path):
    rows = [r for r in open(path) if not r.startswith("#")]
    head = rows[0].strip().split(",")
    data = np.array([[float(v) if v not in ("", "nan") else np.nan for v in r.strip().split(",")]
                     for r in rows[1:] if r.strip()])
    return {h: data[:, k] for k, h in enumerate(head)}


def smooth(t, v, width=0.01):
    """Centred moving average over `width` seconds (uniform sampling assumed)."""
    dt = float(np.median(np.diff(t)))
    k = max(1, int(round(width / dt)))
    return np.convolve(np.nan_to_num(v), np.ones(k) / k, mode="same")


def summary(name):
    p = os.path.join(OUT, name, "summary.json")
    return json.load(open(p)) if os.path.exists(p) else None


def have(name):
    return os.path.exists(os.path.join(OUT, name, "probes.csv"))


lines = []  # markdown of the section
cmd = "validation/run_mps.sh"

# ---------------------------------------------------------------- hydrostatic
if have("hydrostatic"):
    pr = read_csv(os.path.join(OUT, "hydrostatic", "probes.csv"))
    s = summary("hydrostatic")
    t, p = pr["time"], pr["p_bottom"]
    h, z = 0.3, 0.02
    expect = RHO * G * (h - z)
    settled = t >= 0.5 * t[-1]
    mean = float(np.mean(p[settled]))
    err = (mean - expect) / expect
    pm = float(np.mean(pr["p_mid"][settled]))
    expect_mid = RHO * G * (h - 0.15)
    removed = s["counters"].get("mps.removed_particles", 0) if s else float("nan")
    plt.figure(figsize=(6, 3.5))
    plt.plot(t, p, label="p_bottom (z = 0.02 m)")
    plt.plot(t, pr["p_mid"], label="p_mid (z = 0.15 m)")
    plt.axhline(expect, color="k", ls="--", label=r"$\rho g (h - z)$")
    plt.axhline(expect_mid, color="k", ls=":")
    plt.axvspan(t[settled][0], t[-1], color="0.9", label="averaged")
    plt.xlabel("t (s)"), plt.ylabel("p (Pa)"), plt.legend(fontsize=8), plt.tight_layout()
    plt.savefig(os.path.join(FIG, "mps_hydrostatic.png"), dpi=110)
    plt.close()
    lines += [
        "### Still water in a tank (`cases/hydrostatic_tank.yaml`, dp 0.01 m)",
        "",
        "| quantity | MPS | expected | error | criterion |",
        "|---|---|---|---|---|",
        f"| p_bottom, mean over t >= {t[settled][0]:.2f} s | {mean:.0f} Pa | {expect:.0f} Pa | {100 * err:+.1f} % | 3 % |",
        f"| p_mid (z = 0.15 m), same average | {pm:.0f} Pa | {expect_mid:.0f} Pa | {100 * (pm - expect_mid) / expect_mid:+.1f} % | - |",
        f"| particles removed | {removed:.0f} | 0 | | 0 |",
        "",
        "![hydrostatic](figures/mps_hydrostatic.png)",
        "",
    ]
    if s:
        lines += [f"{s['steps']} steps, {s['wall_time_s']:.0f} s wall time on {s['threads']} threads.", ""]

# ---------------------------------------------------------------- column
if have("column"):
    pr = read_csv(os.path.join(OUT, "column", "probes.csv"))
    s = summary("column")
    a = 0.146
    ts = pr["time"] * math.sqrt(2 * G / a)
    zs = pr["front"] / a
    plt.figure(figsize=(6, 4))
    plt.plot(ts, zs, label="MPS")
    worst = 0.0
    rows = []
    for k in (1, 2):
        ref = read_csv(os.path.join(REF, f"martin_moyce1952_front_{k}.csv"))
        plt.plot(ref["t_nondim"], ref["z_nondim"], "o", label=f"Martin & Moyce set {k}")
        for tr, zr in zip(ref["t_nondim"], ref["z_nondim"]):
            if tr <= 3.0 and tr <= ts[-1]:
                zm = float(np.interp(tr, ts, zs))
                e = (zm - zr) / zr
                rows.append((k, tr, zr, zm, e))
                worst = max(worst, abs(e))
    plt.xlim(0, max(3.5, min(ts[-1], 6))), plt.ylim(0.8, 5)
    plt.xlabel(r"$t\sqrt{2g/a}$"), plt.ylabel("front / a"), plt.legend(), plt.tight_layout()
    plt.savefig(os.path.join(FIG, "mps_column_front.png"), dpi=110)
    plt.close()
    dp = s["bodies"]["fluid"]["spacing"] if s else float("nan")
    lines += [
        f"### Column collapse (`cases/dam_break_column.yaml`, dp {dp} m)",
        "",
        "Front position (the leading particle's outer face, from the wall behind the column) against the two",
        "Martin & Moyce (1952) series, at their points with t sqrt(2g/a) <= 3.",
        "",
        "| set | t sqrt(2g/a) | experiment z/a | MPS z/a | error |",
        "|---|---|---|---|---|",
    ]
    lines += [f"| {k} | {tr:.2f} | {zr:.3f} | {zm:.3f} | {100 * e:+.1f} % |" for k, tr, zr, zm, e in rows]
    if abs(dp - 0.004) > 1e-12:
        lines += ["", f"Run at dp {dp} m (`COLUMN_DP={dp} validation/run_mps.sh`), not the case's 0.004 m: the 0.004 m run "
                  "(40k fluid particles) did not fit the time available on the shared machine."]
    lines += ["", f"Largest error {100 * worst:.1f} % (criterion 10 %).", "",
              "![column](figures/mps_column_front.png)", ""]
    if s:
        lines += [f"{s['steps']} steps, {s['wall_time_s']:.0f} s wall time on {s['threads']} threads.", ""]

# ---------------------------------------------------------------- SPHERIC-2
exp = read_csv(os.path.join(REF, "a_kleefsman_spheric2_full.csv"))
runs = [n for n in ("spheric2_dp0.05", "spheric2_dp0.025") if have(n)]
if runs:
    sims = {n: read_csv(os.path.join(OUT, n, "probes.csv")) for n in runs}
    tmax = min(2.0, max(sims[n]["time"][-1] for n in runs))
    fig, ax = plt.subplots(figsize=(7, 3.5))
    m = exp["t"] <= tmax
    ax.plot(exp["t"][m], exp["P1"][m], "k", lw=0.8, label="experiment")
    for n in runs:
        ax.plot(sims[n]["time"], sims[n]["P1"], label=f"MPS dp {n.split('dp')[1]}")
    ax.set_xlim(0, tmax), ax.set_xlabel("t (s)"), ax.set_ylabel("P1 (Pa)"), ax.legend()
    fig.tight_layout(), fig.savefig(os.path.join(FIG, "mps_spheric2_P1.png"), dpi=110), plt.close(fig)
    fig, axs = plt.subplots(2, 2, figsize=(9, 5.5), sharex=True)
    for k, ax in enumerate(axs.flat):
        g = f"H{k + 1}"
        ax.plot(exp["t"][m], exp[g][m], "k", lw=0.8, label="experiment")
        for n in runs:
            ax.plot(sims[n]["time"], sims[n][g], label=f"MPS dp {n.split('dp')[1]}")
        ax.set_title(g), ax.set_xlim(0, tmax)
    axs[0, 0].legend(fontsize=8)
    for ax in axs[1]:
        ax.set_xlabel("t (s)")
    fig.tight_layout(), fig.savefig(os.path.join(FIG, "mps_spheric2_H.png"), dpi=110), plt.close(fig)

    # P1: first impact peak (t < 1 s) and its time.
    me = exp["t"] < 1.0
    ie = int(np.nanargmax(np.where(me, exp["P1"], -np.inf)))
    lines += [
        "### SPHERIC test 2, dam break on a box (`cases/dam_break_obstacle.yaml`, Table 1: dt 5e-4 s)",
        "",
        "P1: first impact peak (t < 1 s). H1-H4: mean absolute difference to the experiment over",
        f"0 <= t <= {tmax:.2f} s, and the arrival time (first t with H > 0.02 m).",
        "",
        "| quantity | experiment | " + " | ".join(f"MPS dp {n.split('dp')[1]}" for n in runs) + " |",
        "|---|---|" + "---|" * len(runs),
    ]
    row = f"| P1 peak (Pa) | {exp['P1'][ie]:.0f} |"
    row_t = f"| P1 peak time (s) | {exp['t'][ie]:.3f} |"
    for n in runs:
        sm = sims[n]
        ms = sm["time"] < 1.0
        i = int(np.nanargmax(np.where(ms, sm["P1"], -np.inf)))
        row += f" {sm['P1'][i]:.0f} ({100 * (sm['P1'][i] - exp['P1'][ie]) / exp['P1'][ie]:+.0f} %) |"
        row_t += f" {sm['time'][i]:.3f} ({sm['time'][i] - exp['t'][ie]:+.3f}) |"
    # The same after a 10 ms moving average (a pressure sensor of finite size and bandwidth
    # does not see single-particle spikes).
    pe_s = smooth(exp["t"], exp["P1"])
    je = int(np.nanargmax(np.where(me, pe_s, -np.inf)))
    row_f = f"| P1 peak, 10 ms average (Pa) | {pe_s[je]:.0f} |"
    row_ft = f"| P1 peak time, 10 ms average (s) | {exp['t'][je]:.3f} |"
    for n in runs:
        sm = sims[n]
        ms = sm["time"] < 1.0
        ps = smooth(sm["time"], sm["P1"])
        i = int(np.nanargmax(np.where(ms, ps, -np.inf)))
        row_f += f" {ps[i]:.0f} ({100 * (ps[i] - pe_s[je]) / pe_s[je]:+.0f} %) |"
        row_ft += f" {sm['time'][i]:.3f} ({sm['time'][i] - exp['t'][je]:+.3f}) |"
    lines += [row, row_t, row_f, row_ft]
    for k in range(1, 5):
        g = f"H{k}"
        arr_e = exp["t"][np.argmax(exp[g] > 0.02)] if k != 4 else float("nan")
        r1 = f"| {g} mean abs. difference (m) | - |"
        r2 = f"| {g} arrival (s) | {arr_e:.3f} |" if k != 4 else None
        for n in runs:
            sm = sims[n]
            mm = sm["time"] <= tmax
            he = np.interp(sm["time"][mm], exp["t"], exp[g])
            r1 += f" {np.nanmean(np.abs(sm[g][mm] - he)):.3f} |"
            if r2:
                arr = sm["time"][np.argmax(sm[g] > 0.02)] if np.any(sm[g] > 0.02) else float("nan")
                r2 += f" {arr:.3f} |"
        lines.append(r1)
        if r2:
            lines.append(r2)
    lines += ["", "![P1](figures/mps_spheric2_P1.png)", "", "![H](figures/mps_spheric2_H.png)", ""]
    for n in runs:
        s = summary(n)
        if s:
            lines.append(f"{n}: {s['bodies']['fluid']['particles']} fluid particles, {s['steps']} steps, "
                         f"{s['wall_time_s']:.0f} s wall time on {s['threads']} threads, "
                         f"{s['counters'].get('mps.ppe_iterations', 0) / max(1, s['steps']):.1f} PPE iterations a step.")
    lines.append("")

# ---------------------------------------------------------------- write the section
doc = os.path.join(ROOT, "docs", "validation.md")
text = open(doc).read()
head = "## MPS fluid\n"
start = text.index(head) + len(head)
nxt = text.find("\n## ", start)
end = len(text) if nxt < 0 else nxt + 1
body = ("\nReproduce: `" + cmd + " [BUILD_DIR] [OUT_DIR]` (plots and this section are rewritten by\n"
        "`validation/mps/report.py`). Method and choices: [mps.md](mps.md).\n\n" + "\n".join(lines) + "\n")
open(doc, "w").write(text[:start] + body + text[end:])
print("\n".join(lines))
