# The still-water column in 3D: 0.2 m x 0.2 m x 0.3 m of water at rest in a closed-bottom tank.
# Pressure against rho0 g depth, density error, free-surface drift. Resolution: --set sph.spacing=...
name: still_water_3d
description: hydrostatic column in 3D, c0 = 10 sqrt(g H)
method: sph
dimension: 3
domain: {min: [-0.1, -0.1, -0.1], max: [0.3, 0.3, 0.5]}
gravity: [0, 0, -9.81]
sph:
  spacing: 0.025
  sound_speed: 17.2
  artificial_viscosity: 0.1
materials:
  water: {law: newtonian, density: 1000, viscosity: 0}
boundaries:
  tank: {}
regions:
  - {name: column, material: water, box: {min: [0, 0, 0], max: [0.2, 0.2, 0.3]}, offset: [0.5, 0.5, 0.5], pressure: hydrostatic}
  - {name: tank, boundary: tank, walls: {min: [0, 0, 0], max: [0.2, 0.2, 0.4], sides: [x-, x+, y-, y+, z-]}, offset: [0.5, 0.5, 0.5]}
time: {end: 1.0}
output: {vtk_interval: 0.5, probe_interval: 0.01}
probes:
  - {type: hydrostatic, name: hydrostatic, settle: 0.3}
