# Flow-table test (JIS R 5201 mortar flow, no jolting; dissertation 3.3) in 3D SPH:
# mortar No.6 (W/C 0.45, Table 3.1 spread 205 mm) with the vgm law (Table 5.1 preset),
# on a table with Murata's slip resistance (Table 5.1, No.6); the cone (moving boundary particles, free
# slip) is lifted vertically and clears the mortar within 3 s.
# Written by tools/flow_table_sph_scenes.py; change a value there, not here.
# GEOMETRY RECONSTRUCTED (from JIS R 5201; the source's Fig. 3.3 is missing): truncated cone, inner diameter
# 100 mm at the table (z = 0), 70 mm at the top, 60 mm high (0.344 L), centred at x = y = 0. The cone
# wall is three spacings thick, from z = 0 to z = 60 mm (regions.1: the cone of 50 mm + 3 dx at the base
# less the mortar's cone). It rises at 30 mm/s for 3 s (90 mm): its rim clears the mortar's top (60 mm)
# after 2 s. The table (the source's is 500 mm across) is a square of 2 x 0.15 m: a mortar particle that
# left it would stop the run (domain).
# Spread: the spread probe (as in the DEM scenes: the mean of 4 diameters through the centre over
# the mortar particles on the table, in a band of one spacing either side; quick: band and gap
# 10 and 20 mm), which ends the run when the radius changes by less than 5 mm/s over 0.5 s, looked
# at after the cone has cleared (t >= 3 s); four front probes along +x, -x, +y, -y record the edge.
# c0 = 16 m/s as in the L-flow scenes (g L / c0^2 = 0.2 %).
# The cone is a wall without adhesion (`adhesion: false`): where the mortar would part from it, the
# WCSPH tension is not felt across the pair, so the lifted cone does not carry mortar up with it.
name: flow_table_sph_series6_vgm
description: flow table, mortar No.6, vgm, SPH 3D, cone lifted in 3 s
method: sph
dimension: 3
domain: {min: [-0.17, -0.17, -0.03], max: [0.17, 0.17, 0.2]}
gravity: [0, 0, -9.81]
sph:
  spacing: 0.005
  sound_speed: 16
  artificial_viscosity: 0.05
  viscosity: implicit
materials:
  mortar: {law: vgm, density: 2158, preset: mortar_no6}
boundaries:
  table: {law: murata_slip, preset: mortar_no6}
  cone: {viscous: free_slip, adhesion: false, motion: [{until: 3, velocity: [0, 0, 0.03]}]}
regions:
  - {name: mortar, material: mortar, cone: {base: [0, 0, 0], axis: [0, 0, 1], height: 0.06, base_radius: 0.05, top_radius: 0.035},
     offset: [0.5, 0.5, 0.5], pressure: hydrostatic}
  - {name: cone, boundary: cone, cone: {base: [0, 0, 0], axis: [0, 0, 1], height: 0.06, base_radius: 0.065, top_radius: 0.05},
     minus: [{cone: {base: [0, 0, 0], axis: [0, 0, 1], height: 0.06, base_radius: 0.05, top_radius: 0.035}}], offset: [0.5, 0.5, 0.5]}
  - {name: table, boundary: table, walls: {min: [-0.15, -0.15, 0], max: [0.15, 0.15, 0.1], sides: [z-]}, offset: [0.5, 0.5, 0.5]}
time: {end: 10}
output: {vtk_interval: 0.25, probe_interval: 0.05, checkpoint_interval: "10 min"}
probes:
  # The spread (the DEM flow table's probe: 4 diameters through the centre, cut at the first gap of
  # 10 mm, 20 mm in quick) ends the run when its radius changes by < 5 mm/s over 0.5 s, from 3 s on.
  - {type: spread, name: spread, table: 0, centre: [0, 0], after: 3}
  - {type: front, name: front_px, axis: x, origin: 0, print_interval: 0.25}
  - {type: front, name: front_mx, axis: -x, origin: 0}
  - {type: front, name: front_py, axis: y, origin: 0}
  - {type: front, name: front_my, axis: -y, origin: 0}
  - {type: field_means, name: vgm_means, fields: [tau_f_star, eta_t], min_speed: 0.005}
  - {type: motion, name: motion}
variants:
  # dx = 10 mm; the cone wall kept three spacings thick.
  quick: {"sph.spacing": 0.01, "regions.1.cone.base_radius": 0.08, "regions.1.cone.top_radius": 0.065,
          "domain.min": [-0.2, -0.2, -0.05], "domain.max": [0.2, 0.2, 0.2], "output.vtk_interval": 0.5,
          "probes.0.gap": 0.02, "probes.0.band": 0.01}
