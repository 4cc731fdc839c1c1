# Verification (6): a settling bed. 2000 spheres (radius uniform in 1.4-1.6 mm; the benchmark's
# density, stiffness, friction and restitution) start on a jittered 10 x 10 x 20 lattice in an open
# box 38.5 x 38.5 mm and fall to its floor. The bed probe checks that the bed comes to rest (the
# kinetic energy left is a millionth of the potential energy the fall released, at most), that no
# particle leaves the box and that the packing fraction is that of a random packing of spheres,
# between random loose (0.55) and random close packing (0.64), sampled on 40^3 points at least two
# diameters (6 mm) from the walls, the floor and the bed's top.
name: dem-settle-bed
method: dem
dimension: 3
domain: {min: [-0.001, -0.001, -0.001], max: [0.0395, 0.0395, 0.1]}
gravity: [0, 0, -9.81]
dem:
  walls:
    floor: {plane: {point: [0, 0, 0], normal: [0, 0, 1]}, law: linear, normal_stiffness: 4000, shear_stiffness: 1142.857, friction: 0.4, damping: restitution, restitution: 0.3}
    x_lo: {plane: {point: [0, 0, 0], normal: [1, 0, 0]}, law: linear, normal_stiffness: 4000, shear_stiffness: 1142.857, friction: 0.4, damping: restitution, restitution: 0.3}
    x_hi: {plane: {point: [0.0385, 0, 0], normal: [-1, 0, 0]}, law: linear, normal_stiffness: 4000, shear_stiffness: 1142.857, friction: 0.4, damping: restitution, restitution: 0.3}
    y_lo: {plane: {point: [0, 0, 0], normal: [0, 1, 0]}, law: linear, normal_stiffness: 4000, shear_stiffness: 1142.857, friction: 0.4, damping: restitution, restitution: 0.3}
    y_hi: {plane: {point: [0, 0.0385, 0], normal: [0, -1, 0]}, law: linear, normal_stiffness: 4000, shear_stiffness: 1142.857, friction: 0.4, damping: restitution, restitution: 0.3}
materials:
  # Per entity, combined per contact by series_min: 4000 N/m in series with 4000 N/m gives the
  # benchmark's 2000 N/m; friction is the smaller of 0.2 (grains) and 0.4 (walls).
  grains: {density: 2088, law: linear, normal_stiffness: 4000, shear_stiffness: 1142.857, friction: 0.2,
           damping: restitution, restitution: 0.3}
regions:
  - name: pour
    material: grains
    radius: {min: 1.4 mm, max: 1.6 mm}
    spacing: 3.5 mm
    jitter: 0.1 mm
    box: {min: [0.003, 0.003, 0.003], max: [0.0352, 0.0352, 0.0702]}
time: {end: 0.4}
output: {vtk: false, probe_interval: 0.05}
run: {seed: 7}
probes:
  - {type: bed, name: bed, min: [0, 0, 0], max: [0.0385, 0.0385, 0.1], margin: 0.006, grid: 40, packing_min: 0.55, packing_max: 0.64}
