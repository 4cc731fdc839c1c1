# Flow-table test (JIS R 5201 mortar flow, no jolting) of mortar series 1 in the standing-time DEM
# (dissertation §3.3, §4.2-4.4, Tables 4.1-4.3). The geometry is this project's reconstruction, not the
# dissertation's (its figures are missing): a truncated cone, inner diameter 100 mm at the bottom
# (on the table), 70 mm at the top, 60 mm high (0.344 L), on a 500 mm table; every dimension is a
# value below. Experiment: spread 210 mm (Table 3.1), the DEM calibration target.
#
# Fill: a settling stage (top-level settle:). Particles (r uniform 1-2 mm, rho 2088 kg/m^3) start
# on a loose jittered lattice in the cone and in a fill collar (an open tube of the cone's top
# diameter, there only while settling) above it, fall under the raised DEM gravity (12.25 m/s^2,
# dissertation §4.4) with the cone held, until the mean kinetic energy per particle falls below the bound;
# the bed is struck off level with the cone's rim (centres above 60 mm removed), the clock starts
# at 0, and then the standing-time set-up (clumps, bonds) is made in the settled contacts.
# Contacts: Table 4.1 per entity combined by series_min (particle-particle k_n 250, k_s 100 N/m,
# friction 0.2; particle-wall k_n ~500, k_s ~200 N/m, friction 0.2), damping ratios C_n 0.3,
# C_s 0.1 (Table 4.2), with rolling resistance (law linear_rolling) of coefficient mu_r = 0.1 on
# every entity: the one calibrated base parameter (docs/calibration_dem.md; spheres without it
# have a bounded angle of repose). A parallel bond (Tables 4.2, 4.3 read as SI, in parallel with
# the linear contact) between the free touching particles with k(t) of the standing-time model at
# the first test time, 6 min.
# Run: the cone is lifted vertically at 100/3 mm/s (its rim clears the 60 mm pile within 1.8 s,
# it stops 100 mm up at 3 s); the run ends when the spreading has stopped (spread probe: radius
# changing by < 5 mm/s over 0.5 s, looked for from 3 s on).
# Quick variant (CI, `--variant quick`): r 2-4 mm, 8x fewer particles (lattice 8.2 mm), a 2.8x larger
# time step, the spread probe's gap 20 mm;
# clumps of 10 and the bond radius scale with r, so the bed is coarser in every respect (its rolling
# resistance is calibrated at that size, below), and its
# spread is reported, not compared with 210 mm.
name: flow-table-dem-series-1
description: JIS flow table, mortar series 1 at 6 min, standing-time DEM, filled by settling
method: dem
dimension: 3
# Wide: a sphere that leaves the heap rolls on to the fence; the spread probe ignores it.
domain: {min: [-1.0, -1.0, -0.005], max: [1.0, 1.0, 0.42]}
gravity: [0, 0, -12.25]
settle:
  until_kinetic_energy: 1.0e-9 J   # mean per particle: v_rms ~ 8 mm/s for the mean grain
  max_time: 2.5 s
  damping: 0.7                     # local damping while settling only: a packing step, not physics
  strike_off: 0.06                 # struck off level with the cone's rim
