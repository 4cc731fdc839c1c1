// The SPH particles of a scene's regions: lattice points of each fluid region and wall layers of
// each walls: region, with their group, start velocity and wall geometry.
#pragma once

#include <vector>

#include "geometry/shapes.hpp"
#include "scene/scene.hpp"

namespace cf {

struct SphSeed {
  Vec3 x, v, n;               // position, start velocity, wall normal (walls: regions)
  double wall_distance = 0;   // depth behind the wall's closed faces
  std::int32_t group;         // material, or materials + boundary
  int region;
};

// Throws InputError (at the region) for a region that holds no particle or reaches out of the domain.
std::vector<SphSeed> seed_sph_particles(const Scene& scene, int dim, double spacing, double smoothing_length);

}  // namespace cf
