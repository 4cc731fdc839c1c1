// Implicit viscosity: backward Euler for the Morris et al. (1997) viscous term,
// (M + Δt L(μ)) v = M v* + Δt (wall terms), L the Morris operator as a weighted graph Laplacian over
// fluid pairs, one matrix for all D components. Picard iterations re-evaluate γ̇ and the laws at
// the new velocities and solve again.
#pragma once

#include <functional>
#include <vector>

#include "methods/method.hpp"
#include "methods/sph/kernel.hpp"
#include "methods/sph/particles.hpp"
#include "neighbors/neighbor_search.hpp"
#include "solvers/linear_solver.hpp"

namespace cf {

template <int D>
class ImplicitViscosity {
 public:
  ImplicitViscosity(const Scene& scene, const CubicSpline& kernel, const std::vector<BoundaryGroup>& groups)
      : scene_(scene), kernel_(kernel), groups_(groups) {}
  // The corrector's velocity: v* = v_n + Δt a (the other forces, in p.acc), then the solve, which
  // writes p.v and p.visc_acc = (v − v*)/Δt. drag and drag_velocity (or null) are the per-particle
  // wall laws' drag (WallLawBatches). update_viscosity re-evaluates γ̇ and μ_app at p.v for a
  // Picard iteration.
  void correct(const SphParticles<D>& p, const NeighborSearch& search, double dt, const double* drag,
               const double* drag_velocity, StepStats& st, const std::function<void()>& update_viscosity);
  std::size_t bytes() const;

 private:
  void assemble(const SphParticles<D>& p, const NeighborSearch& search, double dt, const double* drag,
                const double* drag_velocity);

  const Scene& scene_;
  const CubicSpline& kernel_;
  const std::vector<BoundaryGroup>& groups_;
  ComponentMatrix<D> matrix_;
  LinearSolver<D> solver_;
  // pair_w_ is per entry of the half neighbour list; wall_rhs_ the wall terms of the right-hand side.
  std::vector<double> pair_w_, wall_rhs_, vstar_, rhs_, picard_prev_;
  std::vector<std::uint32_t> row_fill_;
};

}  // namespace cf
