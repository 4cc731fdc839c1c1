# A small 2D dam break of a Herschel–Bulkley paste, with the law from this folder's plugin. Runs in
# a few seconds. Build the plugin (README.md), then
#   CFSIM_PLUGIN_PATH=<plugin build folder> cfsim run scene.yaml -o out
# (or list the folder under plugin_paths:, relative to this file).
name: herschel_bulkley_dam_break
description: 0.1 m x 0.1 m column of a shear-thinning yield-stress paste slumping in a 0.4 m tank
method: sph
dimension: 2
domain: {min: [-0.05, -0.05], max: [0.45, 0.3]}
gravity: [0, -9.81]
sph:
  spacing: 0.01
  smoothing_ratio: 1.3
  sound_speed: 15
  artificial_viscosity: 0.1
materials:
  paste: {law: herschel_bulkley, density: 2000, yield_stress: 20, consistency: 5, flow_index: 0.6,
          regularization_time: "100 s", min_shear_rate: "0.01 1/s"}
boundaries:
  tank: {}
regions:
  - {name: column, material: paste, box: {min: [0.01, 0.01], max: [0.1, 0.1]}, pressure: hydrostatic}
  - {name: tank, boundary: tank, walls: {min: [0, 0], max: [0.4, 0.25], sides: [x-, x+, y-], layers: auto}}
time: {end: 0.2}
output: {vtk_interval: 0.05, probe_interval: 0.01}
probes:
  - {type: front, name: front, axis: x, origin: 0}
