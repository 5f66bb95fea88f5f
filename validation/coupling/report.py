#!/usr/bin/env python3
"""Coupled MPS-PD validation report: reads the runs of validation/run_coupling.sh, writes
plots into docs/img/ and the table of the "Coupling" section of docs/validation.md.
    /usr/bin/python3 validation/coupling/report.py RUN_DIR [ROOT] [--fresh]
Runs that are missing give no row; runs that stopped are reported as far as they went (their
status is in the notes). The table is merged into the one in docs/validation.md: rows (and
their notes) this report produces again are replaced, all others (runs kept elsewhere,
hand-written notes) stay; --fresh writes the table from RUN_DIR's runs alone."""
import glob
import json
import math
import os
import re
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bond_stretch  # noqa: E402
import crack_length  # noqa: E402
import detachment  # noqa: E402
import vtu_tools  # noqa: E402


def csv(path):
    return np.genfromtxt(path, delimiter=",", names=True)


def ref_csv(path):
    return np.loadtxt(path, delimiter=",", comments="#")


def summary(run):
    try:
        with open(os.path.join(run, "summary.json")) as f:
            return json.load(f)
    except OSError:
        return None


def case_of(run):
    """The case as run (after --set), read from case.yaml with a tiny YAML subset parser
    is not needed: summary.json + probes suffice; the spacing comes from summary.json."""
    return summary(run)


def status(run):
    s = summary(run)
    if s is None:
        return "no summary"
    return s.get("status", "?")


def run_note(run):
    """optional free text about a run (e.g. which build made it): RUN/note.txt; then the record
    validation/common.sh writes beside the run (RUN.run: command, start and end, load)"""
    out = ""
    try:
        out += "; " + open(os.path.join(run, "note.txt")).read().strip()
    except OSError:
        pass
    try:
        out += "; " + "; ".join(l.strip() for l in open(run.rstrip("/") + ".run") if l.strip())
    except OSError:
        pass
    return out


def wall(run):
    s = summary(run)
    return float(s["wall_time_s"]) if s else float("nan")


# ----------------------------------------------------------------------------- hydrostatic plate
HP = dict(L=0.4, h=0.04, H=0.6, rho_w=1000.0, rho_s=2700.0, E=67.5e9, nu=0.34, g=9.81)


def hp_analytic():
    q = HP["rho_w"] * HP["g"] * HP["H"] + HP["rho_s"] * HP["g"] * HP["h"]
    D = HP["E"] * HP["h"] ** 3 / (12 * (1 - HP["nu"] ** 2))
    return q * HP["L"] ** 4 / (384 * D)


def hp_timoshenko():
    """Kirchhoff plus the shear deflection of a clamped-clamped strip, q L^2 / (8 k G h), k = 5/6"""
    q = HP["rho_w"] * HP["g"] * HP["H"] + HP["rho_s"] * HP["g"] * HP["h"]
    G = HP["E"] / (2 * (1 + HP["nu"]))
    return hp_analytic() + q * HP["L"] ** 2 / (8 * 5.0 / 6.0 * G * HP["h"])


def hp_water_force():
    """rho g H L W: the water's weight on the 0.4 x 0.04 m span"""
    return HP["rho_w"] * HP["g"] * HP["H"] * HP["L"] * 0.04


def settled_mean(run, column, frac=0.5):
    d = csv(os.path.join(run, "probes.csv"))
    t, u = np.atleast_1d(d["time"]), np.atleast_1d(d[column])
    m = t >= frac * t[-1]
    return float(np.mean(u[m])), float(frac * t[-1]), float(t[-1])


def hydrostatic(out, rows, figdir):
    ref, timo, fw = hp_analytic(), hp_timoshenko(), hp_water_force()
    # the PD plate alone under the exact load (cases/hydrostatic_plate_dry.yaml), per PD spacing
    dry = {}
    for name, dx in (("hp_dry20", "0.02"), ("hp_dry20_15", "0.01333"), ("hp_dry10", "0.01"),
                     ("hp_dry125", "8e-3"), ("hp_dry15", "6.667e-3")):
        run = os.path.join(out, name)
        if not os.path.exists(os.path.join(run, "probes.csv")):
            continue
        w, _, t1 = settled_mean(run, "mid_uy", 0.8)
        dry[dx] = -w
        rows.append(dict(
            case="hydrostatic plate, PD alone", what="deflection under the exact load (m), dx = %s" % dx,
            value="%.3g" % -w, ref="%.3g (Kirchhoff) / %.3g (Timoshenko)" % (ref, timo),
            err="%+.1f %% / %+.1f %%" % (100 * (-w / ref - 1), 100 * (-w / timo - 1)), tol="-", ok="-",
            note="cases/hydrostatic_plate_dry.yaml (traction rho g H on the top layer + own weight, critically "
                 "damped), mean over the last 20 %% of %.3g s; %s" % (t1, status(run)) + run_note(run)))
    runs = [("hp20_ptop", "dp = 0.02 m, PtoP, dp/dx = 1", "0.02"), ("hp20_kfbi", "dp = 0.02 m, KFBI, dp/dx = 1", "0.02"),
            ("hp20_kfbi15", "dp = 0.02 m, KFBI, dp/dx = 1.5", "0.01333"),
            ("hp_ptop", "PtoP, dp/dx = 1", "0.01"), ("hp_kfbi", "KFBI, dp/dx = 1", "0.01"),
            ("hp_kfbi125", "KFBI, dp/dx = 1.25", "8e-3"), ("hp_kfbi15", "KFBI, dp/dx = 1.5", "6.667e-3")]
    if not any(os.path.exists(os.path.join(out, name, "probes.csv")) for name, _, _ in runs):
        return  # no coupled run here: leave the plots in docs/img as they are
    fig1, ax1 = plt.subplots(figsize=(7, 3.5))
    fig2, ax2 = plt.subplots(figsize=(7, 3.5))
    for name, label, dx in runs:
        run = os.path.join(out, name)
        if not os.path.exists(os.path.join(run, "probes.csv")):
            continue
        d = csv(os.path.join(run, "probes.csv"))
        t, u = np.atleast_1d(d["time"]), np.atleast_1d(d["mid_uy"])
        if len(t) < 3:
            continue
        # settled: the mean over the second half of the run (the plate follows the pressure,
        # period ~0.7 ms; the mean removes the fluid's pressure oscillation)
        m = t >= 0.5 * t[-1]
        settled = float(-np.mean(u[m]))
        force = float(-np.mean(np.atleast_1d(d["span_force_z"])[m])) if "span_force_z" in d.dtype.names else float("nan")
        ax1.plot(t, -u * 1e6, lw=0.8, label=label)
        e = csv(os.path.join(run, "energy.csv"))
        ET = (e["fluid_kinetic"] + e["fluid_potential"] + e["structure_kinetic"] + e["structure_strain"]
              + e["structure_gravitational"])
        drift = (ET - ET[0]) / ET[0]
        ax2.plot(e["time"], drift, lw=0.8, label=label)
        s = summary(run)
        window = "mean over t = %.2g-%.2g s" % (0.5 * t[-1], t[-1])
        rows.append(dict(
            case="hydrostatic plate", what="settled mid-span deflection (m), %s" % label,
            value="%.3g" % settled, ref="%.3g (q L^4 / 384 D)" % ref,
            err="%+.1f %%" % (100 * (settled / ref - 1)), tol="10 %",
            ok="yes" if abs(settled / ref - 1) <= 0.10 else "no",
            note="%s; energy drift (E_T - E_T0)/E_T0 at the end %.2e; %s, %.0f s wall"
                 % (window, drift[-1], s.get("status") if s else "?", wall(run)) + run_note(run)))
        rows.append(dict(
            case="hydrostatic plate", what="fluid force on the span / rho g H L W, %s" % label,
            value="%.3f" % (force / fw), ref="1 (%.1f N)" % fw, err="%+.1f %%" % (100 * (force / fw - 1)),
            tol="-", ok="-", note="%s of probe span_force_z (%.1f N)" % (window, force)))
        if dx in dry:
            # the plate is linear and follows the load quasi-statically: coupled / dry deflection
            # compares with the ratio of the loads (fluid force + own weight)
            weight = HP["rho_s"] * HP["g"] * HP["h"] * HP["L"] * 0.04
            expect = dry[dx] * (force + weight) / (fw + weight)
            rows.append(dict(
                case="hydrostatic plate", what="deflection / (PD alone x load ratio), %s" % label,
                value="%.3f" % (settled / expect), ref="1", err="%+.1f %%" % (100 * (settled / expect - 1)),
                tol="-", ok="-",
                note="coupling check: the deflection the PD plate alone gives under the force the fluid applied "
                     "(%.3g m)" % expect))
    ax1.axhline(ref * 1e6, color="k", ls="--", label="plate theory 1.14e-6 m")
    ax1.axhline(timo * 1e6, color="k", ls="-.", lw=0.8, label="with shear (Timoshenko) %.3g m" % timo)
    if "0.01" in dry:
        ax1.axhline(dry["0.01"] * 1e6, color="tab:red", ls=":", lw=1.0, label="PD plate alone, dx = 0.01")
    ax1.axhline(1.1 * ref * 1e6, color="grey", ls=":", lw=0.8)
    ax1.axhline(0.9 * ref * 1e6, color="grey", ls=":", lw=0.8, label="+-10 %")
    ax1.set_xlabel("t (s)"), ax1.set_ylabel("mid-span deflection (um)"), ax1.legend(fontsize=7), ax1.grid(alpha=0.3)
    ax1.set_title("Hydrostatic water column on a clamped plate")
    save(fig1, figdir, "coupling_hydrostatic_plate.png")
    ax2.set_xlabel("t (s)"), ax2.set_ylabel("(E_T - E_T0) / E_T0"), ax2.legend(fontsize=7), ax2.grid(alpha=0.3)
    ax2.set_title("Hydrostatic plate: energy of the coupled system (eqs 37-39)")
    save(fig2, figdir, "coupling_hydrostatic_energy.png")


