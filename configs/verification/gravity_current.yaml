# Viscous gravity current (Huppert 1982): a block of very viscous Newtonian fluid slumps and spreads
# on a no-slip floor. Its left side is a free-slip wall, the symmetry plane of a current twice as
# wide. Once the release is forgotten the front follows x_N = 1.411 (rho g q^3 t / 3 mu)^(1/5), with
# q the area per unit width; the probe fits the slope of x_N^5 over t >= fit_after.
# With mu = 1000 Pa.s the explicit viscous step 0.125 H^2 rho / mu is 18 times the acoustic one;
# the implicit solve keeps the step acoustic (try --set sph.viscosity=explicit).
name: gravity_current
description: Huppert (1982) planar viscous gravity current, mu = 1000 Pa.s, implicit viscosity
method: sph
dimension: 2
domain: {min: [-0.05, -0.05], max: [0.8, 0.3]}
gravity: [0, -9.81]
sph:
  spacing: 0.01
  sound_speed: 10          # c0^2 >= g H0 / delta with H0 = 0.1 m, delta = 0.01
  artificial_viscosity: 0
  viscosity: implicit
materials:
  fluid: {law: newtonian, density: 1000, viscosity: "1000 Pa.s"}
boundaries:
  floor: {viscous: no_slip}
  symmetry: {viscous: free_slip}
regions:
  - {name: block, material: fluid, box: {min: [0, 0], max: [0.2, 0.1]}, offset: [0.5, 0.5], pressure: hydrostatic}
  - {name: floor, boundary: floor, walls: {min: [-0.05, 0], max: [0.8, 0.3], sides: [y-]}, offset: [0.5, 0.5]}
  - {name: symmetry, boundary: symmetry, walls: {min: [0, 0], max: [0.8, 0.3], sides: [x-]}, offset: [0.5, 0.5]}
time: {end: 10}
output: {vtk_interval: 1, probe_interval: 0.05}
probes:
  - {type: front, name: front, axis: x, reference: huppert, viscosity: 1000, density: 1000, fit_after: 5}
