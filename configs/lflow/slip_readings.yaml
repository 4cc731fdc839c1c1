# Murata's slip resistance read two ways (plugins/boundary/murata_slip/README.md, "Reading Table
# 5.1"), for tools/compare.py: the L-flow of mortars No.5-7 (vgm; No.5 and No.6 also Bingham) with
# Table 5.1's eta_s as a stress per velocity (Pa.s/m, the default presets), as a slip layer's
# viscosity (Pa.s) over 2 mm and over 1 mm, against free-slip and no-slip walls. The dissertation
# (5.4): without slip resistance No.5 and No.6 are clearly off, No.7 is not.
#   /usr/bin/python3 tools/compare.py configs/lflow/slip_readings.yaml --threads 2 --doc docs/lflow_results.md
family: lflow_slip_readings
title: L-flow, Murata's slip resistance under two readings of Table 5.1 (SPH 2D)
variant: quick
notes: |
  Final front distance from the gate's inner face; the run ends when the front has moved slower than
  0.015 m/s over 0.5 s once the gate is up (2.5 s), or at the end wall (700 mm), or at 25 s.
  "layer": eta_s (Pa.s) of the slip layer over its thickness, eta_s/delta in Pa.s/m: No.5 50 000,
  No.6 20 000, No.7 2 500 at delta = 2 mm, against 100, 40 and 5 Pa.s/m read per velocity.
metrics:
  - {key: front_distance_mm, label: final distance, unit: mm}
  - {key: front_stop_time_s, label: stop time, unit: s}
  - {key: front_stopped, label: stopped, unit: ""}
plots:
  - {csv: front.csv, x: t, y: front, scale: 1000, label: front distance from the gate (mm), xlabel: t (s), group_by: mortar}
cases:
  - {name: no5_per_velocity, scene: series5_vgm_slip.yaml, label: "No.5 vgm, eta_s per velocity", mortar: No.5}
  - {name: no5_layer_2mm, scene: series5_vgm_slip.yaml, label: "No.5 vgm, layer 2 mm", mortar: No.5,
     set: {boundaries.box.preset: mortar_no5_layer, boundaries.gate.preset: mortar_no5_layer}}
  - {name: no5_layer_1mm, scene: series5_vgm_slip.yaml, label: "No.5 vgm, layer 1 mm", mortar: No.5,
     set: {boundaries.box.preset: mortar_no5_layer, boundaries.gate.preset: mortar_no5_layer,
           boundaries.box.layer_thickness: 0.001, boundaries.gate.layer_thickness: 0.001}}
  - {name: no5_free_slip, scene: series5_vgm_free_slip.yaml, label: "No.5 vgm, free slip", mortar: No.5}
  - {name: no5_no_slip, scene: series5_vgm_no_slip.yaml, label: "No.5 vgm, no slip", mortar: No.5}
  - {name: no6_per_velocity, scene: series6_vgm_slip.yaml, label: "No.6 vgm, eta_s per velocity", mortar: No.6}
  - {name: no6_layer_2mm, scene: series6_vgm_slip.yaml, label: "No.6 vgm, layer 2 mm", mortar: No.6,
     set: {boundaries.box.preset: mortar_no6_layer, boundaries.gate.preset: mortar_no6_layer}}
  - {name: no6_layer_1mm, scene: series6_vgm_slip.yaml, label: "No.6 vgm, layer 1 mm", mortar: No.6,
     set: {boundaries.box.preset: mortar_no6_layer, boundaries.gate.preset: mortar_no6_layer,
           boundaries.box.layer_thickness: 0.001, boundaries.gate.layer_thickness: 0.001}}
  - {name: no6_free_slip, scene: series6_vgm_free_slip.yaml, label: "No.6 vgm, free slip", mortar: No.6}
  - {name: no6_no_slip, scene: series6_vgm_no_slip.yaml, label: "No.6 vgm, no slip", mortar: No.6}
  - {name: no7_per_velocity, scene: series7_vgm_slip.yaml, label: "No.7 vgm, eta_s per velocity", mortar: No.7}
  - {name: no7_layer_2mm, scene: series7_vgm_slip.yaml, label: "No.7 vgm, layer 2 mm", mortar: No.7,
     set: {boundaries.box.preset: mortar_no7_layer, boundaries.gate.preset: mortar_no7_layer}}
  - {name: no7_free_slip, scene: series7_vgm_free_slip.yaml, label: "No.7 vgm, free slip", mortar: No.7}
  - {name: no5_bingham_per_velocity, scene: series5_bingham_slip.yaml, label: "No.5 Bingham, eta_s per velocity", mortar: No.5}
  - {name: no5_bingham_layer_2mm, scene: series5_bingham_slip.yaml, label: "No.5 Bingham, layer 2 mm", mortar: No.5,
     set: {boundaries.box.preset: mortar_no5_layer, boundaries.gate.preset: mortar_no5_layer}}
  - {name: no6_bingham_per_velocity, scene: series6_bingham_slip.yaml, label: "No.6 Bingham, eta_s per velocity", mortar: No.6}
  - {name: no6_bingham_layer_2mm, scene: series6_bingham_slip.yaml, label: "No.6 Bingham, layer 2 mm", mortar: No.6,
     set: {boundaries.box.preset: mortar_no6_layer, boundaries.gate.preset: mortar_no6_layer}}
trends:
  - {name: "No.5: slip resistance (per velocity) holds the mortar back against free slip", metric: front_distance_mm,
     order: increasing, cases: [no5_per_velocity, no5_free_slip], source: "ch. 5.4"}
  - {name: "No.5: slip resistance (layer, 2 mm) holds the mortar back against free slip", metric: front_distance_mm,
     order: increasing, cases: [no5_layer_2mm, no5_free_slip], source: "ch. 5.4"}
  - {name: "No.6: slip resistance (per velocity) holds the mortar back against free slip", metric: front_distance_mm,
     order: increasing, cases: [no6_per_velocity, no6_free_slip], source: "ch. 5.4"}
  - {name: "No.6: slip resistance (layer, 2 mm) holds the mortar back against free slip", metric: front_distance_mm,
     order: increasing, cases: [no6_layer_2mm, no6_free_slip], source: "ch. 5.4"}
