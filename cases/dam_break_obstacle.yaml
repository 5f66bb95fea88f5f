# SPHERIC test 2 (Kleefsman et al. 2005) / paper section 3.1, Table 1: a dam break on a
# box obstacle. Geometry and gauges from the header of
# shared/data/reference/a_kleefsman_spheric2_full.csv (x from the wall behind the box).
# P5-P8 on the box top are placed 0.021/0.061/0.101/0.141 m behind the front edge
# (mirroring P1-P4; the data file does not give them). Table 1 spacings: 0.05 (default),
# 0.025, 0.0183 m: `--set fluid.spacing=0.025`. Validation: validation/mps/spheric2.py.
name: dam_break_obstacle
description: SPHERIC-2 dam break on a box obstacle, 3.22 x 1 x 1 m tank (MPS fluid)
domain: {min: [-0.2, -0.2, -0.2], max: [3.42, 1.2, 1.2]}
gravity: [0, 0, -9.81]
time: {end: 2.0, dt: 5.0e-4}
output: {interval: 0.1, probe_interval: 0.002}
fluid:
  spacing: 0.05
  density: 1000
  viscosity: 8.9e-5          # Table 1
  regions:
    - box: {min: [1.992, 0, 0], max: [3.22, 1, 0.55]}
  walls:
    - tank: {min: [0, 0, 0], max: [3.22, 1, 1], open_top: false}
      layers: 3
    - box: {min: [0.6635, 0.2955, 0], max: [0.8245, 0.6985, 0.161]}
      layers: 3
  # coarse_interval 4: the two-level preconditioner's coarse factor is built every 4th step and
  # kept between (docs/mps.md, "PPE"): 8.7 PPE iterations a step instead of 8.3, 2 s less of 48 s
  # on the benchmark (docs/performance.md, session 12); the solver's default is 1 (the coupled
  # default case took 6 % more iterations with 4 and was no faster).
  ppe: {gamma: 0.01, tolerance: 1.0e-4, preconditioner: twolevel, coarse_interval: 4, max_iterations: 1000}
  escape: remove
probes:
  - {name: P1, kind: field, body: fluid, field: pressure, at: [0.8245, 0.497, 0.021]}
  - {name: P2, kind: field, body: fluid, field: pressure, at: [0.8245, 0.497, 0.061]}
  - {name: P3, kind: field, body: fluid, field: pressure, at: [0.8245, 0.497, 0.101]}
  - {name: P4, kind: field, body: fluid, field: pressure, at: [0.8245, 0.497, 0.141]}
  - {name: P5, kind: field, body: fluid, field: pressure, at: [0.8035, 0.497, 0.161]}
  - {name: P6, kind: field, body: fluid, field: pressure, at: [0.7635, 0.497, 0.161]}
  - {name: P7, kind: field, body: fluid, field: pressure, at: [0.7235, 0.497, 0.161]}
  - {name: P8, kind: field, body: fluid, field: pressure, at: [0.6835, 0.497, 0.161]}
  # P1 as the pressure the water exerts on the box face (the wall particles' PPE pressure, as
  # a flush-mounted transducer sees it; a thin surge on the face is all free surface, p = 0,
  # in the fluid). Radius 0.06 m: at dp 0.05 the face's first wall layer is at x = 0.775 (the
  # lattice points lie at (i + 1/2) dp), 0.05 m behind the gauge; the floor's stays outside.
  # At finer dp the radius also reaches the floor's wall particles next to the face.
  - {name: P1_wall, kind: field, body: walls, field: pressure, at: [0.8245, 0.497, 0.021], radius: 0.06}
  - {name: H1, kind: height, body: fluid, at: [1.488, 0.5]}
  - {name: H2, kind: height, body: fluid, at: [0.992, 0.5]}
  - {name: H3, kind: height, body: fluid, at: [0.496, 0.5]}
  - {name: H4, kind: height, body: fluid, at: [2.638, 0.5]}
