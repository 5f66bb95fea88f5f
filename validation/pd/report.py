#!/usr/bin/env python3
"""PD structure validation report: reads the runs of validation/run_pd.sh, writes
plots (PNG) and a Markdown table (pd_table.md) into the run folder.
    /usr/bin/python3 validation/pd/report.py RUN_DIR [--figures DOCS_FIG_DIR]"""
import argparse
import glob
import json
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def csv(path):
    return np.genfromtxt(path, delimiter=",", names=True)


def crossings(t, u, upward):
    out = []
    for i in range(1, len(u)):
        a, b = u[i - 1], u[i]
        if (upward and a < 0 <= b) or (not upward and a > 0 >= b):
            out.append(t[i - 1] + (t[i] - t[i - 1]) * a / (a - b))
    return out


def cantilever(run, rows, figdir):
    d = csv(os.path.join(run, "probes.csv"))
    t, u = d["time"], d["tip_uy"]
    periods = []
    for up in (True, False):
        c = crossings(t, u, up)
        periods += list(np.diff(c))
    period = float(np.mean(periods)) if periods else float("nan")
    amplitude = 0.5 * (u.max() - u.min())
    T_ref, A_ref = 0.27687, 4.4066e-4
    w = 2 * math.pi / T_ref
    plt.figure(figsize=(7, 3.5))
    plt.plot(t, u * 1e3, label="OSB-PD, tip_uy")
    plt.plot(t, A_ref * np.sin(w * t) * 1e3, "k--", label="Euler-Bernoulli")
    plt.xlabel("t (s)"), plt.ylabel("tip displacement (mm)"), plt.legend(), plt.grid(alpha=0.3)
    plt.title("Oscillating cantilever plate, dx = %s" % spacing(run))
    save(figdir, "pd_cantilever.png")
    rows.append(("cantilever: tip period (s)", period, T_ref, abs(period / T_ref - 1), 0.03))
    rows.append(("cantilever: tip amplitude (m)", amplitude, A_ref, abs(amplitude / A_ref - 1), 0.10))


def clamped_beam(run, rows, figdir):
    d = csv(os.path.join(run, "probes.csv"))
    t, u = d["time"], d["mid_uy"]
    tail = u[t >= 0.9 * t[-1]]
    settled = float(-np.mean(tail))
    ref = 2.4113e-5
    plt.figure(figsize=(7, 3.5))
    plt.plot(t, -u * 1e6, label="OSB-PD, mid_uy (damped)")
    plt.axhline(ref * 1e6, color="k", ls="--", label="q b L^4 / (384 E I)")
    plt.xlabel("t (s)"), plt.ylabel("mid-span deflection (um)"), plt.legend(), plt.grid(alpha=0.3)
    plt.title("Clamped-clamped beam, dx = %s" % spacing(run))
    save(figdir, "pd_clamped_beam.png")
    rows.append(("clamped beam: settled deflection (m)", settled, ref, abs(settled / ref - 1), 0.05))


def last_vtu(run, body):
    files = sorted(glob.glob(os.path.join(run, "vtu", body + "_*.vtu")))
    if not files:
        return None
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(files[-1])
    r.Update()
    g = r.GetOutput()
    pts = vtk_to_numpy(g.GetPoints().GetData())
    dmg = vtk_to_numpy(g.GetPointData().GetArray("damage"))
    disp = vtk_to_numpy(g.GetPointData().GetArray("displacement"))
    return pts, dmg, disp, files[-1]


def kalthoff(run, label, rows, figdir):
    data = last_vtu(run, "plate")
    if data is None:
        return
    pts, dmg, disp, name = data
    x0 = pts - disp
    angles = []
    for tip_x, side in ((0.075, -1), (0.125, 1)):
        tip = np.array([tip_x, 0.05])
        rel = x0[:, :2] - tip
        r = np.hypot(rel[:, 0], rel[:, 1])
        # the grown crack: damaged points beyond the notch tip, on the outer side,
        # between 5 and 35 mm from the tip (away from the tip's own damage zone)
        sel = (dmg > 0.4) & (r > 0.005) & (r < 0.035) & (rel[:, 1] < 0) & (side * rel[:, 0] > 0)
        if sel.sum() < 5:
            continue
        ang = np.degrees(np.arctan2(np.abs(rel[sel, 0]), -rel[sel, 1]))
        angles.append(float(np.median(ang)))
    angle = float(np.mean(angles)) if angles else float("nan")
    mid = np.abs(x0[:, 2] - np.median(x0[:, 2])) < 0.6e-3
    plt.figure(figsize=(6, 3.4))
    sc = plt.scatter(x0[mid, 0], x0[mid, 1], c=dmg[mid], s=2, cmap="jet", vmin=0, vmax=0.6)
    plt.colorbar(sc, label="damage")
    plt.gca().set_aspect("equal")
    plt.title("Kalthoff-Winkler, %s, damage at the last output" % label)
    plt.xlabel("x (m)"), plt.ylabel("y (m)")
    save(figdir, "pd_kalthoff_winkler_%s.png" % label.lower().replace("-", ""))
    rows.append(("Kalthoff-Winkler %s: crack angle (deg)" % label, angle, 70.0, None, "65-75"))


