# Verification: a parallel bond in shear breaks at its strength. Two touching spheres (r = 1 mm,
# rho = 2000 kg/m3: m = 8.37758e-6 kg, I = 0.4 m r^2) side by side on x slide past each other at
# u0 = 0.4 m/s along y (+-0.2 m/s each), no gravity. The bond (radius_multiplier 1: r = 1 mm,
# A = pi r^2 = 3.14159e-6 m2) is a shear spring K = k_s A = 3141.59 N/m (k_s = 1e9 N/m3) acting at the
# contact point, so it also spins both spheres the same way (equal torques r K d, no relative spin:
# no bending). The contact point's relative displacement d obeys d'' = -(2/m + 2 r^2/I) K d = -7 K/m d:
# it oscillates at W = sqrt(7 K / m) = 51234.8 rad/s with amplitude u0 / W = 7.81e-6 m. The bond breaks
# when its shear stress k_s d reaches tau_c = 6e3 Pa, at d_b = tau_c / k_s = 6e-6 m, at
# t_b = asin(W d_b / u0) / W = 1.7108e-5 s, where d' = u0 cos(W t_b). The centres' relative speed is then
# u0 - (2/m) int K d dt = (5 u0 + 2 d') / 7: a ratio (5 + 2 sqrt(1 - (W d_b / u0)^2)) / 7 = 0.897093 of u0,
# kept after the break (the spheres slide apart, no contact). dt_max is t_b / 100; the test also runs
# t_b / 200 and t_b / 400 (the bond breaks within a step of d_b). The normal strength is out of reach:
# the pair's opening as it turns is second order (~1e-8 m).
name: dem-bond-shear
method: dem
dimension: 3
domain: {min: [-0.01, -0.01, -0.01], max: [0.01, 0.01, 0.01]}
dem:
  contacts:
    - {between: [paste, paste], law: parallel_bond, radius_multiplier: 1, normal_stiffness: 1e9, shear_stiffness: 1e9,
       tensile_strength: 1e9, shear_strength: 6e3, stiffness_radius: 0.001, bond_gap: 1e-9}
materials: {paste: {density: 2000}}
regions:
  - {material: paste, radius: 0.001, points: [[0, 0, 0]], velocity: [0, -0.2, 0]}
  - {material: paste, radius: 0.001, points: [[0.002, 0, 0]], velocity: [0, 0.2, 0]}
time: {end: 3e-5, dt_max: 1.710805216e-7}
output: {vtk: false}
probes:
  - {type: separation, name: bond, particle: 0, other: 1, motion: sliding, reference_speed_ratio: 0.8970926270}
