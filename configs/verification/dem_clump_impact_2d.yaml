# Verification (4), discs: the inertia of a 2D clump, from an off-centre impact. A dumbbell clump of
# two equal discs (r = 1 mm, unit thickness, rho = 2000 kg/m3: m = rho pi r^2 each) at rest, centres
# (0, 0) and (2r, 0): mass M = 2m, centre (r, 0), I_z = 2 (m r^2 / 2) + 2 m r^2 = 3 m r^2. A free disc of
# the same size moving at u = 0.1 m/s along +y hits the end disc head on (lever arm b = r about the
# clump's centre). The contact is frictionless and undamped (e = 1): with 1/m_c = 1/M + b^2/I_z =
# 5/(6m) the impulse is J = 2u / (1/m + 1/m_c) = 12/11 m u, so the clump leaves at V = J/M = 6/11 u =
# 0.0545455 m/s spinning at w = J b / I_z = 4/11 u/r = 36.3636 rad/s (anticlockwise). The probe's mean
# accelerations over 0..0.02 s are V / 0.02 = 2.727273 m/s2 and w / 0.02 = 1818.182 rad/s2. The clump
# turns 0.02 rad while the contact lasts (about 0.6 ms), which moves the lever arm by O(1e-4); dt_max
# = 1e-5 s gives about 60 steps per contact.
name: dem-clump-impact-2d
method: dem
dimension: 2
domain: {min: [-0.02, -0.02], max: [0.02, 0.02]}
gravity: [0, 0]
dem:
  clumps: {law: clump, members: [[0, 1]]}
materials:
  grains: {density: 2000, law: linear, normal_stiffness: 1e5, shear_stiffness: 1e5, friction: 0, normal_damping: 0}
regions:
  - {material: grains, radius: 0.001, points: [[0, 0], [0.002, 0]]}
  - {material: grains, radius: 0.001, points: [[0.002, -0.003]], velocity: [0, 0.1]}
time: {end: 0.02, dt_max: 1e-5}
output: {vtk: false, probe_interval: 0}
probes:
  - {type: acceleration, name: clump, particles: [0, 1], axis: y, spin_axis: z, from: 0, to: 0.02,
     reference: 2.727272727, reference_spin: 1818.181818}
