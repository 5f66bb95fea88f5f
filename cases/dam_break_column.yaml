# Collapse of a water column (a = 0.146 m wide, 2a high) along a dry floor, in the
# 0.584 m tank of the paper's section 3.3.4 without the baffle; the surge front against
# Martin and Moyce (1952). Validation: validation/mps/column.py.
name: dam_break_column
description: Dam break of a 0.146 x 0.292 m column in a 0.584 m long, 0.06 m wide tank (MPS fluid)
domain: {min: [-0.05, -0.05, -0.05], max: [0.65, 0.11, 0.6]}
gravity: [0, 0, -9.81]
# Courant number 0.2, not the solver's default 0.5: at 0.5 (dt about 8e-4 s at dp 0.004) the
# run blows up at t = 0.0775 s (kinetic energy 0.5 -> 6 J within a few steps, particles at
# 230 m/s); at 0.2 it stays smooth (docs/mps.md, "Time step"). Koshizuka and Oka (1996) use 0.2.
time: {end: 0.3, cfl: 0.2, dt_max: 1.0e-3}
output: {interval: 0.05, probe_interval: 0.0025}
fluid:
  spacing: 0.004
  density: 1000
  viscosity: 8.9e-5          # the paper's Table 9 value
  regions:
    - box: {min: [0, 0, 0], max: [0.146, 0.06, 0.292]}
  walls:
    - tank: {min: [0, 0, 0], max: [0.584, 0.06, 0.32], open_top: true}
      layers: 3
  # Jacobi: with the two-level preconditioner (same tolerance) this run blew up at t = 0.105 s
  # (fluid kinetic energy 0.73 -> 7.9 J, particles thrown out of the tank; 2026-12-14 05:53 UTC),
  # with Jacobi it runs smoothly (docs/validation.md, "Column collapse").
  ppe: {gamma: 0.01, tolerance: 1.0e-5, preconditioner: jacobi}
  # Fluid-fluid collision distance 0.8 dp (solver default 0.5; fluid-wall pairs keep 0.5): the
  # thin surge along the dry floor is all free surface (p = 0), so only the collision model keeps
  # its particles apart; at 0.5 dp it packed to 2.9 n0 by t = 0.18 s and, in the 0.438 m tank at
  # a fixed 2.5e-4 s, to 20 n0 and blew up at the far wall at 0.399 s; at 0.8 dp it stays below
  # 1.2 n0 and smooth (docs/mps.md, "Collision distance and thin sheets").
  collision: {distance: 0.8, wall_distance: 0.5}
  escape: remove
probes:
  # The surge's leading edge (Martin and Moyce measured it on the floor): the farthest
  # particle with at least 4 others within 2 spacings, i.e. connected water, not a droplet
  # or a single particle shot ahead (docs/mps.md, "Probes").
  - {name: front, kind: front, body: fluid, axis: x, origin: 0.0, min_neighbours: 4}
  # For comparison: the farthest particle of all, and the connected front within 0.02 m
  # of the floor.
  - {name: front_lead, kind: front, body: fluid, axis: x, origin: 0.0}
  - {name: front_floor, kind: front, body: fluid, axis: x, origin: 0.0, min_neighbours: 4, max_height: 0.02}
