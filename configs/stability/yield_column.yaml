# A column whose yield stress holds it (docs/stability.md): a 0.2 m x 0.2 m block of Papanastasiou
# paste, tau0 = 5000 Pa = 2.5 rho g H, standing on a no-slip floor; its left side is a free-slip
# symmetry wall (a block 0.4 m wide). It starts from the hydrostatic density. Below yield the law
# is a Newtonian fluid of mu_max = eta_b + tau0 beta = 5e6 Pa.s, which creeps at about
# rho g H^2 / mu_max = 8e-5 m/s: 1.6e-4 m = 0.008 spacings over 2 s. The motion probe measures from
# t = 0.1 s on. What the regularisation predicts, measured: the same run with
# --set materials.paste.yield_stress=0 --set materials.paste.plastic_viscosity=5e6 (Newtonian at
# mu_max); without the yield stress (plastic_viscosity alone) the block slumps.
name: yield_column
description: unyielded column, Papanastasiou tau0 = 5000 Pa, beta = 1000 s (mu_max = 5e6 Pa.s), implicit viscosity
method: sph
dimension: 2
domain: {min: [-0.1, -0.1], max: [0.8, 0.4]}
gravity: [0, -9.81]
sph:
  spacing: 0.02
  sound_speed: 15          # c0^2 >= g H / delta with H = 0.2 m, delta = 0.01
  artificial_viscosity: 0
  viscosity: implicit
materials:
  paste: {law: regularized_bingham, density: 2000, yield_stress: 5000, plastic_viscosity: 50, beta: "1000 s"}
boundaries:
  floor: {viscous: no_slip}
  symmetry: {viscous: free_slip}
regions:
  - {name: column, material: paste, box: {min: [0, 0], max: [0.2, 0.2]}, offset: [0.5, 0.5], pressure: hydrostatic}
  - {name: floor, boundary: floor, walls: {min: [-0.1, 0], max: [0.8, 0.4], sides: [y-]}, offset: [0.5, 0.5]}
  - {name: symmetry, boundary: symmetry, walls: {min: [0, 0], max: [0.8, 0.4], sides: [x-]}, offset: [0.5, 0.5]}
time: {end: 2.1}
output: {vtk_interval: 0.5, probe_interval: 0.01}
probes:
  - {type: motion, name: motion, after: 0.1}
