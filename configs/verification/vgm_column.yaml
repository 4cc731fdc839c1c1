# A small column of mortar No.7 (Table 5.1, VGM preset) collapsing in a tank: a short, coarse end-to-end
# run of the `vgm` law through the SPH engine, with the mean tau_f* and eta_t of the moving particles
# against flow time (the quantities of the dissertation's Figs. 5.6-5.8). Not a reproduction of the
# L-flow test: 0.1 m x 0.1 m at dx = 1 cm (100 particles), 0.3 s.
# sigma_n = max(p, 0) reaches rho g h ~ 2 kPa at the floor, so tau_f ~ 280 Pa and the pre-failure
# viscosity tau_f / gamma_dot_f ~ 1.8e3 Pa.s: the explicit viscous limit (~2.5e-5 s) sets the step.
# c0 = 10 m/s: g L / c0^2 = 1 %.
name: vgm_column
description: mortar No.7 (VGM) column collapse, coarse, 0.3 s
method: sph
dimension: 2
domain: {min: [-0.05, -0.05], max: [0.45, 0.2]}
gravity: [0, -9.81]
sph:
  spacing: 0.01
  sound_speed: 10
  artificial_viscosity: 0.1
materials:
  mortar: {law: vgm, density: 2100, preset: mortar_no7}
boundaries:
  tank: {}
regions:
  - {name: column, material: mortar, box: {min: [0.01, 0.01], max: [0.1, 0.1]}, pressure: hydrostatic}
  - {name: tank, boundary: tank, walls: {min: [0, 0], max: [0.4, 0.15], sides: [x-, x+, y-], layers: auto}}
time: {end: 0.3}
output: {vtk_interval: 0.1, probe_interval: 0.01}
probes:
  - {type: field_means, name: vgm_means, fields: [tau_f_star, eta_t, theta, shear_strain, normal_stress], min_speed: 0.015}
  - {type: front, name: front, axis: x, origin: 0}
