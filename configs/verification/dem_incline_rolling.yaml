# Verification: rolling resistance (`linear_rolling`). A sphere on an incline holds still up to
# tan(alpha) = mu_r and rolls beyond it. The incline is the floor z = 0 under gravity tilted by
# alpha in the x-z plane, g = 9.81 (sin a, 0, -cos a). At rest the rolling moment balances the
# friction force's moment about the centre: F_t r = M_r with F_t = m g sin(alpha), and
# M_r <= mu_r r N (r the effective radius against a wall) holds while tan(alpha) <= mu_r. Rolling
# without slipping, M_r = mu_r r N and I = 2/5 m r^2 give
#   a = g (sin(alpha) - mu_r cos(alpha)) / (1 + I / m r^2) = 5/7 g (sin(alpha) - mu_r cos(alpha)),
# which needs F_t = m (g sin(alpha) - a) <= f N. Here mu_r = 0.05, f = 0.2 and tan(alpha) = 0.1:
# sin = 0.0995037, cos = 0.995037, a = 0.3486184 m/s^2, spin rate a / r = 232.4123 rad/s^2
# (r = 1.5 mm). The probe measures over 0.03-0.06 s, after the landing; the test also runs
# tan(alpha) = 0.025, 0.045 (held: a = 0), 0.075 and 0.2 with --set gravity.0/gravity.2 and the references.
name: dem-incline-rolling
method: dem
dimension: 3
domain: {min: [-0.5, -0.01, -0.01], max: [0.5, 0.01, 0.01]}
gravity: [0.9761314836, 0, -9.761314836]
dem:
  walls:
    floor: {plane: {point: [0, 0, 0], normal: [0, 0, 1]}, law: linear_rolling, normal_stiffness: 2000, shear_stiffness: 571.4285714,
            friction: 0.2, rolling_friction: 0.05, normal_damping: 0.7, shear_damping: 0.3}
materials:
  grains: {density: 2088, law: linear_rolling, normal_stiffness: 2000, shear_stiffness: 571.4285714, friction: 0.2,
           rolling_friction: 0.05, normal_damping: 0.7, shear_damping: 0.3}
regions:
  - {material: grains, radius: 0.0015, points: [[0, 0, 0.0015001]]}
time: {end: 0.06}
output: {vtk: false, probe_interval: 0.001}
probes:
  - {type: acceleration, name: sphere, particles: [0], axis: x, from: 0.03, to: 0.06, spin_axis: y, wall: floor,
     reference: 0.3486184, reference_spin: 232.4123}
