# The funnel family for tools/compare.py (issue 6): series 1-4 at the dissertation's standing
# times, three seeds each. prepare: the fill settles one bed per seed; every case of that seed runs
# on it. Geometry reconstructed (SPEC §5.7). Two bond sets (and, for series 1, a second bond placement):
#  * sNN_MM: the calibrated base set the scenes carry (Tables 4.2/4.3 times 45, calibrated on the
#    series 1 flow-table spread; docs/calibration_dem.md; never on a funnel result);
#  * sNN_MM_si: Tables 4.2/4.3 read as SI (factor 1): the bonds are mechanically negligible, so
#    the standing time acts through the clumps alone (the SPEC §5.2 units note's alternative); the
#    first and the last standing time of each series only;
#  * s1_MM_ac: the calibrated set with bond_placement: across_clumps (clumped particles keep their
#    bonds), series 1.
family: funnel
title: Funnel flow, standing-time DEM (series 1-4)
variant: quick
metrics:
  - {key: mean_outflow_rate_kg_s, label: mean outflow rate, unit: g/s, scale: 1000}
  # The trends' measure: a flow that stopped with mass left (no flow) ranks below every flow that
  # ran out, whatever its rate before it stopped.
  - {key: discharge_rate, from: mean_outflow_rate_kg_s, zero_when: no_flow, label: "discharge rate (0: no flow)", unit: g/s, scale: 1000}
  - {key: flow_time_s, label: flow time (95 % of the outflow), unit: s, scale: 1}
  - {key: outflow_mass_kg, label: outflow mass, unit: g, scale: 1000}
  - {key: initial_mass_kg, label: initial mass, unit: g, scale: 1000}
  - {key: no_flow, label: no flow, unit: '', scale: 1}
  - {key: standing_time.clumps_made, label: clumps, unit: '', scale: 1}
  - {key: standing_time.bonds_placed, label: bonds, unit: '', scale: 1}
  - {key: bonds_intact, label: bonds intact at the end, unit: '', scale: 1}
plots:
  - {csv: balance.csv, x: t, y: outflow_kg, label: outflow mass (kg), group_by: group}
# The bond values of the Table-as-SI cases (the scene's own are 45 times these).
table_si: &table_si {dem.contacts.0.normal_stiffness: 5500, dem.contacts.0.shear_stiffness: 600,
                     dem.contacts.0.tensile_strength: 550, dem.contacts.0.shear_strength: 22,
                     dem.standing_time.bond_stiffness_growth_scale: 1}
prepare:
  scene: fill.yaml
  pass: {regions.0.points: points.txt}
cases:
  - {name: s1_06, scene: funnel.yaml, set: {dem.standing_time.preset: series_1, dem.standing_time.time: 6 min}, seeds: [1, 2, 3], group: series 1, x: 6}
  - {name: s1_26, scene: funnel.yaml, set: {dem.standing_time.preset: series_1, dem.standing_time.time: 26 min}, seeds: [1, 2, 3], group: series 1, x: 26}
  - {name: s1_46, scene: funnel.yaml, set: {dem.standing_time.preset: series_1, dem.standing_time.time: 46 min}, seeds: [1, 2, 3], group: series 1, x: 46}
  - {name: s2_06, scene: funnel.yaml, set: {dem.standing_time.preset: series_2, dem.standing_time.time: 6 min}, seeds: [1, 2, 3], group: series 2, x: 6}
  - {name: s2_11, scene: funnel.yaml, set: {dem.standing_time.preset: series_2, dem.standing_time.time: 11 min}, seeds: [1, 2, 3], group: series 2, x: 11}
  - {name: s2_16, scene: funnel.yaml, set: {dem.standing_time.preset: series_2, dem.standing_time.time: 16 min}, seeds: [1, 2, 3], group: series 2, x: 16}
  - {name: s3_06, scene: funnel.yaml, set: {dem.standing_time.preset: series_3, dem.standing_time.time: 6 min}, seeds: [1, 2, 3], group: series 3, x: 6}
  - {name: s3_11, scene: funnel.yaml, set: {dem.standing_time.preset: series_3, dem.standing_time.time: 11 min}, seeds: [1, 2, 3], group: series 3, x: 11}
  - {name: s3_16, scene: funnel.yaml, set: {dem.standing_time.preset: series_3, dem.standing_time.time: 16 min}, seeds: [1, 2, 3], group: series 3, x: 16}
  - {name: s3_21, scene: funnel.yaml, set: {dem.standing_time.preset: series_3, dem.standing_time.time: 21 min}, seeds: [1, 2, 3], group: series 3, x: 21}
  - {name: s4_06, scene: funnel.yaml, set: {dem.standing_time.preset: series_4, dem.standing_time.time: 6 min}, seeds: [1, 2, 3], group: series 4, x: 6}
  - {name: s4_16, scene: funnel.yaml, set: {dem.standing_time.preset: series_4, dem.standing_time.time: 16 min}, seeds: [1, 2, 3], group: series 4, x: 16}
  - {name: s4_26, scene: funnel.yaml, set: {dem.standing_time.preset: series_4, dem.standing_time.time: 26 min}, seeds: [1, 2, 3], group: series 4, x: 26}
  - {name: s4_36, scene: funnel.yaml, set: {dem.standing_time.preset: series_4, dem.standing_time.time: 36 min}, seeds: [1, 2, 3], group: series 4, x: 36}
  - {name: s4_46, scene: funnel.yaml, set: {dem.standing_time.preset: series_4, dem.standing_time.time: 46 min}, seeds: [1, 2, 3], group: series 4, x: 46}
  # The calibrated set with bond_placement: across_clumps (a clumped particle keeps its bonds), series 1.
  - {name: s1_06_ac, scene: funnel.yaml, set: {dem.standing_time.preset: series_1, dem.standing_time.time: 6 min, dem.standing_time.bond_placement: across_clumps}, seeds: [1, 2, 3], group: series 1 (across clumps), x: 6}
  - {name: s1_26_ac, scene: funnel.yaml, set: {dem.standing_time.preset: series_1, dem.standing_time.time: 26 min, dem.standing_time.bond_placement: across_clumps}, seeds: [1, 2, 3], group: series 1 (across clumps), x: 26}
  - {name: s1_46_ac, scene: funnel.yaml, set: {dem.standing_time.preset: series_1, dem.standing_time.time: 46 min, dem.standing_time.bond_placement: across_clumps}, seeds: [1, 2, 3], group: series 1 (across clumps), x: 46}
  - {name: s1_06_si, scene: funnel.yaml, set: {<<: *table_si, dem.standing_time.preset: series_1, dem.standing_time.time: 6 min}, seeds: [1, 2, 3], group: series 1 (Table SI), x: 6}
  - {name: s1_46_si, scene: funnel.yaml, set: {<<: *table_si, dem.standing_time.preset: series_1, dem.standing_time.time: 46 min}, seeds: [1, 2, 3], group: series 1 (Table SI), x: 46}
  - {name: s2_06_si, scene: funnel.yaml, set: {<<: *table_si, dem.standing_time.preset: series_2, dem.standing_time.time: 6 min}, seeds: [1, 2, 3], group: series 2 (Table SI), x: 6}
  - {name: s2_16_si, scene: funnel.yaml, set: {<<: *table_si, dem.standing_time.preset: series_2, dem.standing_time.time: 16 min}, seeds: [1, 2, 3], group: series 2 (Table SI), x: 16}
  - {name: s3_06_si, scene: funnel.yaml, set: {<<: *table_si, dem.standing_time.preset: series_3, dem.standing_time.time: 6 min}, seeds: [1, 2, 3], group: series 3 (Table SI), x: 6}
  - {name: s3_21_si, scene: funnel.yaml, set: {<<: *table_si, dem.standing_time.preset: series_3, dem.standing_time.time: 21 min}, seeds: [1, 2, 3], group: series 3 (Table SI), x: 21}
  - {name: s4_06_si, scene: funnel.yaml, set: {<<: *table_si, dem.standing_time.preset: series_4, dem.standing_time.time: 6 min}, seeds: [1, 2, 3], group: series 4 (Table SI), x: 6}
  - {name: s4_46_si, scene: funnel.yaml, set: {<<: *table_si, dem.standing_time.preset: series_4, dem.standing_time.time: 46 min}, seeds: [1, 2, 3], group: series 4 (Table SI), x: 46}
