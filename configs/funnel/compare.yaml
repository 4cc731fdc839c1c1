# The funnel family for tools/compare.py: series 1-4 at the dissertation's standing
# times, three seeds each. The prepare step settles one bed per seed (the fill); every case of that
# seed runs on it. Geometry reconstructed (the source's Fig. 3.5 is missing). Three parameter sets:
#  * sNN_MM: the calibrated base set the scenes carry (Tables 4.2/4.3 read as SI, rolling
#    resistance mu_r = 0.1 calibrated on the series 1 flow-table spread; docs/calibration_dem.md;
#    never on a funnel result);
#  * s1_MM_nr: the same without rolling resistance (mu_r = 0: the linear contact alone), series 1
#    at the first and the last time: what the rolling resistance does to the funnel;
#  * s1_MM_f45: the first base set (docs/calibration_dem.md, "The first base set"): Tables 4.2/4.3
#    times the unit factor 45 and no rolling resistance, series 1 (on the same beds, settled with
#    mu_r = 0.1).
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
# Every entity of the funnel scene with no rolling resistance (the _nr and _f45 cases).
no_rolling: &no_rolling {materials.paste.rolling_friction: 0, dem.walls.tube.rolling_friction: 0, dem.walls.cone.rolling_friction: 0,
                         dem.walls.plug.rolling_friction: 0, dem.walls.floor.rolling_friction: 0, dem.walls.x_lo.rolling_friction: 0,
                         dem.walls.x_hi.rolling_friction: 0, dem.walls.y_lo.rolling_friction: 0, dem.walls.y_hi.rolling_friction: 0}
# The first base set: no rolling resistance, and the bonds of Tables 4.2/4.3 times 45.
factor_45: &factor_45 {<<: *no_rolling, dem.contacts.0.normal_stiffness: 247500, dem.contacts.0.shear_stiffness: 27000,
                       dem.contacts.0.tensile_strength: 24750, dem.contacts.0.shear_strength: 990,
                       dem.standing_time.bond_stiffness_growth_scale: 45}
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
  # Without rolling resistance, series 1.
  - {name: s1_06_nr, scene: funnel.yaml, set: {<<: *no_rolling, dem.standing_time.preset: series_1, dem.standing_time.time: 6 min}, seeds: [1, 2, 3], group: series 1 (no rolling resistance), x: 6}
  - {name: s1_46_nr, scene: funnel.yaml, set: {<<: *no_rolling, dem.standing_time.preset: series_1, dem.standing_time.time: 46 min}, seeds: [1, 2, 3], group: series 1 (no rolling resistance), x: 46}
  # The first base set (bond factor 45, no rolling resistance), series 1.
  - {name: s1_06_f45, scene: funnel.yaml, set: {<<: *factor_45, dem.standing_time.preset: series_1, dem.standing_time.time: 6 min}, seeds: [1, 2, 3], group: series 1 (first base set), x: 6}
  - {name: s1_26_f45, scene: funnel.yaml, set: {<<: *factor_45, dem.standing_time.preset: series_1, dem.standing_time.time: 26 min}, seeds: [1, 2, 3], group: series 1 (first base set), x: 26}
  - {name: s1_46_f45, scene: funnel.yaml, set: {<<: *factor_45, dem.standing_time.preset: series_1, dem.standing_time.time: 46 min}, seeds: [1, 2, 3], group: series 1 (first base set), x: 46}
experiments:
  - {case: s2_06, metric: flow_time_s, value: 9, source: "ch. 4.5 (total flow time about 9 s; full variant only)"}
  - {case: s2_16, metric: no_flow, value: true, source: ch. 4.5}
  - {case: s3_21, metric: no_flow, value: false, source: ch. 4.5}
  - {case: s4_46, metric: no_flow, value: false, source: ch. 4.5}
  - {case: s1_46, metric: no_flow, value: false, source: "ch. 3.4, 4.5"}
  - {case: s1_46_f45, metric: no_flow, value: false, source: "ch. 3.4, 4.5"}
trends:
  - {name: outflow rate falls with standing time (series 1), metric: discharge_rate, order: decreasing, cases: [s1_06, s1_26, s1_46], source: "ch. 3.4, 4.5"}
  - {name: outflow rate falls with standing time (series 2), metric: discharge_rate, order: decreasing, cases: [s2_06, s2_11, s2_16], source: "ch. 3.4, 4.5"}
  - {name: outflow rate falls with standing time (series 3), metric: discharge_rate, order: decreasing, cases: [s3_06, s3_11, s3_16, s3_21], source: "ch. 3.4, 4.5"}
  - {name: outflow rate falls with standing time (series 4), metric: discharge_rate, order: decreasing, cases: [s4_06, s4_16, s4_26, s4_36, s4_46], source: "ch. 3.4, 4.5"}
  - {name: outflow rate falls from the first to the last time (series 1), metric: discharge_rate, order: decreasing, cases: [s1_06, s1_46], source: "ch. 3.4, 4.5"}
  - {name: outflow rate falls from the first to the last time (series 2), metric: discharge_rate, order: decreasing, cases: [s2_06, s2_16], source: "ch. 3.4, 4.5"}
  - {name: outflow rate falls from the first to the last time (series 3), metric: discharge_rate, order: decreasing, cases: [s3_06, s3_21], source: "ch. 3.4, 4.5"}
  - {name: outflow rate falls from the first to the last time (series 4), metric: discharge_rate, order: decreasing, cases: [s4_06, s4_46], source: "ch. 3.4, 4.5"}
  - {name: series 4 fastest at 6 min, metric: discharge_rate, order: decreasing, cases: [s4_06, s2_06], source: ch. 3.4}
  - {name: "series 3 faster than series 2 at 11 min", metric: discharge_rate, order: decreasing, cases: [s3_11, s2_11], source: ch. 3.4}
  - {name: "series 4 faster than series 2 and 3 at 16 min", metric: discharge_rate, order: decreasing, cases: [s4_16, s3_16, s2_16], source: ch. 3.4}
  - {name: "outflow rate falls from the first to the last time (series 1, no rolling resistance)", metric: discharge_rate, order: decreasing, cases: [s1_06_nr, s1_46_nr], source: "ch. 3.4, 4.5"}
  - {name: "outflow rate falls with standing time (series 1, first base set)", metric: discharge_rate, order: decreasing, cases: [s1_06_f45, s1_26_f45, s1_46_f45], source: "ch. 3.4, 4.5"}
