# Dam break on a hanging elastic plate (paper section 3.3.3, Table 8; experiment of Yilmaz
# et al. 2021). A 0.1 x 0.05 x 0.2 m water column (x, y, z) at the left end of a 1.58 x
# 0.05 x 0.3 m tank collapses onto a plate 0.007 m thick (x), 0.05 m wide and 0.125 m
# high hanging from a rigid wall 0.8 m from the left wall (clamped over 0.007 m inside
# it); the plate's free end is 0.025 m above the floor.
# Probes along the plate (x displacement of the material point on the plate's mid-plane
# at the centre of its width): u_tip (free end, z = 0.025 m), u_1 (z = 0.05), u_2
# (z = 0.075), u_3 (z = 0.1). The experiment's probe heights are not given in the text.
# Parameters: Table 8 (MPS dp 1.75e-3 m, dt 2.5e-4 s, rho 1000, viscosity 8.9e-5; PD rho
# 1250, E 4.0e6 Pa, nu 0.4, dx 1.167e-3 m (dp/dx = 1.5), dt 5e-6 s).
# At the paper's spacing this is 0.8 million fluid particles. Coarser for a quick look:
#   --set fluid.spacing=0.005 --set structures.0.spacing=1.75e-3
name: hanging_plate
description: Dam break on a hanging elastic plate (Yilmaz et al. 2021; MPS-PD, Table 8)
domain: {min: [-0.05, -0.05, -0.05], max: [1.63, 0.1, 0.4]}
gravity: [0, 0, -9.81]
time: {end: 1.0, dt: 2.5e-4}
output: {interval: 0.02, probe_interval: 2.5e-3}
fluid:
  spacing: 1.75e-3
  density: 1000
  viscosity: 8.9e-5
  regions:
    - box: {min: [0, 0, 0], max: [0.1, 0.05, 0.2]}
  walls:
    - tank: {min: [0, 0, 0], max: [1.58, 0.05, 0.3], open_top: true}
      layers: 3
    # the rigid wall the plate hangs from
    - {box: {min: [0.8, 0, 0.15], max: [0.807, 0.05, 0.3]}, layers: 3}
  ppe: {gamma: 0.01, tolerance: 1.0e-6, preconditioner: jacobi}
  escape: remove
structures:
  - name: plate
    model: osb
    spacing: 1.167e-3
    time_step: 5.0e-6
    material: {density: 1250, youngs_modulus: 4.0e6, poisson_ratio: 0.4, fracture_criterion: none}
    shape: {box: {min: [0.8, 0, 0.025], max: [0.807, 0.05, 0.157]}}
    clamps:
      - region: {box: {min: [0.79, -0.01, 0.15], max: [0.82, 0.06, 0.2]}}
coupling:
  method: kfbi
  radius: 2
probes:
  - {name: u_tip, kind: displacement, body: plate, component: x, at: [0.8035, 0.025, 0.025]}
  - {name: u_1, kind: displacement, body: plate, component: x, at: [0.8035, 0.025, 0.05]}
  - {name: u_2, kind: displacement, body: plate, component: x, at: [0.8035, 0.025, 0.075]}
  - {name: u_3, kind: displacement, body: plate, component: x, at: [0.8035, 0.025, 0.1]}
