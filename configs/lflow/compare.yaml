# The L-flow family for tools/compare.py (dissertation §3.5, §5.4): mortars No.5-7 (series 5-7), each with
# VGM and regularized Bingham against Murata's wall slip resistance, and VGM with free-slip and with
# no-slip walls. The dissertation's curves are in missing figures: its numbers are only the stop
# criterion, the orderings below and the ±12 % (VGM) / -20..+22 % (Bingham) bands against curves we
# do not have. "about 6 cm" for the final distances of No.6 and No.7 is read as 60 cm (the
# 2.5 L spread over a 100 mm channel); it is the one number, and an uncertain one.
family: lflow
title: L-flow, SPH (2D)
variant: quick
notes: |
  Final front distance from the gate's inner face; the run ends when the front has moved slower than
  0.015 m/s over 0.5 s once the gate is up (2.5 s), or at the end wall (700 mm). τ_f* and η_t
  means are over the moving mortar (speed > 0.015 m/s); η_t at the first and the last sample.
metrics:
  - {key: front_distance_mm, label: final distance, unit: mm}
  - {key: front_stop_time_s, label: stop time, unit: s}
  - {key: front_stopped, label: stopped, unit: ""}
  - {key: tau_f_star_1s, label: "mean τ_f* at 1 s", unit: Pa}
  - {key: tau_f_star_5s, label: "mean τ_f* at 5 s", unit: Pa}
  - {key: vgm_means_eta_t_first, label: "mean η_t first", unit: Pa·s}
  - {key: vgm_means_eta_t_last, label: "mean η_t last", unit: Pa·s}
series_metrics:
  # τ_f* over the moving mortar at fixed times (the probe's "first" sample is the column's top, σ_n = 0).
  - {csv: vgm_means.csv, x: t, y: tau_f_star, at: [1, 5], at_key: "tau_f_star_{}s"}
plots:
  - {csv: front.csv, x: t, y: front, scale: 1000, label: front distance from the gate (mm), xlabel: t (s), group_by: model}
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
experiments:
  - {case: no5_vgm_slip, metric: front_stopped, value: true, source: "ch. 5.4: every L-flow stops"}
  - {case: no6_vgm_slip, metric: front_stopped, value: true, source: "ch. 5.4"}
  - {case: no7_vgm_slip, metric: front_stopped, value: true, source: "ch. 5.4"}
  - {case: no6_vgm_slip, metric: front_distance_mm, value: 600, source: "ch. 5.4 'about 6 cm', read as 60 cm"}
  - {case: no7_vgm_slip, metric: front_distance_mm, value: 600, source: "ch. 5.4 'about 6 cm', read as 60 cm"}
trends:
  - {name: "final distance grows with W/C, VGM + slip", metric: front_distance_mm, order: increasing,
     cases: [no5_vgm_slip, no6_vgm_slip, no7_vgm_slip], source: "ch. 5.4, corrected (the text prints the reverse)"}
  - {name: "final distance grows with W/C, Bingham + slip", metric: front_distance_mm, order: increasing,
     cases: [no5_bingham_slip, no6_bingham_slip, no7_bingham_slip], source: "ch. 5.4, corrected (the text prints the reverse)"}
  - {name: "No.6: VGM goes slightly further than Bingham", metric: front_distance_mm, order: increasing,
     cases: [no6_bingham_slip, no6_vgm_slip], source: "ch. 5.4"}
  - {name: "No.7: VGM goes slightly further than Bingham", metric: front_distance_mm, order: increasing,
     cases: [no7_bingham_slip, no7_vgm_slip], source: "ch. 5.4"}
  - {name: "No.5: no-slip walls hold the mortar back against slip", metric: front_distance_mm, order: increasing,
     cases: [no5_vgm_no_slip, no5_vgm_slip], source: "ch. 5.4: without slip resistance No.5 and No.6 are clearly off"}
  - {name: "No.6: no-slip walls hold the mortar back against slip", metric: front_distance_mm, order: increasing,
     cases: [no6_vgm_no_slip, no6_vgm_slip], source: "ch. 5.4"}
  - {name: "τ_f* falls with flow time (No.5)", case: no5_vgm_slip, order: decreasing,
     metrics: [tau_f_star_1s, tau_f_star_5s], source: "ch. 5.4"}
  - {name: "τ_f* falls with flow time (No.6)", case: no6_vgm_slip, order: decreasing,
     metrics: [tau_f_star_1s, tau_f_star_5s], source: "ch. 5.4"}
  - {name: "τ_f* falls with flow time (No.7)", case: no7_vgm_slip, order: decreasing,
     metrics: [tau_f_star_1s, tau_f_star_5s], source: "ch. 5.4"}
  - {name: "mean η_t falls for No.5", case: no5_vgm_slip, order: decreasing,
     metrics: [vgm_means_eta_t_first, vgm_means_eta_t_last], source: "ch. 5.4 (η/cos θ changes by 4 %)"}
