# Verification (1): normal impact of two spheres against the damped linear spring. Two spheres
# (r = 1.5 mm, rho = 2088 kg/m3: m = 2.95184e-5 kg, m_eff = m/2 = 1.47592e-5 kg) approach head on
# at +-0.05 m/s across a gap of 0.02 mm, no gravity, no friction. The `linear` law's normal force
# is k d + c d' with c = 2 C_n sqrt(k m_eff): the overlap is a damped oscillator,
# w_n = sqrt(k / m_eff) = 11640.8 rad/s (k = 2000 N/m), and the contact lasts half its period,
#   t_c = pi / (w_n sqrt(1 - C_n^2)) = 2.829083e-4 s  (C_n = 0.3),
# leaving at e = exp(-pi C_n / sqrt(1 - C_n^2)) = 0.3723261 of the approach speed.
# 40 steps per contact: dt_max = t_c / 40. The test (tests/verification/test_dem_verification.cpp)
# runs it for C_n = 0, 0.1, 0.3, 0.6 and 10-80 steps per contact with --set (the damping, dt_max,
# the references, the second sphere's start, which sets where in a step the contact begins).
name: dem-impact
method: dem
dimension: 3
domain: {min: [-0.01, -0.01, -0.01], max: [0.01, 0.01, 0.01]}
dem:
  safety_factor: 1   # the step is dt_max: the critical step sqrt(m/k) = 1.2e-4 s is larger
  combine: per_pair
  contacts:
    - {between: [grains, grains], law: linear, normal_stiffness: 2000, shear_stiffness: 0, friction: 0, normal_damping: 0.3}
materials: {grains: {density: 2088}}
regions:
  - {material: grains, radius: 0.0015, points: [[0, 0, 0]], velocity: [0.05, 0, 0]}
  - {material: grains, radius: 0.0015, points: [[0.00302, 0, 0]], velocity: [-0.05, 0, 0]}
time: {end: 0.001, dt_max: 7.0727064e-6}
output: {vtk: false}
probes:
  - {type: impact, name: impact, particle: 0, other: 1, reference_restitution: 0.3723261049, reference_duration: 2.829082559e-4}
