# A single isolated particle (docs/stability.md): no neighbour, so its velocity gradient, its
# density rate and its row of the implicit viscous system hold nothing but itself. A stiff
# Papanastasiou paste (mu_max = 1e5 Pa.s at rest) with implicit viscosity: the particle must fall
# freely, y = y0 - g t^2 / 2 (the predictor-corrector is exact for a constant acceleration), keep
# rho0 and finite values. An empty region: --set regions.0.box.max.0=0.004 (smaller than the
# spacing) must be refused with the region's name and place.
name: single_particle
description: one isolated particle of stiff paste falling freely for 0.5 s, implicit viscosity
method: sph
dimension: 2
domain: {min: [-0.1, -1.5], max: [0.1, 0.1]}
gravity: [0, -9.81]
sph:
  spacing: 0.01
  sound_speed: 10
  artificial_viscosity: 0.1
  viscosity: implicit
materials:
  paste: {law: regularized_bingham, density: 2000, yield_stress: 100, plastic_viscosity: 10, beta: "1000 s"}
regions:
  - {name: drop, material: paste, box: {min: [0, 0], max: [0.01, 0.01]}, offset: [0.5, 0.5]}
time: {end: 0.5}
output: {vtk_interval: 0.1, probe_interval: 0.01}
probes:
  - {type: motion, name: motion, reference: free_fall}