dem:
  safety_factor: 0.5               # of sqrt(m_min/k_max): 0.25 of the Verlet limit 2 sqrt(m/k)
  walls:
    table: {plane: {point: [0, 0, 0], normal: [0, 0, 1]}, law: linear_rolling, rolling_friction: 0.1, normal_stiffness: 2.0e6,
            shear_stiffness: 2.0e6, friction: 0.4, normal_damping: 0.3, shear_damping: 0.1}
    cone:
      cone: {base: [0, 0, 0], axis: [0, 0, 1], height: 0.06, base_radius: 0.05, top_radius: 0.035, open: true}
      motion: [{until: 3, velocity: [0, 0, 0.0333333]}]
      law: linear_rolling
      rolling_friction: 0.1
      normal_stiffness: 2.0e6
      shear_stiffness: 2.0e6
      friction: 0.4
      normal_damping: 0.3
      shear_damping: 0.1
    # A fence far outside any spread: a grain that leaves the heap rolls on
    # and would otherwise leave the domain, which ends the run; the spread probe ignores it anyway.
    fence: {cylinder: {base: [0, 0, 0], axis: [0, 0, 1], height: 0.05, radius: 0.95, open: true}, law: linear_rolling, rolling_friction: 0.1,
            normal_stiffness: 2.0e6, shear_stiffness: 2.0e6, friction: 0.4, normal_damping: 0.3, shear_damping: 0.1}
    collar:
      cylinder: {base: [0, 0, 0.06], axis: [0, 0, 1], height: 0.35, radius: 0.035, open: true}
      stage: settle
      law: linear_rolling
      rolling_friction: 0.1
      normal_stiffness: 2.0e6
      shear_stiffness: 2.0e6
      friction: 0.4
      normal_damping: 0.3
      shear_damping: 0.1
  standing_time:
    preset: series_1
    time: 6 min
    clump_size: 10
    clump_gap: 0.1 mm
  contacts:
    # Table 4.2 as SI (k_0 A ~ 0.01 N/m: the standing time acts through the clumps; docs/calibration_dem.md).
    - {between: [mortar, mortar], law: parallel_bond, add: true, radius_multiplier: 0.5, normal_stiffness: 5500,
       shear_stiffness: 600, tensile_strength: 550, shear_strength: 22, stiffness_radius: 2 mm, bond_gap: 0.1 mm}
materials:
  mortar: {density: 2088, law: linear_rolling, rolling_friction: 0.1, normal_stiffness: 500, shear_stiffness: 200, friction: 0.2,
           normal_damping: 0.3, shear_damping: 0.1}
regions:
  # The cone, kept 2.6 mm off its wall and 2.5 mm off the table; the collar's column above it.
  - name: cone_fill
    material: mortar
    radius: {min: 1 mm, max: 2 mm}
    spacing: 4.4 mm
    jitter: 0.2 mm
    cone: {base: [0, 0, 0.0025], axis: [0, 0, 1], height: 0.0575, base_radius: 0.0468, top_radius: 0.0324}
  - name: collar_fill
    material: mortar
    radius: {min: 1 mm, max: 2 mm}
    spacing: 4.4 mm
    jitter: 0.2 mm
    cylinder: {base: [0, 0, 0.0605], axis: [0, 0, 1], height: 0.3, radius: 0.0324}
probes:
  - {type: spread, name: spread, table: 0, centre: [0, 0], after: 3}
time: {end: 20}
output: {vtk: true, vtk_interval: 1.0, probe_interval: 0.02, checkpoint_interval: 5 min}
run: {seed: 1}
variants:
  quick:
    regions.0.radius: {min: 2 mm, max: 4 mm}
    regions.0.spacing: 8.2 mm
    regions.0.jitter: 0.1 mm
    regions.0.cone: {base: [0, 0, 0.0045], axis: [0, 0, 1], height: 0.0555, base_radius: 0.0446, top_radius: 0.0304}
    regions.1.radius: {min: 2 mm, max: 4 mm}
    regions.1.spacing: 8.2 mm
    regions.1.jitter: 0.1 mm
    regions.1.cylinder: {base: [0, 0, 0.0605], axis: [0, 0, 1], height: 0.3, radius: 0.0304}
    dem.contacts.0.stiffness_radius: 4 mm
    # The rolling resistance calibrated at this size (docs/calibration_dem.md): 0.028 since bonds stay
    # until they break (0.088 when a bond was dropped as its pair left the neighbour list).
    materials.mortar.rolling_friction: 0.028
    dem.walls.table.rolling_friction: 0.028
    dem.walls.cone.rolling_friction: 0.028
    dem.walls.fence.rolling_friction: 0.028
    dem.walls.collar.rolling_friction: 0.028
    probes.0.gap: 0.02
    output.vtk: false
