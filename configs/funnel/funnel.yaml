# Funnel test, step 2 of 2: the outflow of the standing-time DEM (the funnel flow of
# dissertation 3.4, 4.5). The geometry is this project's RECONSTRUCTION (Fig. 3.5 of the source is
# missing): a conical funnel, top inner diameter 100 mm, outlet 20 mm, cone height 71 mm, on a
# straight outlet tube 20 mm across and 20 mm long whose lower end is at z = 0.100 m; both walls are
# open surfaces (no end caps). Every dimension is a parameter; configs/funnel/fill.yaml has the same
# walls and must change with them. The bed is the settled fill of fill.yaml (points.txt of that run,
# same run.seed), struck off at the rim: `minus` drops every particle whose centre is above
# z = 0.191 m. At t = 0 the standing-time model (dem.standing_time: the series' Table 4.3 preset
# and the standing time) turns N_h particles into clumps of 10 and bonds the free touching pairs,
# and the plug is pulled (active_until: 0, so the outlet is open from the first step; give it a
# later time to hold the bed). The balance probe weighs what has passed below the outlet's end
# (z = 0.100 m) and ends the run when the funnel is empty or the flow has stopped. The outflow falls
# 90 mm onto the floor of a 190 x 190 mm box.
# Particles: Table 4.1 per entity, combined in series / by the minimum (between two particles
# k_n 250, k_s 100 N/m, friction 0.2; particle-wall about 500, 200 N/m, friction 0.2), damping
# ratios C_n 0.3, C_s 0.1 (Table 4.2), rolling resistance mu_r = 0.1 on every entity (law
# linear_rolling: the calibrated base parameter of the flow table, docs/calibration_dem.md,
# calibrated on the series 1 spread at this particle size, r 1-2 mm, and never on a funnel result),
# and between the free touching particles a parallel bond beside the linear contact (`add: true`)
# with k(t) of 4-27, 4-28, Tables 4.2/4.3 read as SI. The quick variant keeps the particle size,
# so it keeps the base set.
# Cases (series, standing times, seeds, both bond sets): configs/funnel/compare.yaml;
# `tools/compare.py configs/funnel` runs them.
name: funnel
method: dem
dimension: 3
domain: {min: [-0.1, -0.1, 0.0], max: [0.1, 0.1, 0.2]}
gravity: [0, 0, -12.25]
dem:
  # A bond holds until it breaks (0.1 m of opening: sigma_c / k_n of Table 4.2), also when its grains
  # have moved beyond the neighbour list: a grain that falls through the outlet may stay bonded.
  skin: 2 mm               # neighbour search margin: fewer rebuilds while the bed falls (2.4x faster than the 0.4 mm default here)
  walls:
    tube: {cylinder: {base: [0, 0, 0.100], axis: [0, 0, 1], height: 0.020, radius: 0.010, open: true},
           law: linear_rolling, rolling_friction: 0.1, normal_stiffness: 2e6, shear_stiffness: 2e6, friction: 0.4, normal_damping: 0.3, shear_damping: 0.1}
    cone: {cone: {base: [0, 0, 0.120], axis: [0, 0, 1], height: 0.071, base_radius: 0.010, top_radius: 0.050, open: true},
           law: linear_rolling, rolling_friction: 0.1, normal_stiffness: 2e6, shear_stiffness: 2e6, friction: 0.4, normal_damping: 0.3, shear_damping: 0.1}
    plug: {plane: {point: [0, 0, 0.100], normal: [0, 0, 1], extent: 0.1}, active_until: 0,
           law: linear_rolling, rolling_friction: 0.1, normal_stiffness: 2e6, shear_stiffness: 2e6, friction: 0.4, normal_damping: 0.3, shear_damping: 0.1}
    floor: {plane: {point: [0, 0, 0.010], normal: [0, 0, 1], extent: 0.1},
            law: linear_rolling, rolling_friction: 0.1, normal_stiffness: 2e6, shear_stiffness: 2e6, friction: 0.4, normal_damping: 0.3, shear_damping: 0.1}
    x_lo: {plane: {point: [-0.095, 0, 0], normal: [1, 0, 0], extent: 0.1},
           law: linear_rolling, rolling_friction: 0.1, normal_stiffness: 2e6, shear_stiffness: 2e6, friction: 0.4, normal_damping: 0.3, shear_damping: 0.1}
    x_hi: {plane: {point: [0.095, 0, 0], normal: [-1, 0, 0], extent: 0.1},
           law: linear_rolling, rolling_friction: 0.1, normal_stiffness: 2e6, shear_stiffness: 2e6, friction: 0.4, normal_damping: 0.3, shear_damping: 0.1}
    y_lo: {plane: {point: [0, -0.095, 0], normal: [0, 1, 0], extent: 0.1},
           law: linear_rolling, rolling_friction: 0.1, normal_stiffness: 2e6, shear_stiffness: 2e6, friction: 0.4, normal_damping: 0.3, shear_damping: 0.1}
    y_hi: {plane: {point: [0, 0.095, 0], normal: [0, -1, 0], extent: 0.1},
           law: linear_rolling, rolling_friction: 0.1, normal_stiffness: 2e6, shear_stiffness: 2e6, friction: 0.4, normal_damping: 0.3, shear_damping: 0.1}
  standing_time:
    preset: series_1
    time: 26 min
    clump_size: 10
    clump_gap: 0.1 mm
  contacts:
    # Table 4.2 as SI (docs/calibration_dem.md).
    - {between: [paste, paste], law: parallel_bond, add: true, radius_multiplier: 0.5, normal_stiffness: 5500,
       shear_stiffness: 600, tensile_strength: 550, shear_strength: 22, stiffness_radius: 2 mm, bond_gap: 0.1 mm}
materials:
  paste: {density: 2088, law: linear_rolling, rolling_friction: 0.1, normal_stiffness: 500, shear_stiffness: 200, friction: 0.2,
          normal_damping: 0.3, shear_damping: 0.1}
regions:
  - name: bed
    material: paste
    points: fill_points.txt   # set to the points.txt of the fill run (tools/compare.py does)
    minus: [{box: {min: [-0.1, -0.1, 0.191], max: [0.1, 0.1, 0.3]}}]
probes:
  - {type: balance, name: balance, level: 0.100, start: 0, flow_fraction: 0.95, stall_time: 1.0, empty_fraction: 0.01}
# quick (CI): on the quick fill, struck off 41 mm lower (z = 0.150 m): the tube and the lowest
# 30 mm of the cone, about 1 500 particles. It keeps the particles and the funnel, so the outlet is
# still 5 to 10 particle diameters across (what clogging depends on); a granular discharge rate
# hardly depends on the fill height (Beverloo), but the flow lasts a fraction as long, so the flow
# times and masses of quick are not the experiment's.
variants:
  quick: {regions.0.minus.0.box.min.2: 0.150}
time: {end: 40}
output: {vtk: false, probe_interval: 0.02}
run: {seed: 1}
