// Implicit pressure (sph.pressure: implicit): the weakly compressible equations with the pressure
// taken at the end of the step, as implicit compressible SPH does (Gissler et al. 2017). Tait's
// equation of state is linearised at the step's start, p_k^{n+1} = p_k^n + c_k² (ρ_k^{n+1} − ρ_k^n)
// with c_k² = dp/dρ, the density follows the continuity equation at the new velocities, and the
// velocities take the new pressure's acceleration:
//   ρ^{n+1} = ρ^n + Δt Σ_j m_j (v_k − v_j)^{n+1}·∇W_kj,  v^{n+1} = v_adv + Δt a_p(p^{n+1}),
// a_p,i = −Σ_j m_j (p_i/ρ_i² + p_j/ρ_j²) ∇W_ij, WCSPH's forms, with v_adv the velocity of every
// force but the pressure (the step's other parts see the start's pressure, which the solve then
// replaces: an incremental correction). In π = p/ρ² (ρ at the step's start) this is one symmetric positive
// definite system, diag(m ρ²/c²) π + Δt² M(−Δρ̇(a_p(π))) = m (p^n/c² + Δt ρ̇(v_adv)): the first term
// is the fluid's compressibility, the second the acoustic coupling, which the acoustic step of
// WCSPH resolves explicitly. Conjugate gradients with a Jacobi preconditioner solve it without
// forming it (two pair passes per iteration), from π^n. Boundary particles are unknowns with rows
// of their own, as WCSPH's dynamic boundary particles (Crespo et al. 2007) have their own density.
// Acoustic modes are damped (backward Euler) instead of carried, and the step is the flow's.
#pragma once

#include <cstdint>
#include <vector>

#include "core/pair_slabs.hpp"
#include "methods/sph/equation_of_state.hpp"
#include "methods/sph/kernel.hpp"
#include "methods/sph/particles.hpp"
#include "neighbors/neighbor_search.hpp"

namespace cf {

struct PressureSolveStats {
  int iterations = 0;
  std::size_t rows = 0;  // unknowns: fluid particles and the boundary particles within their reach
  bool converged = true;
};

template <int D>
class ImplicitPressure {
 public:
  ImplicitPressure(const Scene& scene, const CubicSpline& kernel, const std::vector<BoundaryGroup>& groups,
                     const std::vector<TaitEquationOfState>& eos);
  // At the step's start positions: the kernel gradients, and the pressure acceleration of p.p
  // (the start's, which the pair pass applies).
  void begin_step(const SphParticles<D>& p, const NeighborSearch& search);
  // After begin_step(): p.v holds the fluid's velocity with the pressure of ρ^n (p.p) and the boundary particles'
  // velocity over the step; replaces Δt a_p(p^n) by Δt a_p(p^{n+1}) in the fluid's velocity and
  // advances every density to ρ^{n+1}.
  PressureSolveStats project(const SphParticles<D>& p, const NeighborSearch& search, double dt);
  std::size_t bytes() const;

 private:
  template <class Pair, class Fold>
  void pair_loop(std::size_t rows, int width, std::size_t n_fluid, Pair pair, std::size_t lo, std::size_t hi, Fold fold);
  void gradients(const SphParticles<D>& p, const NeighborSearch& search);
  // w = a_p(x) over the fluid (x = π; `clamp`: a wall without adhesion only pushes).
  void accelerations(const SphParticles<D>& p, const NeighborSearch& search, const double* x, bool clamp);
  // out_k = Σ_j m_j (u_k − u_j)·∇W_kj for every particle, u = p.v (velocities) or w (fluid only).
  void rates(const SphParticles<D>& p, const NeighborSearch& search, const double* u, bool walls_move, double* out);
  void apply(const SphParticles<D>& p, const NeighborSearch& search, double dt, const double* x, double* y);
  template <class Term>
  double sum(std::size_t n, Term term);

  const Scene& scene_;
  const CubicSpline& kernel_;
  const std::vector<BoundaryGroup>& groups_;
  const std::vector<TaitEquationOfState>& eos_;
  std::vector<double> grad_, w_, start_acceleration_, w_rate_, rate_, mass_term_, diag_, rhs_, x_, r_, z_, d_, q_, partials_;
  std::vector<std::uint8_t> active_;
  PairSlabs slabs_;
};

}  // namespace cf
