# Steady plane Poiseuille flow over walls with Murata slip resistance (dissertation §5.2.5, 5-13): water
# between two murata_slip plates L = 1 mm apart, periodic along x, driven by a body force F from rest.
# By force balance each wall carries tau_w = rho F L/2 = 5e-4 Pa; above the slip yield stress
# tau_sy = 2e-4 Pa the fluid slips at u_slip = (tau_w - tau_sy)/eta_s = 1.25e-4 m/s, and the profile
# is u_slip plus the no-slip parabola F/(2 nu) y (L - y) (maximum 1.25e-4 m/s, Re = 0.25).
# The slowest mode decays at about 3 1/s (Robin wall, Biot number eta_s L/(2 mu) = 1.2): steady by 2 s.
# Variants (tests/verification/test_murata_slip.cpp; tests/slow/test_murata_slip_convergence.cpp at 20 across):
#   --set boundaries.plates.yield_stress=1e-3 --set probes.0.slip_yield_stress=1e-3
#       tau_w < tau_sy: the wall sticks, the no-slip parabola
#   --set 'boundaries.plates={viscous: no_slip}' / '{viscous: free_slip}'   the same channel without the law
# stick_velocity (the regularisation) is 1e-9 m/s, far below u_slip, so that the stick branch is as
# stiff as a no-slip wall here. Resolution: 10 particles across (--set sph.spacing=5e-5 for 20).
name: slip_channel
description: Poiseuille flow between Murata slip walls, u_slip = (rho F L/2 - tau_sy)/eta_s
method: sph
dimension: 2
domain: {min: [0, -0.5e-3], max: [1.0e-3, 1.5e-3], periodic: [x]}
gravity: [1.0e-3, 0]
sph:
  spacing: 1.0e-4
  sound_speed: 0.01      # Mach 0.025; viscous stresses need c0^2 >> mu u / (rho L)
  artificial_viscosity: 0
materials:
  water: {law: newtonian, density: 1000, viscosity: "1 mPa.s"}
boundaries:
  plates: {law: murata_slip, yield_stress: 2.0e-4, slip_viscosity: 2.4, stick_velocity: 1.0e-9}
regions:
  - {name: water, material: water, box: {min: [0, 0], max: [1.0e-3, 1.0e-3]}, offset: [0.5, 0.5]}
  - {name: plates, boundary: plates, walls: {min: [0, 0], max: [1.0e-3, 1.0e-3], sides: [y-, y+]}, offset: [0.5, 0.5]}
time: {end: 3.0}
output: {vtk_interval: 0, probe_interval: 0.01}
probes:
  - {type: velocity_profile, name: profile, reference: slip_poiseuille, component: x, across: y, wall: 0, width: 1.0e-3,
     force: 1.0e-3, viscosity: 1.0e-6, density: 1000, slip_yield_stress: 2.0e-4, slip_viscosity: 2.4, steady_after: 2.0}
