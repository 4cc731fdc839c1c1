# Verification (4), discs: a torque-free rigid clump of three unequal discs (r = 1.5, 1.0, 1.2 mm, unit
# thickness) drifts at 0.1 m/s and spins at 300 rad/s about z: no gravity, no contact, nothing acts on
# it, so its angular momentum (about the centre of mass), its kinetic energy and its shape are
# constants of the motion. 10^4 steps (dt = 0.2 sqrt(m_min / k) = 5.1e-4 s, about 245 turns).
name: dem-clump-rotor-2d
method: dem
dimension: 2
domain: {min: [-1, -1], max: [1, 1]}
gravity: [0, 0]
dem:
  clumps: {law: clump, members: [[0, 1, 2]]}
materials:
  grains: {density: 2088, law: linear, normal_stiffness: 2000, shear_stiffness: 571, friction: 0.2}
regions:
  - {material: grains, radius: 0.0015, points: [[0, 0]], angular_velocity: [300], velocity: [0.1, 0]}
  - {material: grains, radius: 0.0010, points: [[0.0025, 0]], angular_velocity: [300], velocity: [0.1, 0]}
  - {material: grains, radius: 0.0012, points: [[0, 0.0027]], angular_velocity: [300], velocity: [0.1, 0]}
time: {end: 10, max_steps: 10000}
output: {vtk: false, probe_interval: 0.001}
probes:
  - {type: conservation, name: clump}
