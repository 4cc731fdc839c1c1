# Sound speed at 10x and 0.3x the Morris et al. choice (docs/stability.md): a 0.25 m x 0.25 m column
# of water at rest in a tank, starting from the hydrostatic density. The scene's c0 = 16 m/s is
# the Morris et al. (1997) choice for a 0.25 m column, c0^2 >= g L / delta with delta = 1 %: the hydrostatic
# density variation g L / c0^2 is 0.93 %. --set sph.sound_speed=160 (10x: 100 times stiffer, 10
# times smaller step, g L / c0^2 = 1e-4) or 4.8 (0.3x: cfsim warns, g L / c0^2 = 10 %).
name: still_column
description: hydrostatic column 0.25 m, c0 = 16 m/s (Morris et al., delta = 1 %)
method: sph
dimension: 2
domain: {min: [-0.1, -0.1], max: [0.35, 0.45]}
gravity: [0, -9.81]
sph:
  spacing: 0.025
  sound_speed: 16
  artificial_viscosity: 0.1
materials:
  water: {law: newtonian, density: 1000, viscosity: 0}
boundaries:
  tank: {}
regions:
  - {name: column, material: water, box: {min: [0, 0], max: [0.25, 0.25]}, offset: [0.5, 0.5], pressure: hydrostatic}
  - {name: tank, boundary: tank, walls: {min: [0, 0], max: [0.25, 0.35], sides: [x-, x+, y-]}, offset: [0.5, 0.5]}
time: {end: 1.0}
output: {vtk_interval: 0.5, probe_interval: 0.01}
probes:
  - {type: hydrostatic, name: hydrostatic, settle: 0.3}
  - {type: motion, name: motion}
