# 64 spheres dropped into a small box, with Hertz-Mindlin contacts from this folder's plugin
# (hertz.cpp). Runs in a second. Build the plugin (README.md), then
#   CFSIM_PLUGIN_PATH=<plugin build folder> cfsim run scene_hertz.yaml -o out
name: hertz_box
description: 64 elastic spheres (E = 10 MPa, friction 0.5) dropped into a 20 mm box, with local damping to settle them
method: dem
dimension: 3
domain: {min: [-0.001, -0.001, -0.001], max: [0.021, 0.021, 0.04]}
gravity: [0, 0, -9.81]
dem:
  damping: 0.3
  walls:
    floor: {plane: {point: [0, 0, 0], normal: [0, 0, 1]}, law: hertz, youngs_modulus: 1e7, poisson_ratio: 0.3, friction: 0.5, stiffness_radius: 1 mm}
    x_lo: {plane: {point: [0, 0, 0], normal: [1, 0, 0]}, law: hertz, youngs_modulus: 1e7, poisson_ratio: 0.3, friction: 0.5, stiffness_radius: 1 mm}
    x_hi: {plane: {point: [0.02, 0, 0], normal: [-1, 0, 0]}, law: hertz, youngs_modulus: 1e7, poisson_ratio: 0.3, friction: 0.5, stiffness_radius: 1 mm}
    y_lo: {plane: {point: [0, 0, 0], normal: [0, 1, 0]}, law: hertz, youngs_modulus: 1e7, poisson_ratio: 0.3, friction: 0.5, stiffness_radius: 1 mm}
    y_hi: {plane: {point: [0, 0.02, 0], normal: [0, -1, 0]}, law: hertz, youngs_modulus: 1e7, poisson_ratio: 0.3, friction: 0.5, stiffness_radius: 1 mm}
materials:
  grains: {density: 2500, law: hertz, youngs_modulus: 1e7, poisson_ratio: 0.3, friction: 0.5, stiffness_radius: 1 mm}
regions:
  - {material: grains, radius: 1 mm, spacing: 4 mm, box: {min: [0.003, 0.003, 0.004], max: [0.017, 0.017, 0.018]}}
time: {end: 0.2}
output: {vtk: false}
