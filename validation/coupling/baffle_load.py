#!/usr/bin/env python3
"""The fluid load on the dam-break baffle (cases/elastic_baffle.yaml, elastic_baffle_fracture.yaml)
per frame, to compare runs at different fluid spacings:
    /usr/bin/python3 validation/coupling/baffle_load.py RUN_DIR [RUN_DIR ...] [--plane X]

(1) Fx: the x force the coupling put on the free part of the baffle (the `force` field of the PD
frames summed over the particles not held by the clamp; before any contact that is the fluid's
force alone), and M: its moment about the floor's line under the baffle, sum Fx z0 (z0: the
particle's height at the start). M is what bends the root: beam theory puts the stretch
s = M c / (E I) on the fibre c from the mid-plane, so the moment at which the outermost PD layer
reaches s0 is M_s0 = s0 E I / c (printed; I = b h^3 / 12 of the 0.012 m x 0.04 m section).
M_root: the same moment as the clamp's reactions give it, -sum ((z - z_root) Fx - (x - x_c) Fz)
over the clamped particles (x_c: their mean x): the bending moment the root section carries, the
load's moment less the baffle's inertia; smooth where the frames' Fx is one step's noisy force.
(2) The x momentum the water brings to the baffle: the flux sum (m vx^2 + p V) / L over the fluid
particles in a slab of width L = 2 dp around the plane x = X upstream of the wetted face, within
the baffle's height and width (its shadow), m = rho dp^3, V = dp^3. A fixed baffle that stopped
that water would take this force in quasi-steady flow; a bending baffle and the water spilling over
and around it take less, so it is an upper estimate of the load the fluid has to offer.
(3) From energy.csv (every probe interval, so not sampled like the frames): the work the coupling
has done on the baffle (structure_external_work) and its strain energy; the frames' Fx is one
fluid step's force, noisy from step to step, the work is its integral over every step.
Prints per frame t, Fx, M, the flux estimate, the tip displacement (probe tip_ux), the work and the
strain energy, then over the loading (from the first frame with a load to the first damage, or the
whole run): the mean and peak of Fx and M, the impulse of Fx and of the flux estimate, and the
largest work and strain energy."""
import argparse
import os
import sys

import numpy as np
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vtu_tools  # noqa: E402


def load_on_body(x0, force, free, z_root=0.0):
    """(sum of Fx, sum of Fx (z0 - z_root)) over the particles where `free` is true"""
    fx = force[free, 0]
    return float(fx.sum()), float(np.sum(fx * (x0[free, 2] - z_root)))


def root_moment(x, force, held, z_root=0.0):
    """bending moment (N m, about y) the held particles' reactions put on the rest of the body:
    -sum ((z - z_root) Fx - (x - x_c) Fz) over them, x_c their mean x (the weight's reaction, a
    uniform Fz, then adds nothing on a symmetric clamp)"""
    if not np.any(held):
        return 0.0
    xc = float(x[held, 0].mean())
    return float(-np.sum((x[held, 2] - z_root) * force[held, 0] - (x[held, 0] - xc) * force[held, 2]))


def momentum_flux(x, v, p, plane, width, box_min, box_max, rho, dp):
    """x-momentum flux (N) through the plane x = `plane`, estimated from the particles in the slab
    |x - plane| <= width / 2 whose (y, z) lie in [box_min, box_max] (two-element bounds):
    sum (rho dp^3 vx^2 + p dp^3) / width"""
    m = (np.abs(x[:, 0] - plane) <= width / 2) & (x[:, 1] >= box_min[0]) & (x[:, 1] <= box_max[0]) \
        & (x[:, 2] >= box_min[1]) & (x[:, 2] <= box_max[1])
    vx, pm = v[m, 0], p[m]
    return float(np.sum(rho * dp**3 * vx**2 + pm * dp**3) / width)


def moment_at_s0(s0, E, b, h, c):
    """root moment (N m) at which the fibre c from the mid-plane of a b x h section reaches s0"""
    return s0 * E * (b * h**3 / 12) / c


