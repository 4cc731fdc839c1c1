# Plane Poiseuille flow of a Bingham fluid (analytic solution), Bercovier-Engelman, epsilon = 0.4 1/s (mu_max = 11 eta_b).
# Channel 2h = 0.1 m, periodic along x, driven by a body force F = 1.6 m/s^2 (G = rho F = 1600
# Pa/m); tau0 = 40 Pa gives a plug of half-width y0 = tau0/G = h/2 moving at
# u_plug = G (h - y0)^2 / (2 eta_b) = 0.05 m/s. Steady profile against the analytic plug flow.
# Resolution: --set sph.spacing=... (10, 20, 40 particles across at 0.01, 0.005, 0.0025).
name: bingham_poiseuille_bingham
description: Bingham plug flow between plates, Bercovier-Engelman, epsilon = 0.4 1/s (mu_max = 11 eta_b)
method: sph
dimension: 2
domain: {min: [0, -0.05], max: [0.1, 0.15], periodic: [x]}
gravity: [1.6, 0]
sph:
  spacing: 0.01
  sound_speed: 5         # c0^2 >= tau0 / (rho delta) with delta = 0.01
  artificial_viscosity: 0
materials:
  paste: {law: bingham, density: 1000, yield_stress: 40, plastic_viscosity: 10, epsilon: "0.4 1/s"}
boundaries:
  plates: {viscous: no_slip}
regions:
  - {name: paste, material: paste, box: {min: [0, 0], max: [0.1, 0.1]}, offset: [0.5, 0.5]}
  - {name: plates, boundary: plates, walls: {min: [0, 0], max: [0.1, 0.1], sides: [y-, y+]}, offset: [0.5, 0.5]}
time: {end: 1.5}
output: {vtk_interval: 0.5, probe_interval: 0.01}
probes:
  - {type: velocity_profile, name: profile, reference: bingham_poiseuille, component: x, across: y, wall: 0, width: 0.1,
     force: 1.6, density: 1000, viscosity: 10, yield_stress: 40, steady_after: 1.0}
