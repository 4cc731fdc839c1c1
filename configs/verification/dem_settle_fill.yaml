# The settle stage (top-level settle:) filling a container, then the standing-time set-up in the
# settled bed. About 900 spheres (r uniform 1-1.5 mm) start on a jittered lattice in a cup (an
# open cylinder, radius 15 mm, 20 mm high, on a floor) and in a fill collar above it that exists
# only while settling; they fall with the cup held until the mean kinetic energy per particle is
# below 1e-9 J, the bed is struck off at the rim (20 mm), the clock starts at 0, series 1 at 26 min
# clumps N_h/N = 8.2 % of the settled particles and bonds the free touching pairs, and the cup is
# lifted. Tests: tests/verification/test_dem_settle.cpp, tests/unit/test_restart.cpp.
name: dem-settle-fill
method: dem
dimension: 3
domain: {min: [-0.25, -0.25, -0.002], max: [0.25, 0.25, 0.12]}  # wide: grains that roll off the heap
gravity: [0, 0, -12.25]
settle:
  until_kinetic_energy: 1.0e-9 J
  max_time: 1.5 s
  damping: 0.7
  strike_off: 0.02
dem:
  safety_factor: 0.5
  walls:
    floor: {plane: {point: [0, 0, 0], normal: [0, 0, 1]}, law: linear, normal_stiffness: 2.0e6, shear_stiffness: 2.0e6,
            friction: 0.4, normal_damping: 0.3, shear_damping: 0.1}
    cup:
      cylinder: {base: [0, 0, 0], axis: [0, 0, 1], height: 0.02, radius: 0.015, open: true}
      motion: [{until: 0.5, velocity: [0, 0, 0.05]}]
      law: linear
      normal_stiffness: 2.0e6
      shear_stiffness: 2.0e6
      friction: 0.4
      normal_damping: 0.3
      shear_damping: 0.1
    collar:
      cylinder: {base: [0, 0, 0.02], axis: [0, 0, 1], height: 0.1, radius: 0.015, open: true}
      stage: settle
      law: linear
      normal_stiffness: 2.0e6
      shear_stiffness: 2.0e6
      friction: 0.4
      normal_damping: 0.3
      shear_damping: 0.1
  standing_time: {preset: series_1, time: 26 min, clump_size: 10, clump_gap: 0.1 mm}
  contacts:
    - {between: [mortar, mortar], law: parallel_bond, add: true, preset: cao2018, stiffness_radius: 1.5 mm, bond_gap: 0.1 mm}
materials:
  mortar: {density: 2088, law: linear, normal_stiffness: 500, shear_stiffness: 200, friction: 0.2,
           normal_damping: 0.3, shear_damping: 0.1}
regions:
  - name: fill
    material: mortar
    radius: {min: 1 mm, max: 1.5 mm}
    spacing: 3.3 mm
    jitter: 0.15 mm
    cylinder: {base: [0, 0, 0.002], axis: [0, 0, 1], height: 0.1, radius: 0.0128}
probes:
  - {type: spread, name: spread, table: 0, centre: [0, 0], end_run: false}
time: {end: 0.2}
output: {vtk: false, probe_interval: 0.01}
run: {seed: 3}