# ----------------------------------------------------------------------------- elastic gate
# the runs of validation/run_coupling.sh's gate study: (run, label, panel); panel 0 compares the
# transfers and dp/dx at r_ei = 2 dp, panel 1 r_ei at dp/dx = 1; plain LPS unless the label says
# otherwise
GATE_RUNS = [("gate_ptop", "PtoP, dp/dx = 1", 0), ("gate_kfbi1", "KFBI, dp/dx = 1, r_ei = 2 dp", 0),
             ("gate_ptop_dt2", "PtoP, dp/dx = 1, fluid step 1.25e-4 s", 0),
             ("gate_kfbi1_dt2", "KFBI, dp/dx = 1, r_ei = 2 dp, fluid step 1.25e-4 s", 1),
             ("gate_kfbi15", "KFBI, dp/dx = 1.5, r_ei = 2 dp", 0),
             ("gate", "KFBI, dp/dx = 2, r_ei = 2 dp, OSB surface correction on", 0),
             ("gate_ptop_sc", "PtoP, dp/dx = 1, OSB surface correction on", 0),
             ("gate_kfbi1_r15", "KFBI, dp/dx = 1, r_ei = 1.5 dp", 1),
             ("gate_kfbi1", "KFBI, dp/dx = 1, r_ei = 2 dp", 1),
             ("gate_kfbi1_r3", "KFBI, dp/dx = 1, r_ei = 3 dp", 1),
             ("gate_ptop_kv", "PtoP, dp/dx = 1, Kelvin-Voigt 1e-5 s", 0),
             ("gate_kfbi1_kv", "KFBI, dp/dx = 1, r_ei = 2 dp, Kelvin-Voigt 1e-5 s", 0),
             ("gate_kfbi1_r15_kv", "KFBI, dp/dx = 1, r_ei = 1.5 dp, Kelvin-Voigt 1e-5 s", 1),
             ("gate_kfbi1_r3_kv", "KFBI, dp/dx = 1, r_ei = 3 dp, Kelvin-Voigt 1e-5 s", 1),
             ("gate_ptop_dt2_kv", "PtoP, dp/dx = 1, fluid step 1.25e-4 s, Kelvin-Voigt 1e-5 s", 1),
             ("gate_ptop_kv_fd", "PtoP, dp/dx = 1, Kelvin-Voigt 1e-5 s, wall divergence over fluid pairs", 0)]
GATE_COLOURS = dict(gate_ptop="tab:red", gate_ptop_sc="tab:red", gate_ptop_dt2="tab:brown", gate_kfbi1="tab:blue",
                    gate_kfbi1_dt2="tab:olive", gate_kfbi15="tab:cyan", gate="tab:purple", gate_kfbi1_r15="tab:green",
                    gate_kfbi1_r3="tab:orange", gate_ptop_kv="black", gate_kfbi1_kv="tab:gray",
                    gate_ptop_dt2_kv="tab:pink", gate_kfbi1_r15_kv="tab:green", gate_kfbi1_r3_kv="tab:orange",
                    gate_ptop_kv_fd="tab:olive")
GATE_COMMON = 0.12  # s: the RMS window that all gate runs of the study cover
GATE_V = 2 * math.sqrt(2 * 9.81 * 0.14)  # twice the free-fall speed from the 0.14 m column: 3.3 m/s


def peak_of(t, u):
    k = int(np.argmax(u))
    return float(u[k]), float(t[k])


def rms_against(t, u, tr, ur):
    """RMS of (run - reference) at the reference's times inside the run's range, and that range"""
    m = (tr >= t[0]) & (tr <= t[-1])
    if m.sum() < 2:
        return float("nan"), float("nan"), float("nan")
    return float(np.sqrt(np.mean((np.interp(tr[m], t, u) - ur[m]) ** 2))), float(tr[m].min()), float(tr[m].max())


def gate_noise(run):
    """[(t, rms |v - local mean|, rms |v|)] over the gate's free PD particles in each frame: the
    particle-scale part of the velocity (local mean: the particles within 2.5 spacings in the
    reference configuration), which a bending gate does not have"""
    out = []
    times = vtu_tools.frame_time(run, "gate")
    for f in vtu_tools.frames(run, "gate"):
        x, fl = vtu_tools.read(f)
        if "velocity" not in fl or "displacement" not in fl:
            continue
        v, X = fl["velocity"], x - fl["displacement"]
        free = fl["bc"] == 0 if "bc" in fl else np.ones(len(x), bool)
        sp = np.sort(np.linalg.norm(X[1:] - X[0], axis=1))[0]  # the lattice spacing
        near = (np.linalg.norm(X[:, None, :] - X[None, :, :], axis=2) < 2.5 * sp).astype(float)
        dev = np.linalg.norm(v - near @ v / near.sum(axis=1)[:, None], axis=1)[free]
        out.append((times.get(os.path.basename(f), float("nan")), float(np.sqrt(np.mean(dev ** 2))),
                    float(np.sqrt(np.mean(np.sum(v[free] ** 2, axis=1))))))
    return out


