# Verification (2): a sphere on an incline rolls without slipping up to tan(alpha) = 3.5 f. The
# incline is the floor z = 0 under gravity tilted by alpha in the x-z plane: g = 9.81 (sin a, 0,
# -cos a). A solid sphere (I = 2/5 m r^2) rolling without slipping accelerates at
#   a = g sin(alpha) / (1 + I / m r^2) = 5/7 g sin(alpha),
# which needs a friction force 2/7 m g sin(alpha) <= f m g cos(alpha), i.e. tan(alpha) <= 3.5 f.
# Beyond, it slides at a = g (sin(alpha) - f cos(alpha)) and spins up at 5/2 f g cos(alpha) / r.
# Here f = 0.2 and tan(alpha) = 0.35 (half the limit): sin = 0.330350, cos = 0.943858,
# a = 2.314813 m/s2, and rolling makes the spin's rate a / r = 1543.21 rad/s2 (r = 1.5 mm).
# The probe measures over 0.03-0.06 s, after the landing; the test also runs tan(alpha) = 0.63
# (rolls) and 0.84, 1.4 (slips) with --set gravity.0/gravity.2 and the references.
name: dem-incline
method: dem
dimension: 3
domain: {min: [-0.5, -0.01, -0.01], max: [0.5, 0.01, 0.01]}
gravity: [3.240737667, 0, -9.259250476]
dem:
  walls:
    floor: {plane: {point: [0, 0, 0], normal: [0, 0, 1]}, law: linear, normal_stiffness: 2000, shear_stiffness: 571.4285714, friction: 0.2, normal_damping: 0.7, shear_damping: 0.3}
materials:
  grains: {density: 2088, law: linear, normal_stiffness: 2000, shear_stiffness: 571.4285714, friction: 0.2, normal_damping: 0.7, shear_damping: 0.3}
regions:
  - {material: grains, radius: 0.0015, points: [[0, 0, 0.0015001]]}
time: {end: 0.06}
output: {vtk: false, probe_interval: 0.001}
probes:
  - {type: acceleration, name: sphere, particles: [0], axis: x, from: 0.03, to: 0.06, spin_axis: y, wall: floor,
     reference: 2.314812619, reference_spin: 1543.208413}
