# The standing-time set-up of the td-DEM (framework/methods/dem/STANDING_TIME.md): 512
# touching spheres (radius 1 mm on a 2 mm lattice, 8 x 8 x 8) of the series-1 mortar after 26 min.
# At set-up N_h = 512 N_h/N (4-23) particles become clumps of 5 touching particles, every pair of
# free touching particles gets a parallel bond with k_n(t), k_s(t) (4-27, 4-28). No gravity: the
# bed stays where it is for the few steps the test runs (tests/verification/test_dem_standing_time.cpp).
name: dem-standing-time
method: dem
dimension: 3
domain: {min: [-0.001, -0.001, -0.001], max: [0.017, 0.017, 0.017]}
gravity: [0, 0, 0]
dem:
  standing_time:
    preset: series_1
    time: 26 min
    clump_size: 5
    clump_gap: 0.05 mm
  contacts:
    - {between: [paste, paste], law: parallel_bond, preset: cao2018, stiffness_radius: 1 mm, bond_gap: 0.05 mm}
materials:
  paste: {density: 2000}
regions:
  - name: bed
    material: paste
    radius: 1 mm
    spacing: 2 mm
    box: {min: [0.0005, 0.0005, 0.0005], max: [0.0155, 0.0155, 0.0155]}
time: {end: 0.03}
output: {vtk: false}
run: {seed: 1}
