# 2D dam break, exactly the benchmark scene shared/bench/peers/sph/SCENE.md: a 1 m x 2 m water
# column against the left wall of a 4 m tank, released at t = 0. Surge front against Martin & Moyce
# (1952). Resolution: --set sph.spacing=0.01 (the fine benchmark size).
name: dam_break_2d
description: WCSPH dam break, H/L = 2, c0 = 10 sqrt(2 g H), alpha = 0.1, to t = 1 s
method: sph
dimension: 2
domain: {min: [-0.2, -0.2], max: [4.2, 4.5]}
gravity: [0, -9.81]
sph:
  spacing: 0.02
  smoothing_ratio: 1.3
  sound_speed: 62.64
  artificial_viscosity: 0.1
  cfl: 0.3
materials:
  water: {law: newtonian, density: 1000, viscosity: 0}
boundaries:
  tank: {}
regions:
  # Fluid from one spacing off each wall up to L = 1, H = 2, on the lattice x = k dx.
  - {name: column, material: water, box: {min: ["0.02", "0.02"], max: [1.0, 2.0]}, pressure: hydrostatic}
  - {name: tank, boundary: tank, walls: {min: [0, 0], max: [4.0, 4.0], sides: [x-, x+, y-], layers: auto}}
time: {end: 1.0}
output: {vtk_interval: 0.1, probe_interval: 0.005}
probes:
  - {type: front, name: front, axis: x, origin: 0, reference: martin_moyce, column_width: 1.0}