def gate(out, root, rows, figdir):
    """tip x (opening, -tip_ux) and tip y (lift, tip_uy) of each gate run against Antoci's
    experiment: peak (value, time; the experiment's peak counts only where the run reaches
    its time) and RMS error at the experiment's times the run covers; and each run against
    the PtoP run (RMS difference over the time both cover)"""
    present = [(n, l, p) for n, l, p in GATE_RUNS if os.path.exists(os.path.join(out, n, "probes.csv"))]
    if not present:
        return
    refdir = os.path.join(os.path.dirname(root), "shared", "data", "reference")
    refs = {c: sorted(glob.glob(os.path.join(refdir, "f_gate_tip_%s_*.csv" % c))) for c in "xy"}
    curves = {}
    for name, label, _ in present:
        if name in curves:
            continue
        run = os.path.join(out, name)
        d = csv(os.path.join(run, "probes.csv"))
        t = np.atleast_1d(d["time"])
        curves[name] = (t, dict(x=-np.atleast_1d(d["tip_ux"]), y=np.atleast_1d(d["tip_uy"])))
        frames = vtu_tools.frames(run, "fluid")
        t_ok, vbad = fluid_stable_until(run, vlim=GATE_V) if frames else (t[-1], float("nan"))
        s = summary(run)
        cpu = sum(s["phases_s"].values()) if s else float("nan")
        base = ("%s, 0.02 m slice, %s; run to t = %.3f s; %s, %.0f s wall, %.0f s in the phase timers"
                % (resolution(run), label, t[-1], status(run), wall(run), cpu)) + run_note(run)
        rows.append(dict(case="elastic gate", what="fluid stable until (s), %s" % label,
                         value="%.2f" % t_ok if math.isfinite(vbad) else "no blow-up (frames to %.2f)" % t_ok,
                         ref="end %.3f" % t[-1], err="-", tol="-", ok="-",
                         note="last frame before 10 fluid particles exceed 2 sqrt(2 g 0.14 m) = %.1f m/s (%s)"
                              % (GATE_V, "the next frame's fastest %.1f m/s" % vbad if math.isfinite(vbad)
                                 else "none does")))
        noise = gate_noise(run) if len(vtu_tools.frames(run, "gate")) else []
        if noise:
            rows.append(dict(case="elastic gate", what="gate velocity noise (m/s), %s" % label,
                             value=", ".join("%.3g s: %.3f" % (tn, dn) for tn, dn, _ in noise[1:]), ref="-",
                             err="-", tol="-", ok="-",
                             note="RMS over the free PD particles of |v - mean v within 2.5 dx| per frame (small "
                                  "for a smooth motion: see gate_dry25_swing); RMS |v| at the same frames " +
                                  ", ".join("%.3f" % vn for _, _, vn in noise[1:])))
        for comp in "xy":
            u = curves[name][1][comp]
            pk, tpk = peak_of(t, u)
            exp = [f for f in refs[comp] if "antoci" in f]
            if not exp:
                continue
            r = ref_csv(exp[0])
            r = r[np.argsort(r[:, 0])]
            rpk, rtpk = peak_of(r[:, 0], r[:, 1])
            rms, t0, t1 = rms_against(t, u, r[:, 0], r[:, 1])
            # the window every gate run covers (the shortest end, 0.12 s), for comparing the runs
            m12 = t <= GATE_COMMON + 1e-9
            rms12 = rms_against(t[m12], u[m12], r[:, 0], r[:, 1])[0] if t[-1] >= GATE_COMMON - 1e-9 else float("nan")
            reached = t[-1] >= rtpk
            rows.append(dict(
                case="elastic gate", what="tip %s vs Antoci 2007 (m), %s" % (comp, label),
                value="peak %.4f at %.3f s" % (pk, tpk), ref="peak %.4f at %.3f s" % (rpk, rtpk),
                err="peak %+.4f (%+.0f %%)%s, RMS %.4f over %.2f-%.2f s (%.4f to %.2f s)"
                    % (pk - rpk, 100 * (pk / rpk - 1), "" if reached else " (run ends before it)", rms, t0, t1,
                       rms12, GATE_COMMON),
                tol="-", ok="-", note=base))
    if "gate_ptop" in curves:
        tp, up = curves["gate_ptop"]
        labels = {}
        for name, label, _ in present:
            labels.setdefault(name, label)
        for name, label in labels.items():
            if name == "gate_ptop":
                continue
            t, u = curves[name]
            t1 = min(t[-1], tp[-1])
            m = tp <= t1
            err = []
            for comp in "xy":
                dif = np.interp(tp[m], t, u[comp]) - up[comp][m]
                err.append(float(np.sqrt(np.mean(dif ** 2))))
            rows.append(dict(
                case="elastic gate", what="tip x / tip y vs PtoP (m), %s" % label,
                value="RMS %.4f / %.4f" % tuple(err), ref="PtoP run", err="over 0-%.2f s" % t1, tol="-", ok="-",
                note="RMS difference to gate_ptop at its probe times"))
    # the undamped study's figure, and the runs with the Kelvin-Voigt damping in a figure of their own;
    # a study's figure only where its PtoP run is present (an OUT with a few of the runs would redraw
    # it with those alone), the runs of an OUT without it each in a figure of its own
    title = "Elastic gate (Antoci et al. 2007): MPS dp = 2.5 mm, 0.02 m slice"
    for kv, fname, base in ((False, "coupling_elastic_gate.png", "gate_ptop"),
                            (True, "coupling_elastic_gate_kv.png", "gate_ptop_kv")):
        runs = [(n, l, p) for n, l, p in present if (n.endswith("_kv") or "_kv_" in n) == kv]
        if any(n == base for n, _, _ in runs):
            gate_figure(runs, curves, refs, figdir, fname, title + (", PD gate with Kelvin-Voigt damping" if kv else ""))
            continue
        for run in runs:
            gate_figure([(run[0], run[1], 0)], curves, refs, figdir,
                        "coupling_elastic_gate_%s.png" % run[0][len("gate_"):], title)


def gate_figure(present, curves, refs, figdir, fname, title):
    fig, axs = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    for p in (0, 1):
        for j, comp in enumerate("xy"):
            ax = axs[p, j]
            num = 0
            for f in refs[comp]:
                r = ref_csv(f)
                r = r[np.argsort(r[:, 0])]
                exp = "antoci" in f
                src = os.path.basename(f)[len("f_gate_tip_x_"):-4]
                if exp:
                    ax.plot(r[:, 0], r[:, 1] * 1e3, "ko", ms=4, label=src + " (experiment)")
                else:
                    ax.plot(r[:, 0], r[:, 1] * 1e3, (":", "-.", "--")[num % 3], color="0.5", lw=0.9, label=src)
                    num += 1
            for name, label, panel in present:
                if panel != p:
                    continue
                t, u = curves[name]
                ax.plot(t, u[comp] * 1e3, "--" if name.endswith("_sc") else "-", lw=1.3, color=GATE_COLOURS[name],
                        label=label)
            ax.set_ylabel("tip %s (mm)" % comp), ax.grid(alpha=0.3), ax.legend(fontsize=6)
            if p == 1:
                ax.set_xlabel("t (s)")
            ax.set_title("%s, tip %s" % ("PtoP / KFBI, dp/dx" if p == 0 else "KFBI r_ei at dp/dx = 1", comp),
                         fontsize=9)
    fig.suptitle(title)
    save(fig, figdir, fname)


def gate_swing(out, rows):
    """the PD gate alone swinging undamped (run gate_dry25_swing): its velocity noise, the
    yardstick for the coupled runs' gate_noise"""
    run = os.path.join(out, "gate_dry25_swing")
    if not os.path.exists(os.path.join(run, "probes.csv")):
        return
    noise = gate_noise(run)
    rows.append(dict(case="elastic gate, PD alone", what="gate velocity noise (m/s), swinging undamped under 1000 Pa",
                     value="at most %.3f (RMS speed up to %.2f)" % (max(n for _, n, _ in noise[1:]), max(v for _, _, v in noise[1:])),
                     ref="-", err="-", tol="-", ok="-",
                     note="dx = 2.5e-3, plain LPS, tip amplitude %.0f mm; frames every 0.025 s; %s"
                          % (-1e3 * np.min(csv(os.path.join(run, "probes.csv"))["tip_ux"]), status(run)) + run_note(run)))


def dry_cantilever(out, rows, label, case_note, runs, sign, beam, alt, alt_name, load_ref):
    """rows of a PD cantilever alone under a uniform 100 Pa: the settled tip deflection (mean over
    the last 20 % of the run; `sign` turns it into the load's direction) against beam theory and a
    second reference value `alt`; `runs` pairs run names with their dx label"""
    for name, dx in runs:
        run = os.path.join(out, name)
        if not os.path.exists(os.path.join(run, "probes.csv")):
            continue
        w, t0, t1 = settled_mean(run, "tip_ux", 0.8)
        f, _, _ = settled_mean(run, "load_x", 0.8)
        w, f = sign * w, sign * f
        rows.append(dict(
            case=label, what="tip deflection under 100 Pa (m), dx = %s" % dx,
            value="%.3g" % w, ref="%.3g (beam) / %.3g (%s)" % (beam, alt, alt_name),
            err="%+.1f %% / %+.1f %%" % (100 * (w / beam - 1), 100 * (w / alt - 1)),
            tol="-", ok="-",
            note="%s, mean over %.3g-%.3g s; load on the free part %.4f N (q L b = %.4f N); %s"
                 % (case_note, t0, t1, f, load_ref, status(run)) + run_note(run)))


