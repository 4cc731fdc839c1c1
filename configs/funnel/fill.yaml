# Funnel test, step 1 of 2: filling (dissertation 3.4, 4.4, 4.5). The geometry is this
# project's RECONSTRUCTION (the dissertation's Fig. 3.5 is missing): a conical funnel of top inner
# diameter 100 mm, outlet 20 mm, cone height 71 mm, on a straight outlet tube 20 mm across and 20 mm
# long (0.230 L in the cone, 0.236 L with the tube). The outlet's lower end is at z = 0.100 m; the
# plug closes it there. Particles (r uniform 1-2 mm, rho 2088, Table 4.1 per entity, combined in
# series / by the minimum: k_n = 250, k_s = 100 N/m between particles, about 500, 200 N/m and
# friction 0.2 against the walls; damping ratios C_n = 0.3, C_s = 0.1 of Table 4.2; rolling resistance
# mu_r = 0.1, the calibrated base parameter, docs/calibration_dem.md) start on a 4 mm
# lattice in the cone, the tube and a fill column above the rim (a temporary wall of this step only)
# and settle under the DEM's raised gravity (12.25 m/s^2) with the plug in place. The end state is
# written as points.txt ("x y z r"), the bed of configs/funnel/funnel.yaml, which strikes it off at
# the rim (z = 0.191 m). Every dimension is a parameter; the fill regions keep 2.3 mm (r_max over
# the cos of the cone's half-angle, 29.4 deg) from the walls, and their ends lie between lattice
# planes (multiples of 4 mm) so that no lattice point belongs to two regions: change them together
# with the walls. The column's height (56 mm) is set so that the settled bed reaches the rim.
name: funnel-fill
method: dem
dimension: 3
domain: {min: [-0.06, -0.06, 0.09], max: [0.06, 0.06, 0.26]}
gravity: [0, 0, -12.25]
dem:
  skin: 2 mm               # neighbour search margin: fewer rebuilds while the bed falls (2.4x faster than the 0.4 mm default here)
  walls:
    tube: {cylinder: {base: [0, 0, 0.100], axis: [0, 0, 1], height: 0.020, radius: 0.010, open: true},
           law: linear_rolling, rolling_friction: 0.1, normal_stiffness: 2e6, shear_stiffness: 2e6, friction: 0.4, normal_damping: 0.3, shear_damping: 0.1}
    cone: {cone: {base: [0, 0, 0.120], axis: [0, 0, 1], height: 0.071, base_radius: 0.010, top_radius: 0.050, open: true},
           law: linear_rolling, rolling_friction: 0.1, normal_stiffness: 2e6, shear_stiffness: 2e6, friction: 0.4, normal_damping: 0.3, shear_damping: 0.1}
    column: {cylinder: {base: [0, 0, 0.191], axis: [0, 0, 1], height: 0.069, radius: 0.050, open: true},
             law: linear_rolling, rolling_friction: 0.1, normal_stiffness: 2e6, shear_stiffness: 2e6, friction: 0.4, normal_damping: 0.3, shear_damping: 0.1}
    plug: {plane: {point: [0, 0, 0.100], normal: [0, 0, 1], extent: 0.06},
           law: linear_rolling, rolling_friction: 0.1, normal_stiffness: 2e6, shear_stiffness: 2e6, friction: 0.4, normal_damping: 0.3, shear_damping: 0.1}
materials:
  paste: {density: 2088, law: linear_rolling, rolling_friction: 0.1, normal_stiffness: 500, shear_stiffness: 200, friction: 0.2,
          normal_damping: 0.3, shear_damping: 0.1}
regions:
  - {name: tube, material: paste, radius: {min: 1 mm, max: 2 mm}, spacing: 4 mm,
     cylinder: {base: [0, 0, 0.102], axis: [0, 0, 1], height: 0.020, radius: 0.0075}}
  - {name: cone, material: paste, radius: {min: 1 mm, max: 2 mm}, spacing: 4 mm,
     cone: {base: [0, 0, 0.122], axis: [0, 0, 1], height: 0.068, base_radius: 0.0087, top_radius: 0.0471}}
  - {name: column, material: paste, radius: {min: 1 mm, max: 2 mm}, spacing: 4 mm,
     cylinder: {base: [0, 0, 0.190], axis: [0, 0, 1], height: 0.056, radius: 0.0475}}
# quick (CI; configs/funnel/compare.yaml's default variant): the tube, the cone and one lattice layer of the column,
# 0.4 s of settling; the funnel's quick variant strikes this bed off at z = 0.150 m.
variants:
  quick: {regions.2.cylinder.height: 0.004, time.end: 0.4}
time: {end: 0.8}
output: {vtk: false, points: true, probe_interval: 0.01}
run: {seed: 1}
