# Verification (2): a clump block on an incline sticks below tan(alpha) = f and slides above it.
# A flat rigid clump of 2 x 2 spheres (r = 1.5 mm, touching) rests on the floor z = 0 under
# gravity tilted by alpha in the x-z plane, g = 9.81 (sin a, 0, -cos a), friction f = 0.3 with
# the floor. Four contacts on a flat base: no tipping, the block slides as a point mass,
#   a = g (sin(alpha) - f cos(alpha)) when tan(alpha) > f, and 0 (it sticks) below.
# Here tan(alpha) = 1.2 f = 0.36: sin = 0.338720, cos = 0.940887, a = 0.5538063 m/s2.
# The probe measures the block's centre of mass over 0.03-0.06 s; the test also runs tan(alpha) =
# 2 f (a = 2.523596) and 0.8 f (sticks: reference 0, the error is then |a| / |g|).
name: dem-incline-block
method: dem
dimension: 3
domain: {min: [-0.5, -0.02, -0.01], max: [0.5, 0.02, 0.02]}
gravity: [3.322837984, 0, -9.230105510]
dem:
  clumps: {law: clump, members: [[0, 1, 2, 3]]}
  walls:
    floor: {plane: {point: [0, 0, 0], normal: [0, 0, 1]}, law: linear, normal_stiffness: 2000, shear_stiffness: 571.4285714, friction: 0.3, normal_damping: 0.7, shear_damping: 0.3}
materials:
  grains: {density: 2088, law: linear, normal_stiffness: 2000, shear_stiffness: 571.4285714, friction: 0.3, normal_damping: 0.7, shear_damping: 0.3}
regions:
  - {material: grains, radius: 0.0015, points: [[0, 0, 0.0015001], [0.003, 0, 0.0015001], [0, 0.003, 0.0015001], [0.003, 0.003, 0.0015001]]}
time: {end: 0.06}
output: {vtk: false, probe_interval: 0.001}
probes:
  - {type: acceleration, name: block, particles: [0, 1, 2, 3], axis: x, from: 0.03, to: 0.06, reference: 0.5538063306}