def ice(run, rows, figdir):
    d = csv(os.path.join(run, "probes.csv"))
    e = csv(os.path.join(run, "energy.csv"))
    F, s = -d["load_force"], -d["load_disp"]
    peak = float(F.max())
    # Paper eq 33: the loading point's work, sum F_L V_L dt, beside the structure's
    # energy E_T = strain + kinetic + gravitational + fracture (eq 32).
    with open(os.path.join(run, "case.yaml")) as f:
        text = f.read()
    vl = 0.01
    for line in text.splitlines():
        if "velocity: [0, 0, -" in line:
            vl = float(line.split("-")[-1].rstrip("]"))
    t = d["time"]
    EL = np.concatenate([[0], np.cumsum(0.5 * (F[1:] + F[:-1]) * np.diff(t) * vl)])
    total = e["structure_strain"] + e["structure_kinetic"] + e["structure_gravitational"] + e["structure_fracture"]
    bookkeeping = abs(e["structure_imbalance"][-1]) / max(abs(e["structure_external_work"][-1]), 1e-30)
    EL_end = np.interp(e["time"][-1], t, EL)
    paper_balance = abs(EL_end - (total[-1] - e["structure_initial"][-1])) / max(EL_end, 1e-30)
    plt.figure(figsize=(6, 3.5))
    plt.plot(s * 1e3, F, label="OSB-PD, V_L = %g m/s" % vl)
    plt.axhline(1128, color="k", ls="--", label="experiment peak 1128 N")
    plt.xlabel("loading-point displacement (mm)"), plt.ylabel("force (N)"), plt.legend(), plt.grid(alpha=0.3)
    plt.title("Ice beam, three-point bending")
    save(figdir, "pd_ice_force.png")
    plt.figure(figsize=(6, 3.5))
    plt.plot(t, EL, label="E_L (loading point, eq 33)")
    plt.plot(e["time"], e["structure_external_work"], label="work on the body (all contacts)")
    plt.plot(e["time"], total - e["structure_initial"], label="E_T = strain+kin+grav+fracture")
    for k in ("structure_strain", "structure_kinetic", "structure_fracture"):
        plt.plot(e["time"], e[k], lw=0.8, label=k.replace("structure_", ""))
    plt.xlabel("t (s)"), plt.ylabel("energy (J)"), plt.legend(fontsize=7), plt.grid(alpha=0.3)
    save(figdir, "pd_ice_energy.png")
    rows.append(("ice beam: peak force (N)", peak, 1128.0, abs(peak / 1128 - 1), 0.10))
    rows.append(("ice beam: energy balance error, eq 32 with E_L", paper_balance, 0.0, paper_balance, 0.05))
    rows.append(("ice beam: energy bookkeeping error (work on body)", bookkeeping, 0.0, bookkeeping, 0.05))


def spacing(run):
    try:
        with open(os.path.join(run, "case.yaml")) as f:
            for line in f:
                if line.strip().startswith("spacing:"):
                    return line.split(":")[1].strip() + " m"
    except OSError:
        pass
    return "?"


FIGS = []


def save(figdir, name):
    plt.tight_layout()
    for d in figdir:
        plt.savefig(os.path.join(d, name), dpi=110)
    plt.close()
    FIGS.append(name)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run_dir")
    ap.add_argument("--figures", default=None, help="also write the figures here (e.g. docs/figures)")
    a = ap.parse_args()
    figdir = [a.run_dir] + ([a.figures] if a.figures else [])
    for d in figdir:
        os.makedirs(d, exist_ok=True)
    rows = []
    jobs = [("cantilever", lambda r: cantilever(r, rows, figdir)),
            ("clamped_beam", lambda r: clamped_beam(r, rows, figdir)),
            ("kalthoff_winkler", lambda r: kalthoff(r, "OSB", rows, figdir)),
            ("kalthoff_winkler_bb", lambda r: kalthoff(r, "BB", rows, figdir)),
            ("ice_beam", lambda r: ice(r, rows, figdir))]
    for name, job in jobs:
        run = os.path.join(a.run_dir, name)
        if os.path.exists(os.path.join(run, "probes.csv")):
            job(run)
    lines = ["| quantity | PD | reference | error | tolerance | pass |", "|---|---|---|---|---|---|"]
    ok_all = True
    for q, v, ref, err, tol in rows:
        if isinstance(tol, str):
            lo, hi = map(float, tol.split("-"))
            ok = lo <= v <= hi
            errs = "-"
        else:
            ok = err <= tol
            errs = "%.1f %%" % (100 * err)
            tol = "%g %%" % (100 * tol)
        ok_all &= bool(ok)
        lines.append("| %s | %.4g | %.4g | %s | %s | %s |" % (q, v, ref, errs, tol, "yes" if ok else "**no**"))
    table = "\n".join(lines)
    with open(os.path.join(a.run_dir, "pd_table.md"), "w") as f:
        f.write(table + "\n")
    print(table)
    print("figures:", ", ".join(FIGS))
    for name in ("cantilever", "clamped_beam", "kalthoff_winkler", "kalthoff_winkler_bb", "ice_beam"):
        s = os.path.join(a.run_dir, name, "summary.json")
        if os.path.exists(s):
            j = json.load(open(s))
            print("%s: %s" % (name, j.get("message")))
    return 0 if ok_all else 1


if __name__ == "__main__":
    sys.exit(main())
