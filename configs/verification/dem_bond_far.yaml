# Verification: a bonded pair pulled far beyond the neighbour list keeps its bond until its law
# breaks it. dem_bond.yaml with a soft bond: k_n = 1e6 N/m3 (K = k_n A = 3.14159 N/m, A = pi (1 mm)^2)
# and sigma_c = 1e4 Pa break it at the opening delta_b = sigma_c / k_n = 10 mm, fifty times the
# list's skin (0.2 mm, a tenth of the diameter). The pair is pulled apart at u0 = 10 m/s (+-5 m/s):
# with omega = sqrt(K / m_eff) = 866.025 1/s (m_eff = 4.18879e-6 kg) the opening is
# (u0 / omega) sin(omega t), which reaches delta_b at t_b = asin(delta_b omega / u0) / omega
# = (pi / 3) / omega = 1.20920e-3 s, and the pair then separates at sqrt(u0^2 - K delta_b^2 / m_eff)
# = 5 m/s: 0.5 of u0. A bond dropped when its pair leaves the list would let the pair go at u0.
name: dem-bond-far
method: dem
dimension: 3
domain: {min: [-0.05, -0.05, -0.05], max: [0.05, 0.05, 0.05]}
dem:
  contacts:
    - {between: [paste, paste], law: parallel_bond, radius_multiplier: 1, normal_stiffness: 1e6, shear_stiffness: 1e6,
       tensile_strength: 1e4, shear_strength: 1e9, stiffness_radius: 0.001, bond_gap: 1e-9}
materials: {paste: {density: 2000}}
regions:
  - {material: paste, radius: 0.001, points: [[0, 0, 0]], velocity: [-5, 0, 0]}
  - {material: paste, radius: 0.001, points: [[0.002, 0, 0]], velocity: [5, 0, 0]}
time: {end: 2.5e-3, dt_max: 6.0460e-6}
output: {vtk: false}
probes:
  - {type: separation, name: bond, particle: 0, other: 1, reference_speed_ratio: 0.5}
