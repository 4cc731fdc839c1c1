# L-flow test (dissertation 3.5, 5.4) of mortar No.5 (W/C 0.4): regularized Bingham (Papanastasiou) with Murata's slip resistance on every wall.
# Written by tools/lflow_scenes.py; change a dimension there, not here (it appears in several places).
# GEOMETRY RECONSTRUCTED (from dissertation 3.5; its Fig. 3.8 is missing): x along the channel from the
# chamber's back wall, y up, the gate's inner face at x = chamber_length.
#   chamber_length 0.1 m, fill_height 0.25 m (2.5 L over a 0.1 m width), chamber_height 0.3 m,
#   channel_height 0.15 m (the gate's opening; the fixed front wall above it), channel_length 0.7 m,
#   gate lifted at 0.1 m/s for 2.5 s (0.25 m), width 0.1 m (2D: the vertical mid-plane, as the source's particle counts imply).
#   No channel roof: the mortar stays far below channel_height once it has left the opening.
#   The gate slides up through the front wall's rows (both are boundary particles; where they overlap
#   during the lift, above the opening, the wall is counted twice by the fluid next to it).
#   The gate pushes only (adhesion: false): the WCSPH tension where the mortar parts from the rising
#   gate is not felt, so the gate no longer drags mortar up with it (docs/lflow_results.md).
# Mortar density 2198 kg/m^3: the sum of the Table 3.1 masses per m^3 (dissertation 3.2).
# Bingham tau0 = 1254 Pa, eta_b = 833 Pa.s (Table 5.1). The source gives no regularisation;
# beta = 100 s: the yield term (1 - exp(-beta gamma_dot)) is within 1 % of Bingham's above
# gamma_dot = 0.0460517 1/s, and the creep of an unyielded region (viscosity eta_b + tau0 beta)
# is far below the 0.015 m/s stop speed. (1 % above 0.01 1/s would need beta >= 460 s; with the
# implicit solve that costs more CG iterations: docs/lflow_results.md gives the sensitivity.)
# Resolution: dx = 0.00322581 m gives 31 x 77 = 2387 mortar particles in 2D (the source: 2376, dissertation 5.4).
# c0 = 16 m/s as in the draft series (g L / c0^2 ~ 1 %: see the run's warning).
# Stop: the front (farthest mortar particle beyond the gate face) moves slower than 0.015 m/s (the
# source's criterion) over 0.5 s, looked at only once the gate is up (t >= 2.5 s).
name: lflow_series5_bingham_slip
description: L-flow, mortar No.5, bingham slip, 2D
method: sph
dimension: 2
domain: {min: [-0.03, -0.03], max: [0.83, 0.431613]}
gravity: [0, -9.81]
sph:
  spacing: 0.00322581
  sound_speed: 16
  artificial_viscosity: 0.05
  viscosity: implicit
materials:
  mortar: {law: regularized_bingham, density: 2198, yield_stress: 1254, plastic_viscosity: 833, beta: "100 s"}
boundaries:
  box: {law: murata_slip, preset: mortar_no5}
  gate: {law: murata_slip, preset: mortar_no5, adhesion: false, motion: [{until: 2.5, velocity: [0, 0.1]}]}
regions:
  - {name: mortar, material: mortar, box: {min: [0, 0], max: [0.1, 0.25]}, offset: [0.5, 0.5], pressure: hydrostatic}
  - {name: back_wall_and_floor, boundary: box, walls: {min: [0, 0], max: [0.8, 0.3], sides: [x-, y-]}, offset: [0.5, 0.5]}
  - {name: end_wall, boundary: box, walls: {min: [0, 0], max: [0.8, 0.15], sides: [x+]}, offset: [0.5, 0.5]}
  - {name: front_wall, boundary: box, walls: {min: [0, 0.151613], max: [0.1, 0.3], sides: [x+]}, offset: [0.5, 0.5]}
  - {name: gate, boundary: gate, walls: {min: [0, 0], max: [0.1, 0.151613], sides: [x+]}, offset: [0.5, 0.5]}
time: {end: 30}
output: {vtk_interval: 0.25, probe_interval: 0.05, checkpoint_interval: "10 min"}
probes:
  - {type: front, name: front, axis: x, origin: 0.1, stop_speed: 0.015, stop_window: 0.5, stop_after: 2.5, print_interval: 0.25}
  - {type: motion, name: motion}
variants:
  # CI size: dx = 0.01 m (10 x 25 mortar particles), the same stop criterion.
  quick: {"sph.spacing": 0.01, "time.end": 25, "output.vtk_interval": 0.5}
