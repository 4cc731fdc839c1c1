# The L-flow's convergence in the particle spacing (issue: converged SPH workability results), for
# tools/compare.py: the twelve cases of compare.yaml (mortars No.5-7; vgm and regularized Bingham
# with Murata's slip resistance, vgm with free-slip and with no-slip walls), each at 10, 5, 3.2 (the
# source's resolution, dissertation 5.4) and 1.6 mm, the full scenes (time.end 30 s). Measures: the
# front at fixed times, the time to reach 100, 200 and 300 mm, the stop time and the final distance;
# the two finest spacings must agree within 5 %. A front that reaches the end wall (700 mm) has no
# converged final distance or stop time: those are not judged for it.
#   /usr/bin/python3 tools/compare.py configs/lflow/convergence.yaml --reuse --threads 2 --doc docs/lflow_results.md
# Runs are kept (and cut-short ones resumed from their checkpoints) with --reuse, so the study spans
# several sittings; --cases picks some (names as below, with @10mm, @5mm, @3.2mm, @1.6mm).
family: lflow_convergence
title: L-flow convergence in the spacing, SPH (2D)
variant: ""
notes: |
  Solver: weakly compressible SPH throughout. The implicit-pressure solver would make the fine
  levels affordable, but with the shipped gate (no adhesion) it goes unstable (quick No.5 vgm at
  0.41 s; Bingham No.5 at 5 mm at 1.1 s, at 3.2 mm at 0.05 s: docs/scenes.md, "Implicit pressure").
  Front: the farthest mortar particle beyond the gate's inner face. Stop time: when the front's speed
  (over 0.5 s) fell below 0.015 m/s for good. Times to reach a distance are interpolated between
  probe samples (every 0.05 s).
refine: {key: sph.spacing, values: [0.01, 0.005, 0.00322581, 0.00161290], labels: [10mm, 5mm, 3.2mm, 1.6mm]}
series_metrics:
  - {csv: front.csv, x: t, y: front, scale: 1000, at: [1, 2, 5, 10, 20], at_key: "front_{}s_mm",
     reach: [100, 200, 300], reach_key: "time_to_{}mm_s"}
metrics:
  - {key: front_distance_mm, label: final distance, unit: mm}
  - {key: front_stop_time_s, label: stop time, unit: s}
  - {key: front_stopped, label: stopped, unit: ""}
  - {key: front_1s_mm, label: front at 1 s, unit: mm}
  - {key: front_2s_mm, label: front at 2 s, unit: mm}
  - {key: front_5s_mm, label: front at 5 s, unit: mm}
  - {key: front_10s_mm, label: front at 10 s, unit: mm}
  - {key: front_20s_mm, label: front at 20 s, unit: mm}
  - {key: time_to_100mm_s, label: time to 100 mm, unit: s}
  - {key: time_to_200mm_s, label: time to 200 mm, unit: s}
  - {key: time_to_300mm_s, label: time to 300 mm, unit: s}
convergence:
  tolerance_pct: 5
  metrics: [front_1s_mm, front_2s_mm, front_5s_mm, front_10s_mm, front_20s_mm, time_to_100mm_s, time_to_200mm_s,
            time_to_300mm_s, front_stop_time_s, front_distance_mm]
  end_wall: {metric: front_distance_mm, value: 700, margin: 10, drop: [front_distance_mm, front_stop_time_s]}
plots:
  - {csv: front.csv, x: t, y: front, scale: 1000, label: front distance from the gate (mm), xlabel: t (s), group_by: base, figure_by: model}
cases:
  - {name: no5_vgm_slip, scene: series5_vgm_slip.yaml, label: "No.5 vgm + slip", model: vgm + slip}
  - {name: no6_vgm_slip, scene: series6_vgm_slip.yaml, label: "No.6 vgm + slip", model: vgm + slip}
  - {name: no7_vgm_slip, scene: series7_vgm_slip.yaml, label: "No.7 vgm + slip", model: vgm + slip}
  - {name: no5_bingham_slip, scene: series5_bingham_slip.yaml, label: "No.5 Bingham + slip", model: Bingham + slip}
  - {name: no6_bingham_slip, scene: series6_bingham_slip.yaml, label: "No.6 Bingham + slip", model: Bingham + slip}
  - {name: no7_bingham_slip, scene: series7_bingham_slip.yaml, label: "No.7 Bingham + slip", model: Bingham + slip}
  - {name: no5_vgm_free_slip, scene: series5_vgm_free_slip.yaml, label: "No.5 vgm, free slip", model: vgm free slip}
  - {name: no6_vgm_free_slip, scene: series6_vgm_free_slip.yaml, label: "No.6 vgm, free slip", model: vgm free slip}
  - {name: no7_vgm_free_slip, scene: series7_vgm_free_slip.yaml, label: "No.7 vgm, free slip", model: vgm free slip}
  - {name: no5_vgm_no_slip, scene: series5_vgm_no_slip.yaml, label: "No.5 vgm, no slip", model: vgm no slip}
  - {name: no6_vgm_no_slip, scene: series6_vgm_no_slip.yaml, label: "No.6 vgm, no slip", model: vgm no slip}
  - {name: no7_vgm_no_slip, scene: series7_vgm_no_slip.yaml, label: "No.7 vgm, no slip", model: vgm no slip}
