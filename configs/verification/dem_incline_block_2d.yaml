# Verification (2), discs: a clump of two discs (r = 1.5 mm, side by side, unit thickness) on a floor
# inclined at tan(alpha) = 0.36 = 1.2 f (f = 0.3) slides: a = g (sin(alpha) - f cos(alpha)) =
# 0.5538063306 m/s2 along x (gravity tilted instead of the floor, |g| = 9.81 m/s2). The clump
# cannot roll: the floor's friction turns it against the pair of contacts, whose normal forces
# take the couple. A disc of unit thickness weighs 500 times a sphere of the same radius, so the
# stiffnesses are 500 times those of the 3D block (1e6 N/m): the same overlap per weight. The probe
# measures the mean acceleration over 0.03..0.06 s, after the contacts have settled.
name: dem-incline-block-2d
method: dem
dimension: 2
domain: {min: [-0.5, -0.01], max: [0.5, 0.02]}
gravity: [3.322837984, -9.230105510]
dem:
  clumps: {law: clump, members: [[0, 1]]}
  walls:
    floor: {plane: {point: [0, 0], normal: [0, 1]}, law: linear, normal_stiffness: 1e6, shear_stiffness: 285714.2857, friction: 0.3, normal_damping: 0.7, shear_damping: 0.3}
materials:
  grains: {density: 2088, law: linear, normal_stiffness: 1e6, shear_stiffness: 285714.2857, friction: 0.3, normal_damping: 0.7, shear_damping: 0.3}
regions:
  - {material: grains, radius: 0.0015, points: [[0, 0.0015001], [0.003, 0.0015001]]}
time: {end: 0.06}
output: {vtk: false, probe_interval: 0.001}
probes:
  - {type: acceleration, name: block, particles: [0, 1], axis: x, from: 0.03, to: 0.06, reference: 0.5538063306}
