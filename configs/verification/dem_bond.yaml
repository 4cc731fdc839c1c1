# Verification: a parallel bond in tension breaks at its strength. Two touching spheres (r = 1 mm,
# rho = 2000 kg/m3: m = 8.37758e-6 kg, m_eff = m/2 = 4.18879e-6 kg) are bonded at the start and pulled
# apart at 0.4 m/s (+-0.2 m/s each), no gravity. The bond (radius_multiplier 1: radius 1 mm, area
# A = pi (1 mm)^2 = 3.14159e-6 m2) is a spring K = k_n A = 3141.59 N/m (k_n = 1e9 N/m3) in tension
# and breaks when its normal stress k_n delta reaches sigma_c = 1e4 Pa, at the opening
# delta_b = sigma_c / k_n = 1e-5 m (the motion's amplitude u0 / sqrt(K / m_eff) = 1.46e-5 m is larger).
# It has then taken K delta_b^2 / 2 of the relative motion's energy m_eff u0^2 / 2, and the pair
# separates at u = sqrt(u0^2 - K delta_b^2 / m_eff) = 0.291548 m/s: 0.728869 of u0.
# The bond breaks at t_b = asin(delta_b sqrt(K / m_eff) / u0) / sqrt(K / m_eff) = 2.754e-5 s; dt_max
# is t_b / 100. The test also runs t_b / 200 and t_b / 400: the error falls with the step (the bond
# breaks within a step of delta_b).
name: dem-bond
method: dem
dimension: 3
domain: {min: [-0.01, -0.01, -0.01], max: [0.01, 0.01, 0.01]}
dem:
  contacts:
    - {between: [paste, paste], law: parallel_bond, radius_multiplier: 1, normal_stiffness: 1e9, shear_stiffness: 1e9,
       tensile_strength: 1e4, shear_strength: 1e9, stiffness_radius: 0.001, bond_gap: 1e-9}
materials: {paste: {density: 2000}}
regions:
  - {material: paste, radius: 0.001, points: [[0, 0, 0]], velocity: [-0.2, 0, 0]}
  - {material: paste, radius: 0.001, points: [[0.002, 0, 0]], velocity: [0.2, 0, 0]}
time: {end: 1e-4, dt_max: 2.7536853e-7}
output: {vtk: false}
probes:
  - {type: separation, name: bond, particle: 0, other: 1, reference_speed_ratio: 0.7288689869}
