# Start-up of plane Poiseuille flow (Morris, Fox & Zhu 1997, J. Comput. Phys. 136): water between
# no-slip walls 1 mm apart, periodic along x, driven by a body force F = 1e-4 m/s^2 from rest.
# Velocity profiles against the series solution at t = 0.0225, 0.045, 0.1125, 0.225 and 1 s.
# Resolution: --set sph.spacing=... (the channel width is fixed; 10, 20, 40 particles across).
name: poiseuille_newtonian
description: Morris et al. (1997) Poiseuille start-up, Re = 0.0125
method: sph
dimension: 2
domain: {min: [0, -0.5e-3], max: [1.0e-3, 1.5e-3], periodic: [x]}
gravity: [1.0e-4, 0]
sph:
  spacing: 1.0e-4
  sound_speed: 0.01      # Mach 1e-3; viscous stresses need c0^2 >> mu u / (rho L)
  artificial_viscosity: 0
materials:
  water: {law: newtonian, density: 1000, viscosity: "1 mPa.s"}
boundaries:
  plates: {viscous: no_slip}
regions:
  - {name: water, material: water, box: {min: [0, 0], max: [1.0e-3, 1.0e-3]}, offset: [0.5, 0.5]}
  - {name: plates, boundary: plates, walls: {min: [0, 0], max: [1.0e-3, 1.0e-3], sides: [y-, y+]}, offset: [0.5, 0.5]}
time: {end: 1.0}
output: {vtk_interval: 0.25, probe_interval: 0.0025}
probes:
  - {type: velocity_profile, name: profile, reference: poiseuille, component: x, across: y, wall: 0, width: 1.0e-3,
     force: 1.0e-4, viscosity: 1.0e-6, times: [0.0225, 0.045, 0.1125, 0.225, 1.0]}
