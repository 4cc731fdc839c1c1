# The channel of plug_flow_papanastasiou.yaml with a Newtonian fluid of the plastic viscosity,
# eta = 10 Pa.s: the steady parabola u = G (h^2 - y^2) / (2 eta), 0.2 m/s on the centre line (the
# bingham_poiseuille reference with yield_stress 0). With tau0 = 0 every Bingham-family law must
# give exactly this run (tests/verification/test_stability.cpp compares the final state hash).
name: plug_flow_newtonian
description: plane Poiseuille flow, Newtonian eta = 10 Pa.s, implicit viscosity (tau0 = 0 reference)
method: sph
dimension: 2
domain: {min: [0, -0.05], max: [0.1, 0.15], periodic: [x]}
gravity: [1.6, 0]
sph:
  spacing: 0.01
  sound_speed: 5
  artificial_viscosity: 0
  viscosity: implicit
materials:
  paste: {law: newtonian, density: 1000, viscosity: 10}
boundaries:
  plates: {viscous: no_slip}
regions:
  - {name: paste, material: paste, box: {min: [0, 0], max: [0.1, 0.1]}, offset: [0.5, 0.5]}
  - {name: plates, boundary: plates, walls: {min: [0, 0], max: [0.1, 0.1], sides: [y-, y+]}, offset: [0.5, 0.5]}
time: {end: 1.0}
output: {vtk_interval: 0.5, probe_interval: 0.01}
probes:
  - {type: velocity_profile, name: profile, reference: bingham_poiseuille, component: x, across: y, wall: 0, width: 0.1,
     force: 1.6, density: 1000, viscosity: 10, yield_stress: 0, steady_after: 0.6}
  - {type: motion, name: motion}