experiments:
  - {case: s2_06, metric: flow_time_s, value: 9, source: "ch. 4.5 (total flow time about 9 s; full variant only)"}
  - {case: s2_16, metric: no_flow, value: true, source: ch. 4.5}
  - {case: s3_21, metric: no_flow, value: false, source: ch. 4.5}
  - {case: s4_46, metric: no_flow, value: false, source: ch. 4.5}
  - {case: s1_46, metric: no_flow, value: false, source: "ch. 3.4, 4.5"}
  - {case: s2_16_si, metric: no_flow, value: true, source: ch. 4.5}
  - {case: s3_21_si, metric: no_flow, value: false, source: ch. 4.5}
  - {case: s4_46_si, metric: no_flow, value: false, source: ch. 4.5}
  - {case: s1_46_si, metric: no_flow, value: false, source: "ch. 3.4, 4.5"}
trends:
  - {name: outflow rate falls with standing time (series 1), metric: discharge_rate, order: decreasing, cases: [s1_06, s1_26, s1_46], source: "ch. 3.4, 4.5"}
  - {name: outflow rate falls with standing time (series 2), metric: discharge_rate, order: decreasing, cases: [s2_06, s2_11, s2_16], source: "ch. 3.4, 4.5"}
  - {name: outflow rate falls with standing time (series 3), metric: discharge_rate, order: decreasing, cases: [s3_06, s3_11, s3_16, s3_21], source: "ch. 3.4, 4.5"}
  - {name: outflow rate falls with standing time (series 4), metric: discharge_rate, order: decreasing, cases: [s4_06, s4_16, s4_26, s4_36, s4_46], source: "ch. 3.4, 4.5"}
  - {name: series 4 fastest at 6 min, metric: discharge_rate, order: decreasing, cases: [s4_06, s2_06], source: ch. 3.4}
  - {name: "outflow rate falls with standing time (series 1, across clumps)", metric: discharge_rate, order: decreasing, cases: [s1_06_ac, s1_26_ac, s1_46_ac], source: "ch. 3.4, 4.5"}
  - {name: "outflow rate falls from the first to the last time (series 1, Table SI)", metric: discharge_rate, order: decreasing, cases: [s1_06_si, s1_46_si], source: "ch. 3.4, 4.5"}
  - {name: "outflow rate falls from the first to the last time (series 2, Table SI)", metric: discharge_rate, order: decreasing, cases: [s2_06_si, s2_16_si], source: "ch. 3.4, 4.5"}
  - {name: "outflow rate falls from the first to the last time (series 3, Table SI)", metric: discharge_rate, order: decreasing, cases: [s3_06_si, s3_21_si], source: "ch. 3.4, 4.5"}
  - {name: "outflow rate falls from the first to the last time (series 4, Table SI)", metric: discharge_rate, order: decreasing, cases: [s4_06_si, s4_46_si], source: "ch. 3.4, 4.5"}
  - {name: series 4 fastest at 6 min (Table SI), metric: discharge_rate, order: decreasing, cases: [s4_06_si, s2_06_si], source: ch. 3.4}
