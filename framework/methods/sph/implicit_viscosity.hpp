// Implicit viscosity: backward Euler for the Morris et al. (1997) viscous term,
// (M + Δt L(μ)) v = M v* + Δt (wall terms), L the Morris operator as a weighted graph Laplacian over
// fluid pairs, one matrix for all D components. Picard iterations re-evaluate γ̇ and the laws at
// the new velocities and solve again.
#pragma once

#include <cmath>
#include <functional>
#include <vector>

#include "methods/method.hpp"
#include "methods/sph/kernel.hpp"
#include "methods/sph/pair_pattern.hpp"
#include "methods/sph/particles.hpp"
#include "neighbors/neighbor_search.hpp"
#include "solvers/linear_solver.hpp"

namespace cf {

// Where the pair weights of the viscous operator go while a pair loop runs (the corrector's pair
// pass fills them on its way, saving a pass over the list): per entry of the half neighbour list
// (fluid pairs), and the no-slip wall terms of each fluid row.
struct ViscousWeights {
  double dt = 0, eta2 = 0;
  const std::uint32_t* list0 = nullptr;  // the list's first entry
  double *pair = nullptr, *wall_diag = nullptr, *wall_rhs = nullptr;
};

// The pair (i, j) at offset d = x_i − x_j within the kernel support: the Morris term of the explicit
// pass, a_i = −Σ_j m_j k_ij (v_i − v_j), gives the symmetric weight w_ij = Δt m_i m_j k_ij ≥ 0
// (stored negated, as −Δt L's entry); a no-slip wall particle has a known velocity, so it adds to
// row i's diagonal and right-hand side only. `entry` is the pair's position in the half list.
// fr = (∂W/∂r) / r at the pair's distance (the pair pass has it already).
template <int D>
inline void add_viscous_weight(const SphParticles<D>& p, const std::vector<BoundaryGroup>& groups, const ViscousWeights& vw,
                               std::size_t i, std::uint32_t j, const double* d, double r2, double fr,
                               const std::uint32_t* entry) {
  const double mui = p.mu[i];
  if (!(mui > 0)) return;
  const bool j_fluid = j < p.fluid;
  double muj = mui, wall = 1;
  if (j_fluid) muj = p.mu[j];
  else if (groups[p.group[j] - p.materials].no_slip) wall = no_slip_factor(p, j, d);
  else return;  // free slip: no tangential coupling
  if (!(muj > 0)) return;
  const double w = -vw.dt * p.m[i] * p.m[j] * wall * 4 * mui * muj * (r2 * fr) / ((mui + muj) * p.rho[i] * p.rho[j] * (r2 + vw.eta2));
  if (j_fluid) {
    vw.pair[entry - vw.list0] = w;
  } else {
    for (int a = 0; a < D; ++a) vw.wall_diag[i * D + a] += w, vw.wall_rhs[i * D + a] += w * p.v[j * D + a];
  }
}

// One step's backward-Euler solves: how many (its Picard iterations), their linear iterations summed
// and the largest, and whether every one reached its tolerance.
struct ViscousSolveStats {
  int solves = 0, iterations = 0, iterations_max = 0;
  bool converged = true;
};

template <int D>
class ImplicitViscosity {
 public:
  ImplicitViscosity(const Scene& scene, const CubicSpline& kernel, const std::vector<BoundaryGroup>& groups)
      : scene_(scene), kernel_(kernel), groups_(groups) {}
  // The corrector's velocity: v* = v_n + Δt a (the other forces, in p.acc), then the solve, which
  // writes p.v and p.visc_acc = (v − v*)/Δt. drag and drag_velocity (or null) are the per-particle
  // wall laws' drag (WallLawBatches). update_viscosity re-evaluates γ̇ and μ_app at p.v for a
  // Picard iteration.
  // Sizes the weight buffers for this step; a pair loop that fills them (every fluid row's pairs
  // within the support, rows zeroed first by the loop) saves the first solve its own pass.
  ViscousWeights weights(const SphParticles<D>& p, const NeighborSearch& search, double dt);
  // weights_filled: the pair pass filled weights() for this step's μ.
  void correct(const SphParticles<D>& p, const NeighborSearch& search, double dt, const double* drag,
               const double* drag_velocity, bool weights_filled, ViscousSolveStats& st, const std::function<void()>& update_viscosity);
  // The viscous acceleration this step started from (the last solve's).
  const std::vector<double>& start_viscous_acceleration() const { return visc_acc_start_; }
  std::size_t bytes() const;

 private:
  void pair_weights(const SphParticles<D>& p, const NeighborSearch& search, double dt);
  void assemble(const SphParticles<D>& p, double dt, const double* drag, const double* drag_velocity);

  const Scene& scene_;
  const CubicSpline& kernel_;
  const std::vector<BoundaryGroup>& groups_;
  ComponentMatrix<D> matrix_;
  LinearSolver<D> solver_;
  // pair_w_ is per entry of the half neighbour list; wall_rhs_ the wall terms of the right-hand side.
  std::vector<double> pair_w_, wall_rhs_, vstar_, rhs_, picard_prev_, visc_acc_start_;
  // The matrix's pattern (every fluid pair in the list, both ways); a step keeps the entries that
  // are nonzero.
  PairPattern pattern_;
};

}  // namespace cf
