# Stiff case (docs/stability.md): the Bingham plug flow of configs/verification/ with Papanastasiou
# at beta = 1e5 s, so the plug's viscosity is eta_b + tau0 beta = 4e6 Pa.s, 4e5 times eta_b. The
# explicit viscous step 0.125 H^2 rho / mu would be 5e-9 s; the implicit solve keeps the acoustic
# step (7.8e-4 s). Channel 2h = 0.1 m, periodic along x, body force F = 1.6 m/s^2, tau0 = 40 Pa:
# plug half-width h/2, u_plug = G (h - y0)^2 / (2 eta_b) = 0.05 m/s.
# Sweep: --set materials.paste.beta=1 ... 1e5 (tools/stability_report.py); tau0 = 0:
# --set materials.paste.yield_stress=0 --set probes.0.yield_stress=0 (the Newtonian parabola).
name: plug_flow_papanastasiou
description: Bingham plug flow, Papanastasiou beta = 1e5 s (mu_max = 4e6 Pa.s), implicit viscosity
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
  paste: {law: regularized_bingham, density: 1000, yield_stress: 40, plastic_viscosity: 10, beta: "1e5 s"}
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
