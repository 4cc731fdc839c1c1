# A column of water at rest in a closed-bottom tank: the pressure must match rho0 g depth, the
# density error stay below 1 % and the free surface not drift over 2 s. Starts from the
# hydrostatic density. Resolution: --set sph.spacing=...
name: still_water_2d
description: hydrostatic column, 0.5 m x 0.5 m, c0 = 10 sqrt(g H)
method: sph
dimension: 2
domain: {min: [-0.1, -0.1], max: [0.6, 0.8]}
gravity: [0, -9.81]
sph:
  spacing: 0.02
  sound_speed: 22.1
  artificial_viscosity: 0.1
materials:
  water: {law: newtonian, density: 1000, viscosity: 0}
boundaries:
  tank: {}
regions:
  - {name: column, material: water, box: {min: [0, 0], max: [0.5, 0.5]}, offset: [0.5, 0.5], pressure: hydrostatic}
  - {name: tank, boundary: tank, walls: {min: [0, 0], max: [0.5, 0.7], sides: [x-, x+, y-]}, offset: [0.5, 0.5]}
time: {end: 2.0}
output: {vtk_interval: 0.5, probe_interval: 0.01}
probes:
  - {type: hydrostatic, name: hydrostatic, settle: 0.5}
variants:
  # The implicit pressure solver (docs/scenes.md): the step is no longer the acoustic one.
  implicit: {"sph.pressure": implicit}
