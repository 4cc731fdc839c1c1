# Verification (4): a torque-free rigid clump keeps its angular momentum and kinetic energy. An L
# of three unequal spheres (r = 1.5, 1.0, 1.2 mm; three distinct principal moments) drifts at
# 0.1 m/s, spun at (300, 200, 100) rad/s about no principal axis, so it tumbles: no gravity, no
# contact, nothing acts on it, and L (about the centre of mass), E and the clump's shape are
# constants of the motion. 10^4 steps (time.max_steps; dt = 0.2 sqrt(m_min / k) = 1.87e-5 s,
# about 9 turns).
name: dem-clump-rotor
method: dem
dimension: 3
domain: {min: [-1, -1, -1], max: [1, 1, 1]}
gravity: [0, 0, 0]
dem:
  clumps: {law: clump, members: [[0, 1, 2]]}
materials:
  grains: {density: 2088, law: linear, normal_stiffness: 2000, shear_stiffness: 571, friction: 0.2}
regions:
  - {material: grains, radius: 0.0015, points: [[0, 0, 0]], angular_velocity: [300, 200, 100], velocity: [0.1, 0, 0]}
  - {material: grains, radius: 0.0010, points: [[0.0025, 0, 0]], angular_velocity: [300, 200, 100], velocity: [0.1, 0, 0]}
  - {material: grains, radius: 0.0012, points: [[0, 0.0027, 0.0004]], angular_velocity: [300, 200, 100], velocity: [0.1, 0, 0]}
time: {end: 1, max_steps: 10000}
output: {vtk: false, probe_interval: 0.001}
probes:
  - {type: conservation, name: clump}
