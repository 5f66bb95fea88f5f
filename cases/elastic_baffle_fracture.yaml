# Dam break breaking an elastic baffle (paper section 3.3.4, Table 9, s0 = 0.127): damage
# starts at the clamped foot at t = 0.207 s, the baffle detaches and hits the floor at
# 0.301 s in the paper. DEM contact with the tank (coupling.contact) is on.
# A 0.146 x 0.06 x 0.292 m water column (x, y, z) collapses in a 0.584 x 0.06 x 0.438 m
# tank onto a rubber baffle 0.012 m thick (x), 0.04 m wide (y, centred) and 0.08 m high,
# standing at the centre of the floor, clamped 0.012 m deep in it. The thickness is the
# classic case's 0.012 m (the paper's text prints 0.0012, a slip; the digitised reference
# curves use 0.012).
# Validation: validation/run_coupling.sh baffle_fracture (damage onset, no fluid inside).
# Probes: tip_ux = probe A (the top of the baffle, x displacement, against
# ../shared/data/reference/i_baffle_tip_x_*.csv); P2_uy = vertical displacement of the top
# centre (P2's position is not given in the text: we take the top of the baffle).
# Parameters: Table 9 (MPS dp 2e-3 m, dt 2.5e-4 s, rho 1000, viscosity 8.9e-5; PD rho 2500,
# E 1e6 Pa, nu 0, dx 1.5e-3 m, dt 5e-6 s, G0 97.9 J/m2, s0 0.127; s0 is kept at any dx, fracture_criterion critical_stretch).
# At the paper's spacing this is 0.32 million fluid particles. Coarser for a quick look:
#   --set fluid.spacing=0.006 --set structures.0.spacing=3.0e-3
# validation/run_coupling.sh baffle_fracture runs dp 6 mm with the paper's dx 1.5 mm (15 min
# on one shared core): damage from 0.2200 s, 3 bonds, no detachment (the fluid at dp 6 mm
# loads the baffle too little), no fluid inside; at dp 6 mm use dt 2.5e-4 s past 0.3 s (5e-4 s
# blew up in the splash after 0.32 s). baffle_fracture_dp4 (dp 4 mm, dt 2.5e-4 s, dx 1.5 mm,
# 18 min CPU to 0.31 s): the tip follows the four elastic references up to the damage, which
# starts at 0.1825 s; the crack runs through the root at 0.20-0.22 s, the baffle is detached in
# the frame of 0.23 s, swept downstream along the floor and within its contact radius of it in
# the frame of 0.30 s (the paper: 0.301 s); no fluid inside. At 0.309 s the run stopped: the
# baffle's far end shattered on the floor (0.6 MPa on its MPS particles, fragments at 20 m/s)
# and one of its MPS particles left the domain; with Table 9's PD step 5e-6 s
# (baffle_fracture_dp4_pd5) the same up to then and a stop at 0.310 s: the pressure on the
# baffle's MPS particles blows up before any PD particle is fast. Those runs had no damping.
# With the Kelvin-Voigt damping below, PD step 5e-6 s and coupling.velocity=step_mean
# (baffle_fracture_dp4_pd5_sm_kv, 30 min on 2 cores to 0.449 s): damage from 0.1875 s, the
# baffle detaches at the root and lands whole on the floor at 0.30 s (P2 -70.8 mm; lying flat
# -74 mm) and lies there; no fluid inside; the fluid's far-wall run-up blew up locally from
# 0.39 s (the surge packing). With the collision distances below (baffle_fracture_dp4_pd5_sm_kv_c08w05,
# 2026-12-22): damage from 0.185 s, detached at 0.26 s, on the floor from 0.30 s (P2 -71.7 mm),
# no fluid inside; the fragment, carried along the floor to x = 0.51 m, shatters at 0.40 s and
# the run stops at 0.412 s: its MPS particles, sliding over the tank's, got a PPE source from their
# relative velocity. With a wall particle's divergence over its fluid pairs (the solver's default
# since then; baffle_fracture_dp4_fd, 32 min on 2 cores): damage from 0.175 s, detached at 0.26 s,
# on the floor at 0.29 s, whole there to 0.5 s, no fluid inside, completed. docs/validation.md, "Coupling".
name: elastic_baffle_fracture
description: Dam break breaking an elastic baffle (MPS-PD, Table 9, s0 = 0.127)
domain: {min: [-0.05, -0.05, -0.05], max: [0.64, 0.11, 0.5]}
gravity: [0, 0, -9.81]
time: {end: 0.6, dt: 2.5e-4}
output: {interval: 0.02, probe_interval: 2.5e-3}
fluid:
  spacing: 2.0e-3
  density: 1000
  viscosity: 8.9e-5
  regions:
    - box: {min: [0, 0, 0], max: [0.146, 0.06, 0.292]}
  walls:
    - tank: {min: [0, 0, 0], max: [0.584, 0.06, 0.438], open_top: true}
      layers: 3
  ppe: {gamma: 0.01, tolerance: 1.0e-6, preconditioner: jacobi}
  # Fluid-fluid collision distance 0.8 dp (solver default 0.5): the thin surge along the dry
  # floor is all free surface (p = 0), so only the collision model keeps its particles apart;
  # at 0.5 dp it packed to 2-20x n0 and blew up at the far wall at 0.39 s (dp 4 mm, no baffle);
  # at 0.8 dp it stays below 1.2 n0 and smooth to 0.45 s. Fluid-wall pairs keep 0.5 dp: the
  # baffle's MPS particles take no reaction from the collision model, and 0.8 dp there held
  # water off the baffle (tip at 0.20 s: 39.5 mm; with 0.5 dp for fluid-wall pairs 41.0 mm, with
  # 0.5 dp for all 42.2 mm). docs/mps.md, "Collision distance and thin sheets".
  collision: {distance: 0.8, wall_distance: 0.5}
  escape: remove
structures:
  - name: baffle
    model: osb
    spacing: 1.5e-3
    time_step: 5.0e-6
    material: {density: 2500, youngs_modulus: 1.0e6, poisson_ratio: 0.0,
               fracture_energy: 97.9, critical_stretch: 0.127, fracture_criterion: critical_stretch}
    shape: {box: {min: [0.286, 0.01, -0.012], max: [0.298, 0.05, 0.08]}}
    clamps:
      - region: {box: {min: [0.28, 0, -0.02], max: [0.31, 0.06, 0]}}
    # Rubber's internal damping as Kelvin-Voigt bond dashpots, as the elastic gate's (damping
    # ratio tau w / 2: 1e-4 at the baffle's bending, 0.03 at 1 kHz). Undamped, the staggered
    # exchange pumps the PD modes faster than the fluid step's Nyquist frequency: the detached
    # baffle gathered 0.07 J of strain energy and shattered on the floor from 0.28 s (dp 4 mm,
    # 1647 damage by 0.33 s, then a thrown particle left the tank); with it the baffle lands
    # whole (docs/validation.md, "Coupling"; docs/coupling.md, "Fast PD modes").
    kelvin_voigt_time: 1.0e-5
coupling:
  method: kfbi
  radius: 2
  contact:
    restitution: 0.5
    friction: 0.3
probes:
  - {name: tip_ux, kind: displacement, body: baffle, component: x, at: [0.286, 0.03, 0.08]}
  - {name: P2_uy, kind: displacement, body: baffle, component: z, at: [0.292, 0.03, 0.08]}
  - {name: baffle_damage, kind: sum, body: baffle, field: damage}