def analyse(run, plane):
    case = yaml.safe_load(open(os.path.join(run, "case.yaml")))
    dp = float(case["fluid"]["spacing"])
    rho = float(case["fluid"]["density"])
    st = next(s for s in case["structures"] if s.get("name") == "baffle")
    box = st["shape"]["box"]
    bmin, bmax = np.array(box["min"], float), np.array(box["max"], float)
    z_root = 0.0  # the floor; the clamp holds the part below it
    pr = np.genfromtxt(os.path.join(run, "probes.csv"), delimiter=",", names=True)
    en = np.genfromtxt(os.path.join(run, "energy.csv"), delimiter=",", names=True)
    times = vtu_tools.frame_time(run, "baffle")
    rows = []
    for fb, ff in zip(vtu_tools.frames(run, "baffle"), vtu_tools.frames(run, "fluid")):
        t = times.get(os.path.basename(fb), np.nan)
        xb, b = vtu_tools.read(fb)
        x0 = xb - b["displacement"]
        free = (b["bc"] == 0) if "bc" in b else (x0[:, 2] > z_root)
        fx, mom = load_on_body(x0, b["force"], free, z_root)
        mroot = root_moment(xb, b["force"], ~free, z_root)
        xf, f = vtu_tools.read(ff)
        est = momentum_flux(xf, f["velocity"], f["pressure"], plane, 2 * dp,
                            (bmin[1], z_root), (bmax[1], bmax[2]), rho, dp) if len(xf) else 0.0
        tip = float(np.interp(t, pr["time"], pr["tip_ux"]))
        work = float(np.interp(t, en["time"], en["structure_external_work"]))
        strain = float(np.interp(t, en["time"], en["structure_strain"]))
        rows.append((t, fx, mom, est, tip, work, strain, mroot))
    rows = np.array(rows)
    dmg = pr["baffle_damage"]
    t_dmg = float(pr["time"][np.argmax(dmg > 0)]) if np.any(dmg > 0) else float("inf")
    mat = st["material"]
    h, b_w = bmax[0] - bmin[0], bmax[1] - bmin[1]
    dx = float(st["spacing"])
    c = h / 2 - dx / 2  # the outermost PD layer's centre (8 layers at dx 1.5 mm: 5.25 mm)
    s0 = float(mat.get("critical_stretch", np.nan))
    return dict(dp=dp, dx=dx, rows=rows, t_dmg=t_dmg, m_s0=moment_at_s0(s0, float(mat["youngs_modulus"]), b_w, h, c),
                s0=s0, c=c, energy=en, tip_peak=(float(pr["tip_ux"].max()), float(pr["time"][np.argmax(pr["tip_ux"])])))


def main():
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--plane", type=float, default=0.27, help="x of the flux plane (m), upstream of the face x = 0.286 m")
    a = ap.parse_args()
    for run in a.runs:
        r = analyse(run, a.plane)
        rows = r["rows"]
        print("== %s: dp = %g m, dx = %g m; first damage at t = %.4f s; tip_ux peak %.4f m at %.4f s; "
              "beam M at s0 = %g on the fibre %.2f mm out: %.4f N m"
              % (run, r["dp"], r["dx"], r["t_dmg"], r["tip_peak"][0], r["tip_peak"][1], r["s0"], 1e3 * r["c"], r["m_s0"]))
        print("t (s)   Fx (N)   M (N m)   M_root (N m)   flux estimate (N)   tip_ux (mm)   work (mJ)   strain energy (mJ)")
        for t, fx, mom, est, tip, work, strain, mroot in rows:
            print("%.3f  %7.3f  %8.4f  %8.4f  %7.3f  %7.2f  %7.3f  %7.3f"
                  % (t, fx, mom, mroot, est, 1e3 * tip, 1e3 * work, 1e3 * strain))
        end = min(r["t_dmg"], rows[-1, 0])
        loaded = np.abs(rows[:, 1]) > 1e-6
        start = rows[np.argmax(loaded), 0] if np.any(loaded) else 0.0
        m = (rows[:, 0] >= start) & (rows[:, 0] <= end)
        en = r["energy"]
        e = en["time"] <= end + 1e-9
        print("loading %.3f-%.3f s (%d frames): Fx mean %.3f N, peak %.3f N at %.3f s; M mean %.4f N m, peak %.4f N m "
              "at %.3f s; M_root peak %.4f N m at %.3f s (%.2f M_s0); impulse of Fx %.4f N s, of the flux estimate "
              "%.4f N s; work at %.4f s %.3f mJ, largest strain energy %.3f mJ"
              % (start, end, m.sum(), rows[m, 1].mean(), rows[m, 1].max(), rows[m, 0][np.argmax(rows[m, 1])],
                 rows[m, 2].mean(), rows[m, 2].max(), rows[m, 0][np.argmax(rows[m, 2])],
                 rows[m, 7].max(), rows[m, 0][np.argmax(rows[m, 7])], rows[m, 7].max() / r["m_s0"],
                 np.trapz(rows[m, 1], rows[m, 0]), np.trapz(rows[m, 3], rows[m, 0]), end,
                 1e3 * np.interp(end, en["time"], en["structure_external_work"]), 1e3 * en["structure_strain"][e].max()))
        print("work (mJ) at t = " + ", ".join("%.2f s: %.2f" % (tt, 1e3 * np.interp(tt, en["time"], en["structure_external_work"]))
                                            for tt in (0.15, 0.16, 0.17, 0.18, 0.19, 0.2) if tt <= en["time"][-1]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