def gate_dry(out, rows):
    """the gate's PD cantilever alone under a uniform q = 100 Pa (cases/elastic_gate_dry.yaml):
    settled tip deflection against beam theory and the plane-strain plate"""
    E, nu, h, L, q, b = 8.0e6, 0.4, 0.005, 0.079, 100.0, 0.02
    beam = 1.5 * q * L ** 4 / (E * h ** 3)
    dry_cantilever(out, rows, "elastic gate, PD alone",
                   "cases/elastic_gate_dry.yaml (0.02 m wide, clamped above z = 0.079 m, critically damped)",
                   (("gate_dry25", "2.5e-3"), ("gate_dry25_plain", "2.5e-3, plain LPS"), ("gate_dry15", "1.667e-3"),
                    ("gate_dry15_plain", "1.667e-3, plain LPS"), ("gate_dry125", "1.25e-3")),
                   -1.0, beam, beam * (1 - nu ** 2), "plane strain", q * L * b)


def baffle_dry(out, rows):
    """the elastic baffle's PD cantilever alone under a uniform q = 100 Pa
    (cases/elastic_baffle_dry.yaml): settled tip deflection against beam theory (nu = 0: the
    plate in plane strain is the beam; Timoshenko's shear term adds 1.8 %)"""
    E, h, L, q, b = 1.0e6, 0.012, 0.08, 100.0, 0.04
    beam = 1.5 * q * L ** 4 / (E * h ** 3)
    timo = beam + q * L ** 2 / (2 * (5.0 / 6.0) * (E / 2) * h)
    dry_cantilever(out, rows, "elastic baffle, PD alone",
                   "cases/elastic_baffle_dry.yaml (0.04 m wide, clamped below z = 0, critically damped)",
                   (("baffle_dry4", "4e-3 (as the coupled run)"), ("baffle_dry4_plain", "4e-3, plain LPS"),
                    ("baffle_dry2", "2e-3"), ("baffle_dry2_plain", "2e-3, plain LPS")),
                   1.0, beam, timo, "Timoshenko", q * L * b)


# ----------------------------------------------------------------------------- baffle with fracture
def resolution(run):
    p = os.path.join(run, "case.yaml")
    try:
        txt = open(p).read()
    except OSError:
        return "?"
    sp = re.findall(r"^\s*spacing:\s*([0-9.eE+-]+)", txt, re.M)
    return "dp = %s m, dx = %s m" % (sp[0], sp[1]) if len(sp) >= 2 else "?"


BAFFLE = dict(tank=(0.584, 0.06), top=0.08, thickness=0.012)


def contact_with_tank(run, body="baffle", above=0.01):
    """First frame time at which a PD particle that started more than `above` over the floor
    (not the clamped root) is within half a spacing (the contact radius) of the tank's floor or
    walls, and the lowest such particle's height in the last frame; (nan, z) if none touched."""
    times = vtu_tools.frame_time(run, body)
    first, zlow = float("nan"), float("nan")
    for f in vtu_tools.frames(run, body):
        x, fields = vtu_tools.read(f)
        x0 = x - fields["displacement"]
        m = x0[:, 2] > above
        if not np.any(m):
            continue
        r = 0.5 * vtu_tools.spacing(x0)
        L, W = BAFFLE["tank"]
        p = x[m]
        gap = np.minimum.reduce([p[:, 2], p[:, 0], L - p[:, 0], p[:, 1], W - p[:, 1]])
        zlow = float(p[:, 2].min())
        if math.isnan(first) and gap.min() < r:
            first = times.get(os.path.basename(f), float("nan"))
    return first, zlow


V_FREE = math.sqrt(2 * 9.81 * 0.292)  # free fall from the column's height: 2.39 m/s


def fluid_stable_until(run, vlim=2 * V_FREE, count=10):
    """Time of the last fluid frame before the first one in which `count` fluid particles
    are faster than vlim (default twice the free-fall speed from the column's height: the
    bulk of this dam break does not move that fast unless the pressure solve has blown up
    locally; a single splash particle may), and that frame's largest speed; (last frame
    time, nan) if no frame has them."""
    times = vtu_tools.frame_time(run, "fluid")
    last = float("nan")
    for f in vtu_tools.frames(run, "fluid"):
        _, fields = vtu_tools.read(f)
        sp = np.sort(np.linalg.norm(fields["velocity"], axis=1)) if len(fields.get("velocity", [])) else np.zeros(1)
        vmax = float(sp[-1])
        t = times.get(os.path.basename(f), float("nan"))
        if len(sp) >= count and sp[-count] > vlim:
            return last, vmax
        last = t
    return last, float("nan")


def case_critical_stretch(run):
    """critical_stretch of the case as run (RUN/case.yaml), None if absent"""
    try:
        m = re.search(r"critical_stretch:\s*([0-9.eE+-]+)", open(os.path.join(run, "case.yaml")).read())
    except OSError:
        return None
    return float(m.group(1)) if m else None


