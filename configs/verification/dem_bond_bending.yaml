# Verification: a parallel bond in bending breaks at its strength. Two touching spheres (r = 1 mm,
# rho = 2000 kg/m3: m = 8.37758e-6 kg, I = 0.4 m r^2 = 3.35103e-12 kg m2) on the x axis spin about y in
# opposite senses (w0 = 400 rad/s relative, +-200 rad/s each), no gravity: their contact points move
# alike (both at w0 r / 2 along z), so the bond only bends. The bond (radius_multiplier 1: r = 1 mm,
# I_b = pi r^4 / 4 = 7.85398e-13 m4) is a bending spring K_b = k_n I_b = 7.85398e-4 N m/rad
# (k_n = 1e9 N/m3). The relative angle obeys theta'' = -2 K_b / I theta: W = sqrt(2 K_b / I) =
# 21650.6 rad/s, amplitude w0 / W = 0.01848 rad. The bond breaks when its tensile stress on the rim
# |M_s| r / I_b = k_n theta r reaches sigma_c = 1.4e4 Pa, at theta_b = sigma_c / (k_n r) = 0.014 rad, at
# t_b = asin(W theta_b / w0) / W = 3.9717e-5 s: the pair spins on at sqrt(1 - (W theta_b / w0)^2) =
# 0.652519 of w0. dt_max is t_b / 100; the test also runs t_b / 200 and t_b / 400.
name: dem-bond-bending
method: dem
dimension: 3
domain: {min: [-0.01, -0.01, -0.01], max: [0.01, 0.01, 0.01]}
dem:
  contacts:
    - {between: [paste, paste], law: parallel_bond, radius_multiplier: 1, normal_stiffness: 1e9, shear_stiffness: 1e9,
       tensile_strength: 1.4e4, shear_strength: 1e9, stiffness_radius: 0.001, bond_gap: 1e-9}
materials: {paste: {density: 2000}}
regions:
  - {material: paste, radius: 0.001, points: [[0, 0, 0]], angular_velocity: [0, -200, 0]}
  - {material: paste, radius: 0.001, points: [[0.002, 0, 0]], angular_velocity: [0, 200, 0]}
time: {end: 1.5e-4, dt_max: 3.971671963e-7}
output: {vtk: false}
probes:
  - {type: separation, name: bond, particle: 0, other: 1, motion: bending, reference_speed_ratio: 0.6525191568}
