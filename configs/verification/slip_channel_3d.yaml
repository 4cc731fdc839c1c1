# The Murata slip channel of slip_channel.yaml in 3D: periodic along x and z, 10 x 10 x 10 fluid
# particles, walls y- and y+. The wall-facing area of a wall-adjacent particle is dx^2 here (dx per
# unit depth in 2D); the analytic flow is the same: u_slip = (rho F L/2 - tau_sy)/eta_s = 1.25e-4
# m/s plus the no-slip parabola (maximum 1.25e-4 m/s). About 16 s with one thread: in the slow
# tests (tests/slow/test_murata_slip_convergence.cpp).
name: slip_channel_3d
description: Poiseuille flow between Murata slip walls, u_slip = (rho F L/2 - tau_sy)/eta_s
method: sph
dimension: 3
domain: {min: [0, -0.5e-3, 0], max: [1.0e-3, 1.5e-3, 1.0e-3], periodic: [x, z]}
gravity: [1.0e-3, 0, 0]
sph:
  spacing: 1.0e-4
  sound_speed: 0.01      # Mach 0.025; viscous stresses need c0^2 >> mu u / (rho L)
  artificial_viscosity: 0
materials:
  water: {law: newtonian, density: 1000, viscosity: "1 mPa.s"}
boundaries:
  plates: {law: murata_slip, yield_stress: 2.0e-4, slip_viscosity: 2.4, stick_velocity: 1.0e-9}
regions:
  - {name: water, material: water, box: {min: [0, 0, 0], max: [1.0e-3, 1.0e-3, 1.0e-3]}, offset: [0.5, 0.5, 0.5]}
  - {name: plates, boundary: plates, walls: {min: [0, 0, 0], max: [1.0e-3, 1.0e-3, 1.0e-3], sides: [y-, y+]}, offset: [0.5, 0.5, 0.5]}
time: {end: 3.0}
output: {vtk_interval: 0, probe_interval: 0.01}
probes:
  - {type: velocity_profile, name: profile, reference: slip_poiseuille, component: x, across: y, wall: 0, width: 1.0e-3,
     force: 1.0e-3, viscosity: 1.0e-6, density: 1000, slip_yield_stress: 2.0e-4, slip_viscosity: 2.4, steady_after: 2.0}