def baffle(out, root, rows, figdir, name, label, s0=None):
    run = os.path.join(out, name)
    if not os.path.exists(os.path.join(run, "probes.csv")):
        return
    if s0 is None:  # the case's own (the default case scales Table 9's to its coarse lattice)
        s0 = case_critical_stretch(run)
    d = csv(os.path.join(run, "probes.csv"))
    t, dmg = d["time"], d["baffle_damage"]
    s = summary(run)
    broken = s["counters"].get("pd.broken_bonds", 0) if s else 0
    onset = float(t[np.argmax(dmg > 0)]) if np.any(dmg > 0) else float("nan")
    rows.append(dict(case=label, what="time damage starts (s)", value="%.4f" % onset if math.isfinite(onset) else "no damage",
                     ref="0.207 (paper)",
                     err="%+.3f s" % (onset - 0.207) if math.isfinite(onset) else "-", tol="-", ok="-",
                     note="%s; %d bonds broken by t = %.3f s; %s, %.0f s wall"
                          % (resolution(run), broken, t[-1], status(run), wall(run)) + run_note(run)))
    inside = vtu_tools.fluid_inside_structure(run, "baffle")
    if inside is not None:
        worst = max(inside, key=lambda r: r[1]) if inside else (float("nan"), 0)
        rows.append(dict(case=label, what="fluid particles inside the baffle (any frame)",
                         value="%d" % worst[1], ref="0", err="-", tol="0", ok="yes" if worst[1] == 0 else "no",
                         note="%d frames (criterion: docs/validation.md, Coupling); worst frame t = %.3f s"
                              % (len(inside), worst[0])))
    if s0 is not None and vtu_tools.frames(run, "fluid"):
        t_ok, vbad = fluid_stable_until(run)
        rows.append(dict(case=label, what="fluid stable until (s)", value="%.2f" % t_ok, ref="end %.3f" % t[-1],
                         err="-", tol="-", ok="-",
                         note="last frame before 10 fluid particles exceed 2 sqrt(2 g H) = %.1f m/s (%s)"
                              % (2 * V_FREE, "the next frame's fastest %.0f m/s" % vbad if math.isfinite(vbad) else "none does")))
    hist = bond_stretch.stretch_history(run, "baffle") if vtu_tools.frames(run, "baffle") else []
    if hist and s0 is not None:
        pre = [h for h in hist if not (h[0] >= onset)] or hist[:1]
        k = int(np.argmax([h[2] for h in pre]))
        rows.append(dict(case=label, what="largest bond stretch before damage (frames)",
                         value="%.3f at t = %.2f s" % (pre[k][2], pre[k][0]), ref="s0 = %g" % s0,
                         err="%.2f s0" % (pre[k][2] / s0), tol="-", ok="-",
                         note="validation/coupling/bond_stretch.py over the VTU frames up to the first damage; "
                              "bond midpoint at x0 = (%.4f, %.4f, %.4f) m" % tuple(pre[k][3])))
    if s0 is not None and vtu_tools.frames(run, "baffle"):
        first, zlow = contact_with_tank(run)
        p2 = np.atleast_1d(d["P2_uy"])
        lying = -(BAFFLE["top"] - BAFFLE["thickness"] / 2)
        rows.append(dict(case=label, what="broken baffle touches the tank (s)",
                         value="%.2f" % first if math.isfinite(first) else "no contact by t = %.3f s" % t[-1],
                         ref="0.301 (paper, reverse movement of P2)", err="%+.3f s" % (first - 0.301) if math.isfinite(first) else "-",
                         tol="-", ok="-",
                         note="first frame in which a particle from more than 1 cm above the floor is within its contact "
                              "radius (dx/2) of the floor or a wall; lowest such particle at the end z = %.4f m; "
                              "lowest P2_uy %.4f m (lying flat: %.4f m)" % (zlow, p2.min(), lying)))
    if s0 is not None and vtu_tools.frames(run, "baffle"):
        det = detachment.history(run, "baffle")
        k = next((n for n, r in enumerate(det) if r[1]), None)
        rows.append(dict(case=label, what="baffle detached from the clamp (s)",
                         value="%.2f" % det[k][0] if k is not None else "not detected by t = %.3f s" % det[-1][0],
                         ref="before 0.301 (paper: detaches, then hits the floor)", err="-", tol="-", ok="-",
                         note="validation/coupling/detachment.py: first frame in which no bond that may be intact "
                              "(stretch <= s0, both particles' damage < 1) joins the clamped particles to the top of the "
                              "baffle; a broken bond pressed shut counts as intact, so a crack closed under compression "
                              "is not seen; %s" % ("last attached frame %.2f s, then %d particles on the clamp, %d in the "
                                                   "top's piece" % (det[k - 1][0] if k else float("nan"), det[k][2], det[k][3])
                                                   if k is not None else "%d particles joined to the clamp in the last "
                                                   "frame" % det[-1][2])))
    nplot = 3 if hist else 2
    fig, axs = plt.subplots(1, nplot, figsize=(5 * nplot, 3.5))
    axs[0].plot(t, d["tip_ux"] * 1e3, "b-", label="MPS-PD, tip_ux (probe A)")
    refdir = os.path.join(os.path.dirname(root), "shared", "data", "reference")
    for f in sorted(glob.glob(os.path.join(refdir, "i_baffle_tip_x_*.csv"))):
        r = ref_csv(f)
        axs[0].plot(r[:, 0], r[:, 1] * 1e3, "--", lw=0.8, label=os.path.basename(f)[15:-4] + " (no fracture)")
    axs[0].set_xlim(0, max(t[-1], 0.4))
    axs[0].set_xlabel("t (s)"), axs[0].set_ylabel("tip x (mm)"), axs[0].legend(fontsize=6), axs[0].grid(alpha=0.3)
    axs[1].plot(t, d["P2_uy"] * 1e3, "b-", label="P2 vertical")
    ax2 = axs[1].twinx()
    ax2.plot(t, dmg, "r-", lw=0.8, label="sum of damage")
    axs[1].axvline(0.207, color="k", ls="--", lw=0.8, label="paper: damage starts")
    axs[1].axvline(0.301, color="k", ls=":", lw=0.8, label="paper: contact (reverse movement)")
    axs[1].axhline(-(BAFFLE["top"] - BAFFLE["thickness"] / 2) * 1e3, color="g", ls=":", lw=0.8,
                   label="P2 of a baffle lying on the floor")
    axs[1].set_xlabel("t (s)"), axs[1].set_ylabel("P2 uz (mm)"), ax2.set_ylabel("sum of damage", color="r")
    axs[1].legend(fontsize=6, loc="lower left"), axs[1].grid(alpha=0.3)
    if hist:
        th = [h[0] for h in hist]
        axs[2].plot(th, [h[1] for h in hist], "k.-", lw=0.8, label="largest stretch, all pairs")
        axs[2].plot(th, [h[2] for h in hist], "b.-", lw=0.8, label="largest stretch, undamaged pairs")
        if s0 is not None:
            axs[2].axhline(s0, color="r", ls="--", label="s0 = %g" % s0)
        axs[2].set_ylim(0, max(0.3, 1.5 * (s0 or 0.1)))
        axs[2].set_xlabel("t (s)"), axs[2].set_ylabel("bond stretch"), axs[2].legend(fontsize=6), axs[2].grid(alpha=0.3)
    fig.suptitle("%s: %s" % (label, resolution(run)))
    save(fig, figdir, "coupling_%s.png" % name)


def elastic_baffle(out, root, rows, figdir, name="elastic_baffle", label="elastic baffle"):
    """tip x (probe A) of the s0 = 1 case against the four reference computations: peak
    (value, time) and RMS difference over the time both cover"""
    run = os.path.join(out, name)
    if not os.path.exists(os.path.join(run, "probes.csv")):
        return
    d = csv(os.path.join(run, "probes.csv"))
    t, u = np.atleast_1d(d["time"]), np.atleast_1d(d["tip_ux"])
    refdir = os.path.join(os.path.dirname(root), "shared", "data", "reference")
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(t, u * 1e3, "b-", lw=1.2, label="MPS-PD (%s)" % resolution(run))
    # compare only while the fluid is stable (see fluid_stable_until)
    t_ok, vbad = fluid_stable_until(run) if vtu_tools.frames(run, "fluid") else (t[-1], float("nan"))
    if math.isfinite(vbad):
        ax.axvline(t_ok, color="r", ls=":", lw=0.8, label="fluid unstable after %.2f s" % t_ok)
    rows.append(dict(case=label, what="fluid stable until (s)", value="%.2f" % t_ok, ref="end %.3f" % t[-1],
                     err="-", tol="-", ok="-",
                     note="last frame before 10 fluid particles exceed 2 sqrt(2 g H) = %.1f m/s (%s); the comparison "
                          "below uses t <= %.2f s" % (2 * V_FREE, "the next frame's fastest %.0f m/s" % vbad
                                                      if math.isfinite(vbad) else "none does", t_ok)))
    keep = t <= t_ok + 1e-9
    t, u = t[keep], u[keep]
    kp = int(np.argmax(u))
    for f in sorted(glob.glob(os.path.join(refdir, "i_baffle_tip_x_*.csv"))):
        r = ref_csv(f)
        r = r[np.argsort(r[:, 0])]
        src = os.path.basename(f)[len("i_baffle_tip_x_"):-4]
        ax.plot(r[:, 0], r[:, 1] * 1e3, "--", lw=0.8, label=src)
        m = (r[:, 0] >= t[0]) & (r[:, 0] <= t[-1])
        rk = int(np.argmax(r[:, 1]))  # the reference's peak (0.22-0.26 s) lies inside our window
        rms = float(np.sqrt(np.mean((np.interp(r[m, 0], t, u) - r[m, 1]) ** 2))) if m.sum() > 1 else float("nan")
        # the reference's peak counts only if our run covers its time
        rows.append(dict(
            case=label, what="tip x (probe A) vs %s (m)" % src,
            value="peak %.4f at %.3f s" % (u[kp], t[kp]), ref="peak %.4f at %.3f s" % (r[rk, 1], r[rk, 0]),
            err="peak %+.4f (%+.0f %%), RMS %.4f over %.2f-%.2f s" % (u[kp] - r[rk, 1], 100 * (u[kp] / r[rk, 1] - 1),
                                                                     rms, r[m, 0].min(), r[m, 0].max()),
            tol="-", ok="-",
            note="%s; run to t = %.3f s; %s, %.0f s wall" % (resolution(run), t[-1], status(run), wall(run)) + run_note(run)))
    ax.set_xlabel("t (s)"), ax.set_ylabel("tip x (mm)"), ax.grid(alpha=0.3), ax.legend(fontsize=7)
    ax.set_title("%s (s0 = 1): tip x, probe A" % (label[0].upper() + label[1:]))
    save(fig, figdir, "coupling_%s.png" % name)


