// The shear rate γ̇ of the fluid particles from the corrected velocity gradient ∇v = G B⁻¹ with
// B = Σ V_j (x_j − x_i) ⊗ ∇W and G = Σ V_j (v_j − v_i) ⊗ ∇W (Bonet & Lok 1999): exact for any
// linear velocity field, also at a free surface. The trace is removed so that compression adds no
// shear rate and no bulk viscosity.
#pragma once

#include <vector>

#include "core/pair_slabs.hpp"
#include "methods/sph/kernel.hpp"
#include "methods/sph/particles.hpp"
#include "neighbors/neighbor_search.hpp"

namespace cf {

template <int D>
class VelocityGradient {
 public:
  VelocityGradient(const Domain& domain, const CubicSpline& kernel, const std::vector<BoundaryGroup>& groups)
      : domain_(domain), kernel_(kernel), groups_(groups) {}
  // Writes p.gamma for the fluid particles.
  void shear_rates(const SphParticles<D>& p, const NeighborSearch& search);
  std::size_t bytes() const { return slabs_.bytes() + volume_.capacity() * sizeof(double); }

 private:
  const Domain& domain_;
  const CubicSpline& kernel_;
  const std::vector<BoundaryGroup>& groups_;
  PairSlabs slabs_;
  std::vector<double> volume_;  // m / ρ per particle
};

}  // namespace cf
