# Particles pushed by a moving gate at its full speed (docs/stability.md): a 0.3 m x 0.2 m block of
# water rests against the left wall of a tank; a gate, three layers of boundary particles as high
# as 0.4 m, starts at once (no ramp) at V = 1 m/s towards the wall, pushes the block for 0.1 s (to
# 0.2 m wide, 0.3 m high), then stops. The impulsive start sends a pressure wave of rho c0 V into
# the block: a density jump V / c0 = 5 %, on top of the hydrostatic g H / c0^2 = 0.7 %. No fluid
# particle may pass the gate: the motion probe's max_x stays below the gate's face.
name: gate_push
description: water block pushed by a gate starting at 1 m/s, c0 = 20 m/s
method: sph
dimension: 2
domain: {min: [-0.1, -0.1], max: [0.7, 0.6]}
gravity: [0, -9.81]
sph:
  spacing: 0.02
  sound_speed: 20          # c0^2 >= g H / delta with H = 0.3 m (pushed), delta = 0.01
  artificial_viscosity: 0.1
materials:
  water: {law: newtonian, density: 1000, viscosity: 0}
boundaries:
  tank: {}
  gate: {motion: [{until: 0.1, velocity: [-1, 0]}]}
regions:
  - {name: block, material: water, box: {min: [0, 0], max: [0.3, 0.2]}, offset: [0.5, 0.5], pressure: hydrostatic}
  - {name: tank, boundary: tank, walls: {min: [0, 0], max: [0.6, 0.5], sides: [x-, y-]}, offset: [0.5, 0.5]}
  - {name: gate, boundary: gate, box: {min: [0.3, 0], max: [0.36, 0.4]}, offset: [0.5, 0.5]}
time: {end: 0.5}
output: {vtk_interval: 0.05, probe_interval: 0.005}
probes:
  - {type: motion, name: motion}