# ----------------------------------------------------------------------------- hanging plate
HANG_PROBES = ("u_tip", "u_1", "u_2", "u_3")


def prominent_peaks(t, u, frac=0.2):
    """Times and values of the local maxima of u whose prominence (height above the higher of
    the two lowest points between it and the nearest higher value on each side, or the record's
    end) is at least frac times the largest |u|: the peaks a reader sees, not the ripples."""
    u = np.asarray(u)
    big = frac * float(np.max(np.abs(u))) if len(u) else 0.0
    out = []
    for k in range(1, len(u) - 1):
        if not (u[k] > u[k - 1] and u[k] >= u[k + 1]):
            continue
        left, right = u[:k], u[k + 1:]
        hl = np.nonzero(left > u[k])[0]
        hr = np.nonzero(right > u[k])[0]
        lmin = left[hl[-1]:].min() if len(hl) else left.min()
        rmin = right[:hr[0]].min() if len(hr) else right.min()
        if u[k] - max(lmin, rmin) >= big > 0:
            out.append((float(t[k]), float(u[k])))
    return out


def hanging_plate(out, rows, figdir, name="hanging_plate", label="hanging plate"):
    """x displacement along the plate (paper section 3.3.3, Table 8): peak value and time per
    probe, the prominent peaks of the free end (the paper's Fig. 32: two), when the water first
    moves the plate; no public data (the experiment of Yilmaz et al. is shown only in the paper)"""
    run = os.path.join(out, name)
    if not os.path.exists(os.path.join(run, "probes.csv")):
        return
    d = csv(os.path.join(run, "probes.csv"))
    t = np.atleast_1d(d["time"])
    # twice the free-fall speed from the column's height (0.2 m): see fluid_stable_until
    vlim = 2 * math.sqrt(2 * 9.81 * 0.2)
    t_ok, vbad = fluid_stable_until(run, vlim=vlim) if vtu_tools.frames(run, "fluid") else (t[-1], float("nan"))
    info = "%s; run to t = %.3f s; %s, %.0f s wall" % (resolution(run), t[-1], status(run), wall(run)) + run_note(run)
    rows.append(dict(case=label, what="fluid stable until (s)", value="%.2f" % t_ok, ref="end %.3f" % t[-1],
                     err="-", tol="-", ok="-",
                     note="last frame before 10 fluid particles exceed 2 sqrt(2 g H) = %.1f m/s (%s); %s"
                          % (vlim, "the next frame's fastest %.0f m/s" % vbad if math.isfinite(vbad) else "none does",
                             info)))
    keep = t <= t_ok + 1e-9
    fig, ax = plt.subplots(figsize=(7, 3.5))
    tip = np.atleast_1d(d["u_tip"])
    moved = np.nonzero(np.abs(tip) > 1e-4)[0]
    rows.append(dict(case=label, what="water first moves the free end (u_tip beyond 0.1 mm, s)",
                     value="%.3f" % t[moved[0]] if len(moved) else "not by %.2f s" % t[-1],
                     ref="-", err="-", tol="-", ok="-", note=info))
    for pname in HANG_PROBES:
        if pname not in d.dtype.names:
            continue
        u = np.atleast_1d(d[pname])
        ax.plot(t, u * 1e3, lw=1.2, label=pname)
        tk, uk = t[keep], u[keep]
        k = int(np.argmax(np.abs(uk)))
        rows.append(dict(case=label, what="%s: largest x displacement (m)" % pname,
                         value="%+.4f at %.3f s" % (uk[k], tk[k]), ref="-", err="-", tol="-", ok="-",
                         note="probe %s of cases/hanging_plate.yaml (x of the plate's mid-plane point); %s"
                              % (pname, info)))
    pk = prominent_peaks(t[keep], tip[keep])
    # two peaks alone prove little: the plate's free swing after one touch gives peaks too, one
    # period apart, so the row gives their spacing and says nothing is met
    gap = "; %.3f s apart" % (pk[1][0] - pk[0][0]) if len(pk) >= 2 else ""
    rows.append(dict(case=label, what="u_tip: prominent peaks (>= 20 % of the largest)",
                     value="%d: %s%s" % (len(pk), ", ".join("%.1f mm at %.3f s" % (v * 1e3, tt) for tt, v in pk), gap),
                     ref="2 (paper, Fig. 32)", err="-", tol="-", ok="-",
                     note="validation/coupling/report.py prominent_peaks over t <= %.2f s; %s" % (t_ok, info)))
    # how high the water gets just upstream of the plate, against its free end 0.025 m above the floor
    top, t_top = water_height_before(run, 0.76, 0.80)
    if math.isfinite(top):
        rows.append(dict(case=label, what="highest water just upstream of the plate (x 0.76-0.80 m, m)",
                         value="%.4f at %.2f s" % (top, t_top), ref="free end at 0.025", err="-", tol="-", ok="-",
                         note="per frame the 95th percentile of the fluid particles' z in 0.76 < x < 0.80 m, "
                              "its largest over the frames; %s" % info))
    if math.isfinite(vbad):
        ax.axvline(t_ok, color="r", ls=":", lw=0.8, label="fluid unstable after %.2f s" % t_ok)
    ax.set_xlabel("t (s)"), ax.set_ylabel("x displacement (mm)"), ax.grid(alpha=0.3), ax.legend(fontsize=7)
    ax.set_title("%s (Table 8): x along the plate\n(%s)" % (label[0].upper() + label[1:], resolution(run)), fontsize=10)
    save(fig, figdir, "coupling_%s.png" % name)


def water_height_before(run, x0, x1):
    """(largest over the fluid frames of the 95th percentile of z over the particles with
    x0 < x < x1, its frame's time); nan without frames"""
    best, when = float("nan"), float("nan")
    times = vtu_tools.frame_time(run, "fluid")
    for f in vtu_tools.frames(run, "fluid"):
        x, _ = vtu_tools.read(f)
        m = (x[:, 0] > x0) & (x[:, 0] < x1)
        if m.sum() < 10:
            continue
        z = float(np.percentile(x[m, 2], 95))
        if not math.isfinite(best) or z > best:
            best, when = z, times.get(os.path.basename(f), float("nan"))
    return best, when


# ----------------------------------------------------------------------------- pre-cracked plate
PC_RUNS = [("pc020_on", 0.02, True), ("pc030_on", 0.03, True), ("pc040_on", 0.04, True),
           ("pc050_on", 0.05, True), ("pc060_on", 0.06, True),
           ("pc020_off", 0.02, False), ("pc030_off", 0.03, False), ("pc040_off", 0.04, False),
           ("pc050_off", 0.05, False), ("pc060_off", 0.06, False)]
PC_RUNS += [(n + "_p", l, c) for n, l, c in PC_RUNS]  # the PD lattice perturbed by +-0.2 dx
# What the paper's text (section 3.3.5) gives; Fig. 44 (lengths against L_PC) is not digitised.
# Crack A is measured from the pre-crack tip, so "A traverses the plate" is A = 0.1 - L_PC: at
# L_PC = 0.03 m "both Crack A and Crack B eventually traverse the entire plate", and for
# L_PC > 0.03 m "the fragments detach near the height of the prefabricated crack" (A through;
# Fig. 42 shows it for L_PC = 0.04 m with and without contact). Crack B: 0.067 m (contact on)
# and 0.073 m (off) at L_PC = 0.04 m (Fig. 42), the whole width at 0.03 m, and it shrinks as
# L_PC grows. At L_PC < 0.03 m the fragments detach "near the ends of the plate": no number.
PC_WIDTH = 0.1


