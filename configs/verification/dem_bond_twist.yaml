# Verification: a parallel bond in twist breaks at its strength. Two touching spheres (r = 1 mm,
# rho = 2000 kg/m3: m = 8.37758e-6 kg, I = 0.4 m r^2 = 3.35103e-12 kg m2) on the x axis spin about it
# in opposite senses (w0 = 400 rad/s relative, +-200 rad/s each), no gravity. The bond (radius_multiplier
# 1: r = 1 mm, J = pi r^4 / 2 = 1.5708e-12 m4) is a torsion spring K_t = k_s J = 1.5708e-3 N m/rad
# (k_s = 1e9 N/m3); the contact point does not move (w x r n = 0 for w along n). The relative twist
# angle obeys theta'' = -2 K_t / I theta: W = sqrt(2 K_t / I) = 30618.6 rad/s, amplitude w0 / W = 0.01306 rad.
# The bond breaks when its shear stress |M_n| r / J = k_s theta r reaches tau_c = 1e4 Pa, at
# theta_b = tau_c / (k_s r) = 0.01 rad, at t_b = asin(W theta_b / w0) / W = 2.8472e-5 s, having taken
# K_t theta_b^2 / 2 of the relative spin's energy (I/2) w0^2 / 2: the pair spins on at
# sqrt(1 - (W theta_b / w0)^2) = 0.643477 of w0. dt_max is t_b / 100; the test also runs t_b / 200 and
# t_b / 400.
name: dem-bond-twist
method: dem
dimension: 3
domain: {min: [-0.01, -0.01, -0.01], max: [0.01, 0.01, 0.01]}
dem:
  contacts:
    - {between: [paste, paste], law: parallel_bond, radius_multiplier: 1, normal_stiffness: 1e9, shear_stiffness: 1e9,
       tensile_strength: 1e9, shear_strength: 1e4, stiffness_radius: 0.001, bond_gap: 1e-9}
materials: {paste: {density: 2000}}
regions:
  - {material: paste, radius: 0.001, points: [[0, 0, 0]], angular_velocity: [-200, 0, 0]}
  - {material: paste, radius: 0.001, points: [[0.002, 0, 0]], angular_velocity: [200, 0, 0]}
time: {end: 1e-4, dt_max: 2.847170943e-7}
output: {vtk: false}
probes:
  - {type: separation, name: bond, particle: 0, other: 1, motion: twisting, reference_speed_ratio: 0.6434768838}
