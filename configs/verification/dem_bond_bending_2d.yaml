# Verification: a parallel bond between two discs (2D) in bending breaks at its strength. Two touching
# discs (r = 1 mm, unit thickness t = 1 m as in PFC2D, rho = 2000 kg/m3: m = rho pi r^2 t = 6.28319e-3 kg,
# I = m r^2 / 2 = 3.14159e-9 kg m2) on the x axis spin about z in opposite senses (w0 = 400 rad/s
# relative, +-200 rad/s each), no gravity: their contact points move alike (both at w0 r / 2 along -y),
# so the bond only bends. The bond's section is PFC2D's rectangle (radius_multiplier 1: r = 1 mm;
# I_b = 2 t r^3 / 3 = 6.66667e-10 m4), a bending spring K_b = k_n I_b = 0.666667 N m/rad (k_n = 1e9 N/m3).
# The relative angle obeys theta'' = -2 K_b / I theta: W = sqrt(2 K_b / I) = 20601.3 rad/s, amplitude
# w0 / W = 0.01942 rad. The bond breaks when its tensile stress on the rim |M| r / I_b = k_n theta r
# reaches sigma_c = 1.4e4 Pa, at theta_b = 0.014 rad, at t_b = asin(W theta_b / w0) / W = 3.9090e-5 s:
# the pair spins on at sqrt(1 - (W theta_b / w0)^2) = 0.692888 of w0. dt_max is t_b / 100.
name: dem-bond-bending-2d
method: dem
dimension: 2
domain: {min: [-0.01, -0.01], max: [0.01, 0.01]}
dem:
  contacts:
    - {between: [paste, paste], law: parallel_bond, radius_multiplier: 1, normal_stiffness: 1e9, shear_stiffness: 1e9,
       tensile_strength: 1.4e4, shear_strength: 1e9, stiffness_radius: 0.001, bond_gap: 1e-9, section: rectangle, thickness: 1}
materials: {paste: {density: 2000}}
regions:
  - {material: paste, radius: 0.001, points: [[0, 0]], angular_velocity: [-200]}
  - {material: paste, radius: 0.001, points: [[0.002, 0]], angular_velocity: [200]}
time: {end: 1.5e-4, dt_max: 3.909024837e-7}
output: {vtk: false}
probes:
  - {type: separation, name: bond, particle: 0, other: 1, motion: bending, reference_speed_ratio: 0.6928880520}
