// Implicit pressure (sph.pressure: implicit; experimental, docs/scenes.md): a projection,
// incompressible SPH after Cummins & Rudman (1999) and Shao & Lo (2003), with the
// density-invariance correction of Asai et al. (2012) limited to compression. Each step solves the
// pressure Poisson equation
//   −∇·(∇p/ρ)_i = ṅ_i(v_adv)/Δt + γ max(n_i − 1, 0)/Δt²,
// n_i = Ṽ Σ_j W_ij the kernel sum relative to a resting lattice's and ṅ_i = Ṽ Σ_j (v_i − v_j)·∇W_ij
// its rate at the velocity v_adv of every force but the pressure. The Laplacian is Morris et al.'s
// (1997) pair form, a symmetric M-matrix over the fluid, solved by the linear-solver component
// (conjugate gradients, IC(0)) from the last step's pressure. Walls are Neumann boundaries through
// each pair's mirror (pair_terms()); fluid particles whose kernel sum is below the free-surface
// fraction are the free surface, p = 0 (Lee et al. 2008). The pressure acceleration is the
// corrected gradient of accelerate().
#pragma once

#include <cstdint>
#include <vector>

#include "core/pair_slabs.hpp"
#include "methods/sph/kernel.hpp"
#include "methods/sph/pair_pattern.hpp"
#include "methods/sph/particles.hpp"
#include "neighbors/neighbor_search.hpp"
#include "solvers/linear_solver.hpp"

namespace cf {

struct PressureSolveStats {
  int iterations = 0;
  std::size_t rows = 0;  // unknowns (fluid particles below the free surface)
  bool converged = true;
};

template <int D>
class PressureProjection {
 public:
  PressureProjection(const Scene& scene, const CubicSpline& kernel, const std::vector<BoundaryGroup>& groups);
  // n_i over the fluid at the current positions; p.rho = ρ0 n_i for the output and the density check.
  void densities(const SphParticles<D>& p, const NeighborSearch& search);
  // p.v holds the fluid's velocity before the pressure and the boundary particles' velocity over
  // the step; writes p.p (fluid and walls) and adds Δt a_p to the fluid's velocity. Call
  // densities() first.
  PressureSolveStats project(const SphParticles<D>& p, const NeighborSearch& search, double dt);
  std::size_t bytes() const;

 private:
  template <class Pair, class Fold>
  void pair_loop(std::size_t rows, int width, std::size_t n_fluid, Pair pair, std::size_t lo, std::size_t hi, Fold fold);
  double offset(const SphParticles<D>& p, std::size_t i, std::size_t j, double* d) const;
  void pair_terms(const SphParticles<D>& p, const NeighborSearch& search, double dt);
  void assemble(std::size_t n_fluid);
  void wall_pressures(const SphParticles<D>& p, const NeighborSearch& search);
  void accelerate(const SphParticles<D>& p, const NeighborSearch& search, double dt);

  const Scene& scene_;
  const CubicSpline& kernel_;
  const std::vector<BoundaryGroup>& groups_;
  double volume_ = 0;  // Ṽ: a particle inside a resting lattice has n = 1
  double lattice_weight_ = 0;  // Σ_j w_ij ρ̄ over a full lattice: a row's diagonal inside the fluid
  std::vector<double> n_, grad_, weight_, jump_, rate_, wall_rhs_, wall_diag_, rhs_;
  std::vector<std::uint8_t> surface_;  // fluid particles at the free surface
  ComponentMatrix<1> matrix_;
  LinearSolver<1> solver_;
  PairPattern pattern_;
  PairSlabs slabs_;
};

}  // namespace cf
