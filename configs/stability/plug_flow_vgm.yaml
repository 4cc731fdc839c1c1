# Stiff case (docs/stability.md): the plug-flow channel of plug_flow_papanastasiou.yaml with the
# vgm law, its pre-failure viscosity tau_f / gamma_dot_f = 1e6 Pa.s. With phi = theta_f = 0 the
# failure stress is tau_f = C_w1 whatever sigma_n, and failed particles follow
# tau = C_w1 + eta gamma_dot: a Bingham fluid of tau0 = C_w1 = 40 Pa, eta_b = eta = 10 Pa.s, whose
# unfailed branch is linear with mu = C_w1 / gamma_dot_f. The plug moves at the ideal
# u_plug = G (h - y0)^2 / (2 eta_b) = 0.05 m/s (the motion probe's largest speed once steady; the
# profile probe's law solution needs a law without state). Sweep tau_f / gamma_dot_f = 1e3 .. 1e6:
# --set materials.paste.gamma_dot_f=0.04 .. 4e-5 (1/s).
name: plug_flow_vgm
description: Bingham plug flow, vgm with pre-failure viscosity tau_f / gamma_dot_f = 1e6 Pa.s, implicit viscosity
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
  paste: {law: vgm, density: 1000, c_w1: 40, phi: 0, theta_f: 0, kappa: 0, eta: 10, gamma_dot_f: "4e-5 1/s"}
boundaries:
  plates: {viscous: no_slip}
regions:
  - {name: paste, material: paste, box: {min: [0, 0], max: [0.1, 0.1]}, offset: [0.5, 0.5]}
  - {name: plates, boundary: plates, walls: {min: [0, 0], max: [0.1, 0.1], sides: [y-, y+]}, offset: [0.5, 0.5]}
time: {end: 1.0}
output: {vtk_interval: 0.5, probe_interval: 0.01}
probes:
  - {type: motion, name: motion, after: 0.6}
