# Verification (1): normal impact of a sphere on a plane wall against the damped linear spring.
# One sphere (r = 1.5 mm, rho = 2088 kg/m3: m = m_eff = 2.95184e-5 kg) falls at 0.05 m/s onto the
# floor from a gap of 0.02 mm, no gravity, no friction. With the `linear` law, k = 2000 N/m and
# c = 2 C_n sqrt(k m_eff): w_n = sqrt(k / m) = 8231.30 rad/s,
#   t_c = pi / (w_n sqrt(1 - C_n^2)) = 4.000927e-4 s  (C_n = 0.3),
#   e = exp(-pi C_n / sqrt(1 - C_n^2)) = 0.3723261.
# 40 steps per contact: dt_max = t_c / 40. The test sweeps C_n and the steps per contact as for
# dem_impact.yaml.
name: dem-impact-wall
method: dem
dimension: 3
domain: {min: [-0.01, -0.01, -0.01], max: [0.01, 0.01, 0.01]}
dem:
  safety_factor: 1
  combine: per_pair
  walls:
    floor: {plane: {point: [0, 0, 0], normal: [0, 0, 1]}}
  contacts:
    - {between: [grains, grains], law: linear, normal_stiffness: 2000, shear_stiffness: 0, friction: 0, normal_damping: 0.3}
    - {between: [grains, floor], law: linear, normal_stiffness: 2000, shear_stiffness: 0, friction: 0, normal_damping: 0.3}
materials: {grains: {density: 2088}}
regions:
  - {material: grains, radius: 0.0015, points: [[0, 0, 0.00152]], velocity: [0, 0, -0.05]}
time: {end: 0.0012, dt_max: 1.0002317e-5}
output: {vtk: false}
probes:
  - {type: impact, name: impact, particle: 0, wall: floor, reference_restitution: 0.3723261049, reference_duration: 4.000926923e-4}