def pc_paper(lpc, contact):
    """(A, B) the paper's text gives for (L_PC, contact): numbers or None, and notes"""
    a = PC_WIDTH - lpc if (lpc >= 0.04 - 1e-9 or (contact and lpc >= 0.03 - 1e-9)) else None
    b = {(0.03, True): PC_WIDTH, (0.04, True): 0.067, (0.04, False): 0.073}.get((round(lpc, 3), contact))
    b_note = "< 0.067 (shrinks with L_PC)" if contact and lpc > 0.04 + 1e-9 else None
    return a, b, b_note


def critical_stretch_of(run):
    """s0 the run used, from its case.yaml: the given critical_stretch, or eq 21 (OSB, as
    src/pd/material.cpp) from fracture_energy at the horizon 3.015 dx when the case says
    fracture_energy (or gives only G0)"""
    import yaml
    try:
        case = yaml.safe_load(open(os.path.join(run, "case.yaml")))
    except OSError:
        return "?"
    b = next(x for x in case["structures"] if x.get("name") == "plate")
    m = b["material"]
    rule = m.get("fracture_criterion", "auto")
    if rule == "critical_stretch" or (rule == "auto" and "critical_stretch" in m):
        return "%.4g" % float(m["critical_stretch"])
    E, nu, G0 = float(m["youngs_modulus"]), float(m["poisson_ratio"]), float(m["fracture_energy"])
    K, mu = E / (3 * (1 - 2 * nu)), E / (2 * (1 + nu))
    delta = float(b.get("horizon_factor", 3.015)) * float(b["spacing"])
    return "%.4g" % math.sqrt(G0 / ((3 * mu + 0.75**4 * (K - 5 * mu / 3)) * delta))


def run_label(run):
    """optional tag of a run set in the table's quantity (RUN/label.txt), so that runs of two
    builds of the same case keep separate rows"""
    try:
        return ", " + open(os.path.join(run, "label.txt")).read().strip()
    except OSError:
        return ""


def precracked(out, rows, figdir, old_rows=()):
    """crack lengths A and B (validation/coupling/crack_length.py) of the pre-cracked plate runs,
    through the thickness and on one face (the coarse plate is two particles thick: a bending
    crack opens on the tension face first)"""
    found = []
    for name, lpc, contact in PC_RUNS:
        run = os.path.join(out, name)
        if not vtu_tools.frames(run, "plate") or summary(run) is None:  # none yet, or still running
            continue
        hist, _ = crack_length.measure(run, "plate")
        face, _ = crack_length.measure(run, "plate", through=False)
        tf, a, b, b0, b1 = hist[-1]
        _, af, bf, bf0, bf1 = face[-1]
        found.append((name, lpc, contact, hist, face))
        onoff = ("contact on" if contact else "contact off") + (", lattice +-0.2 dx" if name.endswith("_p") else "") \
            + run_label(run)
        s0 = critical_stretch_of(run)
        pa, pb, pb_note = pc_paper(lpc, contact)
        rows.append(dict(case="pre-cracked plate", what="crack A (m), L_PC = %.2f, %s, s0 = %s" % (lpc, onoff, s0),
                         value="through %.4f / one face %.4f" % (a, af),
                         ref="%.3f (traverses the plate)" % pa if pa is not None else "-",
                         err="%+.4f / %+.4f" % (a - pa, af - pa) if pa is not None else "-",
                         tol="-", ok="-",
                         note="%s, s0 = %s; at t = %.3f s (last frame); validation/coupling/crack_length.py (new damage "
                              ">= 0.4 on every / on one thickness column, within 15 mm of the pre-crack's height); %s, "
                              "%.0f s wall" % (resolution(run), s0, tf, status(run), wall(run)) + run_note(run)))
        bref = "%.3f (paper, %s)" % (pb, "Fig. 42" if lpc > 0.035 else "traverses, text") if pb else (pb_note or "-")
        rows.append(dict(case="pre-cracked plate", what="crack B (m), L_PC = %.2f, %s, s0 = %s" % (lpc, onoff, s0),
                         value="through %.4f / one face %.4f" % (b, bf), ref=bref,
                         err="%+.4f / %+.4f" % (b - pb, bf - pb) if pb else "-", tol="-", ok="-",
                         note="longest cut within 15 mm below the clamp: through y %.4f-%.4f m, one face y %.4f-%.4f m, "
                              "t = %.3f s" % (b0, b1, bf0, bf1, tf)))
    if not found:
        return
    # Final lengths of runs not in OUT (made in earlier sessions, their folders gone) from the rows
    # the table keeps, at the same critical stretch, so that adding one L_PC does not drop the others
    # from the figure (their time histories are not in the table: panel (b) shows OUT's runs only).
    s0_now = critical_stretch_of(os.path.join(out, found[0][0]))
    have = {(lpc, c) for n, lpc, c, h, f in found if not n.endswith("_p")}
    earlier = {}
    for line in old_rows:
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        m = re.fullmatch(r"crack ([AB]) \(m\), L_PC = ([\d.]+), contact (on|off), s0 = (\S+)", cells[1]) \
            if len(cells) > 2 and cells[0] == "pre-cracked plate" else None
        v = re.fullmatch(r"through ([\d.]+) / one face ([\d.]+)", cells[2]) if m else None
        if not v or m.group(4) != str(s0_now):
            continue
        key = (float(m.group(2)), m.group(3) == "on")
        if key not in have:
            earlier.setdefault(key, {})[m.group(1)] = (float(v.group(1)), float(v.group(2)))
    fig, axs = plt.subplots(1, 2, figsize=(13, 4))
    for contact, mk in ((True, "o"), (False, "s")):
        pts = sorted([(lpc, h[-1][1], h[-1][2], f[-1][1], f[-1][2]) for n, lpc, c, h, f in found
                      if c == contact and not n.endswith("_p")] +
                     [(k[0], e["A"][0], e["B"][0], e["A"][1], e["B"][1]) for k, e in earlier.items()
                      if k[1] == contact and "A" in e and "B" in e])
        if pts:
            p = np.array(pts)
            lab = "contact on" if contact else "contact off"
            axs[0].plot(p[:, 0], p[:, 3], "b-" + mk, label="A one face, " + lab)
            axs[0].plot(p[:, 0], p[:, 4], "r-" + mk, label="B one face, " + lab)
            axs[0].plot(p[:, 0], p[:, 1], "b:" + mk, mfc="none", label="A through, " + lab)
            axs[0].plot(p[:, 0], p[:, 2], "r:" + mk, mfc="none", label="B through, " + lab)
    for n, lpc, c, h, f in found:
        if n.endswith("_p"):
            axs[0].plot([lpc], [f[-1][1]], "c^", label="A one face, %s, lattice +-0.2 dx" % ("on" if c else "off"))
            axs[0].plot([lpc], [f[-1][2]], "m^", label="B one face, %s, lattice +-0.2 dx" % ("on" if c else "off"))
    lp = np.linspace(0.03, 0.06, 4)
    axs[0].plot(lp, PC_WIDTH - lp, "k--", lw=0.8, label="paper A: traverses (0.1 - L_PC), L_PC >= 0.03")
    axs[0].plot([0.03, 0.04, 0.04], [PC_WIDTH, 0.067, 0.073], "k*", ms=9,
                label="paper B: 0.1 at 0.03 (text); 0.067 on / 0.073 off at 0.04 (Fig. 42)")
    axs[0].set_xlabel("L_PC (m)"), axs[0].set_ylabel("final crack length (m)"), axs[0].grid(alpha=0.3)
    axs[0].set_xlim(0.015, 0.065)
    axs[0].legend(fontsize=6, loc="center left", bbox_to_anchor=(1.01, 0.5))
    for name, lpc, contact, hist, face in found:
        h = np.array([r[:3] for r in face])
        axs[1].plot(h[:, 0], h[:, 1], "-", lw=0.9, label="A " + name)
        axs[1].plot(h[:, 0], h[:, 2], "--", lw=0.9, label="B " + name)
    axs[1].set_xlabel("t (s)"), axs[1].set_ylabel("crack length, one face (m)"), axs[1].grid(alpha=0.3)
    axs[1].legend(fontsize=6)
    run0 = os.path.join(out, found[0][0])
    fig.suptitle("Pre-cracked hanging plate: %s, s0 = %s" % (resolution(run0), critical_stretch_of(run0)))
    save(fig, figdir, "coupling_precracked_plate.png")


