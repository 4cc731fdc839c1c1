# Stiff case (docs/stability.md): the Bingham plug flow of configs/verification/ with the
# bi-viscosity law at mu_y / eta_b = 1e6 (mu_y = 1e7 Pa.s below gamma_c = tau0 / (mu_y - eta_b) =
# 4e-6 1/s). The explicit viscous step would be 2e-9 s; the implicit solve keeps the acoustic step.
# Channel 2h = 0.1 m, periodic along x, body force F = 1.6 m/s^2, tau0 = 40 Pa: plug half-width
# h/2, u_plug = 0.05 m/s. Sweep: --set materials.paste.viscosity_ratio=10 ... 1e6.
name: plug_flow_bi_viscosity
description: Bingham plug flow, bi-viscosity mu_y = 1e6 eta_b, implicit viscosity
method: sph
dimension: 2
domain: {min: [0, -0.05], max: [0.1, 0.15], periodic: [x]}
gravity: [1.6, 0]
sph:
  spacing: 0.01
  sound_speed: 5         # c0^2 >= tau0 / (rho delta) with delta = 0.01
  artificial_viscosity: 0
  viscosity: implicit
materials:
  paste: {law: bi_viscosity, density: 1000, yield_stress: 40, plastic_viscosity: 10, viscosity_ratio: 1e6}
boundaries:
  plates: {viscous: no_slip}
regions:
  - {name: paste, material: paste, box: {min: [0, 0], max: [0.1, 0.1]}, offset: [0.5, 0.5]}
  - {name: plates, boundary: plates, walls: {min: [0, 0], max: [0.1, 0.1], sides: [y-, y+]}, offset: [0.5, 0.5]}
time: {end: 1.0}
output: {vtk_interval: 0.5, probe_interval: 0.01}
probes:
  - {type: velocity_profile, name: profile, reference: bingham_poiseuille, component: x, across: y, wall: 0, width: 0.1,
     force: 1.6, density: 1000, viscosity: 10, yield_stress: 40, steady_after: 0.6}
  - {type: motion, name: motion}
