# The quick-start case: a dam break breaks an elastic baffle (coarse 3D MPS-PD with
# fracture and contact; 22 s wall on this project's 2 idle cores, 2026-12-22 session 11;
# damage from t = 0.18 s, the root cracks through and the baffle folds onto the floor: P2
# down to -72 mm (lying flat: -74 mm) at 0.265 s, then bouncing about -70 mm; a particle
# first within contact range of the tank at 0.31 s, the paper's contact 0.301 s; no fluid
# particle inside the baffle; 1533 bonds broken by the end; docs/validation.md, "Coupling").
# It is cases/elastic_baffle_fracture.yaml (paper section 3.3.4, Table 9, baffle 0.012 m
# thick) at a coarse resolution:
# fluid dp = 7.5 mm (the paper: 2 mm; 8 particles across the 0.06 m tank, two layers of
# MPS structural particles inside the baffle), PD dx = 4 mm (1.5 mm; 3 PD particles
# through the thickness, lattice origin shifted to fit the baffle); fluid step 5e-4 s (the
# paper 2.5e-4; CFL about 0.16 here) with 20 PD sub-steps of 2.5e-5 s (the stable PD step
# is 2e-4 s at this dx); critical stretch scaled to the coarse lattice (see material).
# With --set structures.0.material.critical_stretch=0.127 (Table 9 as printed) the baffle bends
# (tip 0.050 m at 0.235 s) but no bond breaks at this resolution.
# Open runs/default/fluid.pvd, walls.pvd and baffle.pvd in ParaView; colour the baffle by
# `damage` (0 intact, 1 all bonds broken) and the fluid by `pressure`.
# Finer: --set fluid.spacing=0.004 --set structures.0.spacing=2.0e-3 --set structures.0.origin=[0,0,0]
# or run cases/elastic_baffle_fracture.yaml (the paper's resolution).
name: default
description: Dam break breaking an elastic baffle (coarse MPS-PD with fracture and contact)
domain: {min: [-0.05, -0.05, -0.05], max: [0.64, 0.11, 0.5]}
gravity: [0, 0, -9.81]
time: {end: 0.32, dt: 5.0e-4}
output: {interval: 0.01, probe_interval: 2.5e-3}
fluid:
  spacing: 7.5e-3
  density: 1000
  viscosity: 8.9e-5
  regions:
    - box: {min: [0, 0, 0], max: [0.146, 0.06, 0.292]}
  walls:
    - tank: {min: [0, 0, 0], max: [0.584, 0.06, 0.438], open_top: true}
      layers: 3
  ppe: {gamma: 0.01, tolerance: 1.0e-6, preconditioner: twolevel}
  # As elastic_baffle_fracture.yaml: the thin surge over the dry floor is all free surface and
  # only the collision model keeps it apart; fluid-wall pairs (the baffle) keep 0.5 dp
  # (docs/mps.md, "Collision distance and thin sheets").
  collision: {distance: 0.8, wall_distance: 0.5}
  escape: remove
structures:
  - name: baffle
    model: osb
    spacing: 4.0e-3
    origin: [0.002, 0.002, 0]
    time_step: 2.5e-5
    material: {density: 2500, youngs_modulus: 1.0e6, poisson_ratio: 0.0,
               # s0 of Table 9 (0.127) scaled to the outer particle layer: with 3 particles through
               # the 12 mm thickness their centres lie 4 mm from the mid-plane, not 6 mm, so the
               # bending stretch they see at the clamp is 4/6 of the surface's: 0.127 * 4/6 = 0.085
               critical_stretch: 0.085, fracture_criterion: critical_stretch}
    shape: {box: {min: [0.286, 0.01, -0.012], max: [0.298, 0.05, 0.08]}}
    clamps:
      - region: {box: {min: [0.28, 0, -0.02], max: [0.31, 0.06, 0]}}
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
