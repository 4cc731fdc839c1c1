# The flow-table family for tools/compare.py (dissertation §3.3, §4.4): the JIS cone lifted without
# jolting, in the standing-time DEM for series 1-4 at their first test time (6 min), each filled by
# its own settling stage from three seeds; and in SPH (3D, vgm) for mortar No.5. The experimental
# spreads are Table 3.1's. Series 1 is the DEM calibration target (docs/calibration_dem.md): the
# other series differ from it only by their Table 4.3 inputs.
family: flow_table
title: Flow table (spread when spreading stops)
variant: quick
notes: |
  Spread: mean of several diameters through the centre of the particles on the table, taken when the
  spread radius has changed by less than 5 mm/s over 0.5 s (spread probe). The quick DEM variant has
  particles of twice the radius (8x fewer): its spreads are reported, not expected to meet Table 3.1.
metrics:
  - {key: spread_mm, label: spread, unit: mm}
  - {key: spread_stop_time_s, label: stop time, unit: s}
  - {key: spread_stopped, label: stopped, unit: ""}
  - {key: particles, label: particles, unit: ""}
plots:
  - {csv: spread.csv, x: t, y: spread, scale: 1000, label: spread diameter (mm), xlabel: t (s), group_by: method}
cases:
  - {name: dem_s1, scene: dem_series1.yaml, seeds: [1, 2, 3], label: "DEM series 1 (6 min)", method: DEM}
  - {name: dem_s2, scene: dem_series2.yaml, seeds: [1, 2, 3], label: "DEM series 2 (6 min)", method: DEM}
  - {name: dem_s3, scene: dem_series3.yaml, seeds: [1, 2, 3], label: "DEM series 3 (6 min)", method: DEM}
  - {name: dem_s4, scene: dem_series4.yaml, seeds: [1, 2, 3], label: "DEM series 4 (6 min)", method: DEM}
  - {name: sph_no5_vgm, scene: sph_series5_vgm.yaml, seeds: [1], label: "SPH No.5 vgm", method: SPH vgm}
  - {name: sph_no6_vgm, scene: sph_series6_vgm.yaml, seeds: [1], label: "SPH No.6 vgm", method: SPH vgm}
  - {name: sph_no7_vgm, scene: sph_series7_vgm.yaml, seeds: [1], label: "SPH No.7 vgm", method: SPH vgm}
  - {name: sph_no5_bingham, scene: sph_series5_bingham.yaml, seeds: [1], label: "SPH No.5 Bingham", method: SPH Bingham}
  - {name: sph_no6_bingham, scene: sph_series6_bingham.yaml, seeds: [1], label: "SPH No.6 Bingham", method: SPH Bingham}
  - {name: sph_no7_bingham, scene: sph_series7_bingham.yaml, seeds: [1], label: "SPH No.7 Bingham", method: SPH Bingham}
experiments:
  - {case: dem_s1, metric: spread_mm, value: 210, source: "Table 3.1 (calibration target)", tolerance_pct: 5}
  - {case: dem_s2, metric: spread_mm, value: 265, source: "Table 3.1"}
  - {case: dem_s3, metric: spread_mm, value: 295, source: "Table 3.1"}
  - {case: dem_s4, metric: spread_mm, value: 305, source: "Table 3.1"}
  - {case: sph_no5_vgm, metric: spread_mm, value: 168, source: "Table 3.1"}
  - {case: sph_no6_vgm, metric: spread_mm, value: 205, source: "Table 3.1"}
  - {case: sph_no7_vgm, metric: spread_mm, value: 208, source: "Table 3.1"}
  - {case: sph_no5_bingham, metric: spread_mm, value: 168, source: "Table 3.1"}
  - {case: sph_no6_bingham, metric: spread_mm, value: 205, source: "Table 3.1"}
  - {case: sph_no7_bingham, metric: spread_mm, value: 208, source: "Table 3.1"}
  # The spread-regime closed form for each law's yield stress (Roussel & Coussot 2005), written by
  # tools/flow_table_sph_scenes.py into roussel_coussot.csv.
  - {case: sph_no5_vgm, metric: spread_mm, value_from: {csv: roussel_coussot.csv, where: {series: 5, law: vgm}, column: spread_mm},
     source: "Roussel & Coussot (2005), tau_y = vgm's failure stress at the base"}
  - {case: sph_no6_vgm, metric: spread_mm, value_from: {csv: roussel_coussot.csv, where: {series: 6, law: vgm}, column: spread_mm},
     source: "Roussel & Coussot (2005), tau_y = vgm's failure stress at the base"}
  - {case: sph_no7_vgm, metric: spread_mm, value_from: {csv: roussel_coussot.csv, where: {series: 7, law: vgm}, column: spread_mm},
     source: "Roussel & Coussot (2005), tau_y = vgm's failure stress at the base"}
  - {case: sph_no5_bingham, metric: spread_mm, value_from: {csv: roussel_coussot.csv, where: {series: 5, law: bingham}, column: spread_mm},
     source: "Roussel & Coussot (2005), tau_y = tau0"}
  - {case: sph_no6_bingham, metric: spread_mm, value_from: {csv: roussel_coussot.csv, where: {series: 6, law: bingham}, column: spread_mm},
     source: "Roussel & Coussot (2005), tau_y = tau0"}
  - {case: sph_no7_bingham, metric: spread_mm, value_from: {csv: roussel_coussot.csv, where: {series: 7, law: bingham}, column: spread_mm},
     source: "Roussel & Coussot (2005), tau_y = tau0"}
  - {case: dem_s1, metric: spread_stopped, value: true, source: "the spread comes to rest"}
trends:
  - {name: "spread grows from series 1 to 4 (Table 3.1: 210 < 265 < 295 < 305 mm)", metric: spread_mm, order: increasing,
     cases: [dem_s1, dem_s2, dem_s3, dem_s4], source: "Table 3.1"}
  - {name: "SPH vgm: spread grows with W/C (Table 3.1: 168 < 205 < 208 mm)", metric: spread_mm, order: increasing,
     cases: [sph_no5_vgm, sph_no6_vgm, sph_no7_vgm], source: "Table 3.1"}
  - {name: "SPH Bingham: spread grows with W/C", metric: spread_mm, order: increasing,
     cases: [sph_no5_bingham, sph_no6_bingham, sph_no7_bingham], source: "Table 3.1"}
