# The funnel family of issue 6 (SPEC §5.3): which series, standing times and seeds to run, and
# how. Read by tools/funnel_family.py (and the comparison tool). Each case is one run of
# `scene` with the `set` overrides, on the bed that `fill` settled with the same seed.
fill: configs/funnel/fill.yaml          # run once per seed; its points.txt is the bed
scene: configs/funnel/funnel.yaml       # regions.0.points is set to that bed
seeds: [1, 2, 3]                        # run.seed: radii of the fill, clump seeds of the case
series:
  - {series: 1, preset: series_1, times_min: [6, 26, 46]}
  - {series: 2, preset: series_2, times_min: [6, 11, 16]}
  - {series: 3, preset: series_3, times_min: [6, 11, 16, 21]}
  - {series: 4, preset: series_4, times_min: [6, 16, 26, 36, 46]}
# What the dissertation states per series (SPEC §5.3), for the comparison.
experiment:
  - {series: 2, time_min: 6, flow_time_s: 9, note: "total flow time about 9 s (ch. 4.5)"}
  - {series: 2, time_min: 16, no_flow: true, note: "could not flow out at 16 min"}
  - {series: 3, time_min: 21, no_flow: false, note: "flows at 6-21 min, no flow after 21 min"}
  - {series: 4, time_min: 46, no_flow: false, note: "still flows at 46 min"}
  - {series: 1, time_min: 46, no_flow: false, note: "flows at 6, 26, 46 min, rate falling"}
# The variants (`cfsim run --variant NAME` on both scenes; none for full): `full` is the scenes as
# written (the dissertation's geometry, r 1-2 mm, about 8 700 particles after the strike-off);
# `quick` (CI) keeps the particles and the funnel (so the outlet is still 5 to 10 particle
# diameters across, which is what clogging depends on) but fills only the tube and the lowest
# 30 mm of the cone: a fill column of one lattice layer, 0.4 s of settling, struck off at
# z = 0.150 m (about 1 500 particles, 50 g). A granular discharge rate hardly depends on the
# height of the fill (Beverloo), but the flow lasts a fraction as long, so the flow times and
# masses of quick are not the experiment's.
variants: [full, quick]
