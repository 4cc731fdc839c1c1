#include "methods/sph/seeding.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "core/errors.hpp"
#include "geometry/fill.hpp"

namespace cf {

std::vector<SphSeed> seed_sph_particles(const Scene& scene, int dim, double dx, double h) {
  Lattice lattice;
  lattice.dim = dim;
  lattice.spacing = dx;
  const int auto_layers = static_cast<int>(std::ceil(2 * h / dx - 1e-9));
  std::vector<SphSeed> seeds;
  const int nm = static_cast<int>(scene.materials.size());
  for (size_t r = 0; r < scene.regions.size(); ++r) {
    const RegionSpec& reg = scene.regions[r];
    lattice.offset = reg.offset;
    std::vector<Vec3> pts, normals;
    try {
      if (reg.walls) {
        pts = fill_walls(lattice, reg.walls_lo, reg.walls_hi, reg.walls_sides, reg.walls_layers ? reg.walls_layers : auto_layers,
                         &normals);
      } else {
        std::vector<const Shape*> minus;
        for (const auto& m : reg.minus) minus.push_back(m.get());
        pts = fill_region(lattice, *reg.shape, minus);
      }
    } catch (const std::invalid_argument& e) {
      throw InputError(reg.where, fmt::format("region '{}': {}", reg.name, e.what()));
    }
    if (pts.empty())
      throw InputError(reg.where, fmt::format("region '{}' holds no particle at spacing {:g} m: it is empty or smaller than "
                                              "the spacing",
                                              reg.name, dx));
    for (size_t k = 0; k < pts.size(); ++k) {
      SphSeed sd;
      sd.x = pts[k];
      sd.n = normals.empty() ? Vec3{0, 0, 0} : normals[k];
      if (reg.walls) {
        // Distance beyond the closed faces: 0 on a face, k·Δx in the k-th layer behind it.
        double d2 = 0;
        for (const auto& side : reg.walls_sides) {
          const int a = side[0] - 'x';
          const double beyond = side[1] == '-' ? reg.walls_lo[a] - sd.x[a] : sd.x[a] - reg.walls_hi[a];
          if (beyond > 0) d2 += beyond * beyond;
        }
        sd.wall_distance = std::sqrt(d2);
      }
      sd.group = reg.material >= 0 ? reg.material : nm + reg.boundary;
      sd.v = reg.material >= 0 ? reg.velocity : scene.boundaries[reg.boundary].motion.at(0);
      sd.region = static_cast<int>(r);
      if (!scene.domain.inside(sd.x.data()))
        throw InputError(reg.where, fmt::format("region '{}' has particles outside the domain (at [{:g}, {:g}, {:g}])", reg.name,
                                                sd.x[0], sd.x[1], sd.x[2]));
      seeds.push_back(sd);
    }
  }
  return seeds;
}

}  // namespace cf
