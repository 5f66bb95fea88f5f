# Still water 0.3 m deep in a closed 0.2 x 0.2 m tank: after the start-up transient the
# pressure is hydrostatic, p = rho g (h - z). Validation: validation/mps/hydrostatic.py.
name: hydrostatic_tank
description: Still water 0.3 m deep in a closed 0.2 x 0.2 x 0.4 m tank (MPS fluid)
domain: {min: [-0.05, -0.05, -0.05], max: [0.25, 0.25, 0.45]}
gravity: [0, 0, -9.81]
time: {end: 1.5, cfl: 0.5, dt_max: 2.0e-3}
output: {interval: 0.1, probe_interval: 0.004}
fluid:
  spacing: 0.01
  density: 1000
  viscosity: 8.9e-4
  regions:
    - box: {min: [0, 0, 0], max: [0.2, 0.2, 0.3]}
  walls:
    - tank: {min: [0, 0, 0], max: [0.2, 0.2, 0.4], open_top: false}
      layers: 3
  # Jacobi, not twolevel: on this small case the two-level preconditioner saves 10 % of CPU, and the
  # late part of the run (t > 0.5 s, clumps flagged as surface) amplifies round-off-level
  # differences: p_bottom over t >= 0.3 s is -1.9 % with jacobi, -5.2 % with twolevel (both solved
  # to 1e-6; docs/validation.md, "Still water in a tank").
  ppe: {gamma: 0.01, tolerance: 1.0e-6, preconditioner: jacobi}
  # Fluid-fluid collision distance 0.8 dp (solver default 0.5): at 0.5 the free surface's corners
  # pack into clumps from about 0.2 s (n up to 12 n0 by 0.8 s) that sink through the water, and the
  # tank collapses between 0.62 and 0.97 s (particles leave through the floor) with every variant
  # tried (gradient, dt, gamma, clamp, wall pressure); at 0.8 it stays still to 2 s (docs/mps.md,
  # "Collision distance and thin sheets"). End 1.5 s: the average is taken over the second half.
  collision: {distance: 0.8, wall_distance: 0.5}
  escape: stop
probes:
  - {name: p_bottom, kind: field, body: fluid, field: pressure, at: [0.1, 0.1, 0.02]}
  - {name: p_mid, kind: field, body: fluid, field: pressure, at: [0.1, 0.1, 0.15]}
  # More depths: is the pressure linear in depth (validation/mps/report.py)?
  - {name: p_z0.06, kind: field, body: fluid, field: pressure, at: [0.1, 0.1, 0.06]}
  - {name: p_z0.10, kind: field, body: fluid, field: pressure, at: [0.1, 0.1, 0.10]}
  - {name: p_z0.20, kind: field, body: fluid, field: pressure, at: [0.1, 0.1, 0.20]}
  - {name: p_z0.25, kind: field, body: fluid, field: pressure, at: [0.1, 0.1, 0.25]}
  - {name: H_centre, kind: height, body: fluid, at: [0.1, 0.1]}
