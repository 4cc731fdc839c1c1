name: lflow_draft
description: L-flow draft
method: sph
dimension: 2
domain: {min: [-0.03, -0.03], max: [0.83, 0.6]}
gravity: [0, -9.81]
sph:
  spacing: 0.005
  sound_speed: 16
  artificial_viscosity: 0.05
  viscosity: implicit
materials:
  mortar: {law: regularized_bingham, density: 2158, yield_stress: 379, plastic_viscosity: 560, beta: "1 s"}
boundaries:
  box: {viscous: no_slip}
  gate: {viscous: no_slip, motion: [{until: 2.5, velocity: [0, 0.1]}]}
regions:
  - {name: mortar, material: mortar, box: {min: [0, 0], max: [0.1, 0.25]}, offset: [0.5, 0.5], pressure: hydrostatic}
  - {name: box, boundary: box, walls: {min: [0, 0], max: [0.8, 0.5], sides: [x-, x+, y-]}, offset: [0.5, 0.5]}
  - {name: gate, boundary: gate, box: {min: [0.1, 0], max: [0.115, 0.27]}, offset: [0.5, 0.5]}
time: {end: 6}
output: {vtk_interval: 0.5, probe_interval: 0.05}
probes:
  - {type: front, name: front, axis: x, origin: 0.1}
