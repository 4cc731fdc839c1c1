// Continuity, pressure, artificial viscosity (Monaghan 1992) and, with explicit viscosity, the
// Morris et al. (1997) viscous term in one symmetric pass over the half neighbour list: each pair
// is computed once and applied to both particles (boundary particles get only the density rate).
#pragma once

#include <vector>

#include "core/pair_slabs.hpp"
#include "methods/sph/implicit_viscosity.hpp"
#include "methods/sph/kernel.hpp"
#include "methods/sph/particles.hpp"
#include "neighbors/neighbor_search.hpp"

namespace cf {

template <int D>
class PairPass {
 public:
  PairPass(const Scene& scene, const CubicSpline& kernel, const std::vector<BoundaryGroup>& groups)
      : scene_(scene), kernel_(kernel), groups_(groups) {}
  // Writes p.acc (with gravity) and p.drho; returns H max |v_ij · r_ij| / r_ij² over pairs with a
  // fluid particle, for the time step. With `weights`, also the implicit viscous operator's pair
  // weights at this μ_app (the same pairs, so no second pass over the list).
  double run(const SphParticles<D>& p, const NeighborSearch& search, bool explicit_viscosity,
             const ViscousWeights* weights = nullptr);
  std::size_t bytes() const { return slabs_.bytes(); }

 private:
  template <bool Periodic, bool Viscous, bool Weights>
  double pass(const SphParticles<D>& p, const NeighborSearch& search, const ViscousWeights* weights);

  const Scene& scene_;
  const CubicSpline& kernel_;
  const std::vector<BoundaryGroup>& groups_;
  PairSlabs slabs_;
};

}  // namespace cf