def save(fig, figdir, name):
    os.makedirs(figdir, exist_ok=True)
    fig.tight_layout()
    fig.savefig(os.path.join(figdir, name), dpi=110)
    plt.close(fig)
    print("wrote", os.path.join(figdir, name))


def table(rows, kept_rows=(), kept_notes=()):
    """the markdown table and its notes; kept_rows / kept_notes (lines of an earlier table,
    see merge) come first, in their earlier order"""
    lines = ["| case | quantity | this code | reference | error | tolerance | within |",
             "|---|---|---|---|---|---|---|"]
    lines += list(kept_rows)
    for r in rows:
        lines.append("| %s | %s | %s | %s | %s | %s | %s |" % (r["case"], r["what"], r["value"], r["ref"], r["err"],
                                                             r["tol"], r["ok"]))
    lines.append("")
    lines.append("Notes:")
    lines += list(kept_notes)
    for i, r in enumerate(rows):
        lines.append("- %s, %s: %s" % (r["case"], r["what"], r["note"]))
    return "\n".join(lines)


def merge(old_block, rows):
    """The rows and notes of an earlier table (the text between the markers) that this report
    does not produce again: a row is replaced when its case and quantity are those of a new
    row, a note when it starts with "- case, quantity" of a new row; every other row and note
    (runs made elsewhere, hand-written notes) is kept. Returns (rows, notes) as lines."""
    new_keys = {(r["case"], r["what"]) for r in rows}
    new_prefixes = tuple("- %s, %s" % k for k in new_keys)
    kept_rows, notes, cur = [], [], None
    in_notes = False
    for line in old_block.splitlines():
        if line.startswith("Notes:"):
            in_notes = True
            continue
        if not in_notes:
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if line.startswith("|") and len(cells) >= 2 and cells[0] not in ("case", "---") \
                    and not set(cells[0]) <= set("-"):
                if (cells[0], cells[1]) not in new_keys:
                    kept_rows.append(line)
            continue
        if line.startswith("- "):
            cur = [line]
            notes.append(cur)
        elif line.startswith("  ") and cur is not None:
            cur.append(line)
    kept_notes = [l for n in notes if not n[0].startswith(new_prefixes) for l in n]
    return kept_rows, kept_notes


FRESH = "--fresh" in sys.argv


def main():
    argv = [a for a in sys.argv if a != "--fresh"]
    out = os.path.abspath(argv[1])
    root = os.path.abspath(argv[2]) if len(argv) > 2 else os.path.dirname(
        os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    figdir = os.path.join(root, "docs", "img")
    rows = []
    hydrostatic(out, rows, figdir)
    gate(out, root, rows, figdir)
    gate_dry(out, rows)
    gate_swing(out, rows)
    baffle_dry(out, rows)
    baffle(out, root, rows, figdir, "baffle_fracture", "baffle with fracture", s0=0.127)
    baffle(out, root, rows, figdir, "baffle_fracture_dp4", "baffle with fracture, dp 4 mm", s0=0.127)
    baffle(out, root, rows, figdir, "baffle_fracture_sm", "baffle with fracture, step-mean velocity", s0=0.127)
    baffle(out, root, rows, figdir, "baffle_fracture_dp4_sm", "baffle with fracture, dp 4 mm, step-mean velocity", s0=0.127)
    baffle(out, root, rows, figdir, "baffle_fracture_dp4_pd5_sm", "baffle with fracture, dp 4 mm, PD step 5e-6 s, step-mean velocity",
           s0=0.127)
    baffle(out, root, rows, figdir, "baffle_fracture_dp4_pd5_sm_v3",
           "baffle with fracture, dp 4 mm, PD step 5e-6 s, step-mean velocity, contact for 3 m/s", s0=0.127)
    baffle(out, root, rows, figdir, "baffle_fracture_dp4_pd5_sm_kv",
           "baffle with fracture, dp 4 mm, PD step 5e-6 s, step-mean velocity, Kelvin-Voigt", s0=0.127)
    baffle(out, root, rows, figdir, "baffle_fracture_dp4_pd5_sm_kv_c08",
           "baffle with fracture, dp 4 mm, PD step 5e-6 s, step-mean velocity, Kelvin-Voigt, collision 0.8 dp", s0=0.127)
    baffle(out, root, rows, figdir, "baffle_fracture_dp4_pd5_sm_kv_c08w05",
           "baffle with fracture, dp 4 mm, PD step 5e-6 s, step-mean velocity, Kelvin-Voigt, collision 0.8 / wall 0.5 dp",
           s0=0.127)
    baffle(out, root, rows, figdir, "baffle_fracture_dp4_fd",
           "baffle with fracture, dp 4 mm, the case as committed (wall divergence over fluid pairs)", s0=0.127)
    baffle(out, root, rows, figdir, "default", "default case (coarse baffle)")
    elastic_baffle(out, root, rows, figdir)
    elastic_baffle(out, root, rows, figdir, "elastic_baffle_fd", "elastic baffle, wall divergence over fluid pairs")
    elastic_baffle(out, root, rows, figdir, "elastic_baffle_dp5", "elastic baffle, dp 5 mm")
    elastic_baffle(out, root, rows, figdir, "elastic_baffle_dp5_plain", "elastic baffle, dp 5 mm, plain LPS")
    elastic_baffle(out, root, rows, figdir, "elastic_baffle_dp5_plain_kv", "elastic baffle, dp 5 mm, plain LPS, Kelvin-Voigt")
    elastic_baffle(out, root, rows, figdir, "elastic_baffle_dp5_plain_kv_fd",
                   "elastic baffle, dp 5 mm, plain LPS, Kelvin-Voigt, wall divergence over fluid pairs")
    elastic_baffle(out, root, rows, figdir, "elastic_baffle_dp4", "elastic baffle, dp 4 mm")
    elastic_baffle(out, root, rows, figdir, "elastic_baffle_interp", "elastic baffle, PD velocity (eq 25)")
    elastic_baffle(out, root, rows, figdir, "elastic_baffle_plain", "elastic baffle, plain LPS")
    elastic_baffle(out, root, rows, figdir, "elastic_baffle_plain_interp", "elastic baffle, plain LPS, PD velocity")
    elastic_baffle(out, root, rows, figdir, "elastic_baffle_g0025", "elastic baffle, gamma 0.0025")
    elastic_baffle(out, root, rows, figdir, "elastic_baffle_plain_g0025", "elastic baffle, plain LPS, gamma 0.0025")
    hanging_plate(out, rows, figdir)
    # the generated block of docs/validation.md's Coupling section: rows of runs not in OUT
    # (made on other branches or machines) are kept unless --fresh
    doc = os.path.join(root, "docs", "validation.md")
    text = open(doc).read()
    begin, end = "<!-- coupling-table:begin -->", "<!-- coupling-table:end -->"
    old_block = text[text.index(begin) + len(begin):text.index(end)] if begin in text and end in text else ""
    precracked(out, rows, figdir, [] if FRESH else old_block.splitlines())
    kept_rows, kept_notes = [], []
    if begin in text and end in text and not FRESH:
        kept_rows, kept_notes = merge(text[text.index(begin) + len(begin):text.index(end)], rows)
    md = table(rows, kept_rows, kept_notes)
    with open(os.path.join(out, "coupling_table.md"), "w") as f:
        f.write(md + "\n")
    print(md)
    if begin in text and end in text:
        a, b = text.index(begin) + len(begin), text.index(end)
        text = text[:a] + "\n" + md + "\n" + text[b:]
        with open(doc, "w") as f:
            f.write(text)
        print("updated", doc)
    else:
        print("docs/validation.md has no coupling-table markers; table left in", out)


if __name__ == "__main__":
    main()
