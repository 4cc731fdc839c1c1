#include "methods/sph/implicit_pressure.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace cf {

template <int D>
ImplicitPressure<D>::ImplicitPressure(const Scene& scene, const CubicSpline& kernel, const std::vector<BoundaryGroup>& groups,
                                          const std::vector<TaitEquationOfState>& eos)
    : scene_(scene), kernel_(kernel), groups_(groups), eos_(eos) {}

template <int D>
std::size_t ImplicitPressure<D>::bytes() const {
  std::size_t b = slabs_.bytes() + active_.capacity();
  for (const auto* v : {&grad_, &w_, &start_acceleration_, &w_rate_, &rate_, &mass_term_, &diag_, &rhs_, &x_, &r_, &z_, &d_, &q_, &partials_})
    b += v->capacity() * sizeof(double);
  return b;
}

// A symmetric pair loop: pair(i, out) for every fluid row i, adding into this thread's slab `out`
// (rows × width), then fold(k) for k in [lo, hi), which reads the slabs' sums.
template <int D>
template <class Pair, class Fold>
void ImplicitPressure<D>::pair_loop(std::size_t rows, int width, std::size_t n_fluid, Pair pair, std::size_t lo, std::size_t hi,
                                      Fold fold) {
  slabs_.prepare(rows, width);
#pragma omp parallel
  {
    slabs_.clear_own();
    double* out = slabs_.slab();
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n_fluid; ++i) pair(i, out);
#pragma omp barrier
#pragma omp for schedule(static)
    for (std::size_t k = lo; k < hi; ++k) fold(k);
  }
}

// Σ_k term(k) over [0, n): per thread over its static range, then over the threads in thread order
// (bit-reproducible with a fixed thread count).
template <int D>
template <class Term>
double ImplicitPressure<D>::sum(std::size_t n, Term term) {
  partials_.assign(omp_get_max_threads(), 0.0);
#pragma omp parallel
  {
    double s = 0;
#pragma omp for schedule(static)
    for (std::size_t k = 0; k < n; ++k) s += term(k);
    partials_[omp_get_thread_num()] = s;
  }
  double total = 0;
  for (double s : partials_) total += s;
  return total;
}

// Per list entry ∇_i W_ij (zero beyond the support); per particle the acoustic part of the
// diagonal, Σ_i m_i |∂a_i/∂π_k|² over the fluid i that π_k accelerates (mass_term_ added later).
template <int D>
void ImplicitPressure<D>::gradients(const SphParticles<D>& p, const NeighborSearch& search) {
  const std::size_t n = p.n, n_fluid = p.fluid;
  const std::uint32_t* list0 = search.begin(0);
  const double support2 = 4 * kernel_.h * kernel_.h;
  grad_.resize((search.end(n_fluid - 1) - list0) * D);
  diag_.resize(n);
  constexpr int W = D + 1;  // Σ_j m_j ∇W_kj (fluid k), Σ_i m_i m_k² |∇W_ik|²
  pair_loop(n, W, n_fluid, [&](std::size_t i, double* out) {
    for (const std::uint32_t* it = search.begin(i); it != search.end(i); ++it) {
      const std::uint32_t j = *it;
      double* g = grad_.data() + (it - list0) * D;
      double d[3] = {0, 0, 0};
      for (int a = 0; a < D; ++a) d[a] = p.x[i * D + a] - p.x[j * D + a];
      scene_.domain.min_image(d);
      const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      if (r2 >= support2 || r2 == 0) {
        for (int a = 0; a < D; ++a) g[a] = 0;
        continue;
      }
      const double r = std::sqrt(r2), fr = kernel_.gradient_factor(r, 1 / r);
      double g2 = 0;
      for (int a = 0; a < D; ++a) g[a] = fr * d[a], g2 += g[a] * g[a];
      const bool j_fluid = j < n_fluid;
      for (int a = 0; a < D; ++a) {
        out[i * W + a] += p.m[j] * g[a];
        if (j_fluid) out[j * W + a] -= p.m[i] * g[a];
      }
      out[j * W + D] += p.m[i] * p.m[j] * p.m[j] * g2;
      if (j_fluid) out[i * W + D] += p.m[j] * p.m[i] * p.m[i] * g2;
    }
  }, 0, n, [&](std::size_t k) {
    double gs2 = 0;
    for (int a = 0; a < D; ++a) gs2 += slabs_.sum(k, a) * slabs_.sum(k, a);
    diag_[k] = slabs_.sum(k, D) + (k < n_fluid ? p.m[k] * gs2 : 0);
  });
}

template <int D>
void ImplicitPressure<D>::accelerations(const SphParticles<D>& p, const NeighborSearch& search, const double* x, bool clamp) {
  const std::size_t n_fluid = p.fluid;
  const std::uint32_t* list0 = search.begin(0);
  w_.resize(n_fluid * D);
  pair_loop(n_fluid, D, n_fluid, [&](std::size_t i, double* out) {
    double wi[D] = {};
    for (const std::uint32_t* it = search.begin(i); it != search.end(i); ++it) {
      const std::uint32_t j = *it;
      const double* g = grad_.data() + (it - list0) * D;
      if (j < n_fluid) {
        const double s = x[i] + x[j];
        for (int a = 0; a < D; ++a) wi[a] -= p.m[j] * s * g[a], out[j * D + a] += p.m[i] * s * g[a];
      } else {
        double s = x[i] + x[j];
        if (clamp && !groups_[p.group[j] - p.materials].spec->adhesion) s = std::max(x[i], 0.0) + std::max(x[j], 0.0);
        for (int a = 0; a < D; ++a) wi[a] -= p.m[j] * s * g[a];
      }
    }
    for (int a = 0; a < D; ++a) out[i * D + a] += wi[a];
  }, 0, n_fluid, [&](std::size_t i) {
    for (int a = 0; a < D; ++a) w_[i * D + a] = slabs_.sum(i, a);
  });
}

template <int D>
void ImplicitPressure<D>::rates(const SphParticles<D>& p, const NeighborSearch& search, const double* u, bool walls_move,
                                  double* out_rate) {
  const std::size_t n = p.n, n_fluid = p.fluid;
  const std::uint32_t* list0 = search.begin(0);
  pair_loop(n, 1, n_fluid, [&](std::size_t i, double* out) {
    double ri = 0;
    for (const std::uint32_t* it = search.begin(i); it != search.end(i); ++it) {
      const std::uint32_t j = *it;
      const double* g = grad_.data() + (it - list0) * D;
      const bool j_moves = j < n_fluid || walls_move;
      double t = 0;
      for (int a = 0; a < D; ++a) t += (u[i * D + a] - (j_moves ? u[j * D + a] : 0)) * g[a];
      ri += p.m[j] * t, out[j] += p.m[i] * t;
    }
    out[i] += ri;
  }, 0, n, [&](std::size_t k) { out_rate[k] = slabs_.sum(k, 0); });
}

// y = diag(m ρ²/c²) x − Δt² m ρ̇(a_p(x)) on the solved rows (zero on the others).
template <int D>
void ImplicitPressure<D>::apply(const SphParticles<D>& p, const NeighborSearch& search, double dt, const double* x, double* y) {
  accelerations(p, search, x, false);
  rates(p, search, w_.data(), false, w_rate_.data());
  const double dt2 = dt * dt;
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < p.n; ++k) y[k] = active_[k] ? mass_term_[k] * x[k] - dt2 * p.m[k] * w_rate_[k] : 0;
}

template <int D>
void ImplicitPressure<D>::begin_step(const SphParticles<D>& p, const NeighborSearch& search) {
  gradients(p, search);
  x_.resize(p.n);
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < p.n; ++k) x_[k] = p.p[k] / (p.rho[k] * p.rho[k]);
  accelerations(p, search, x_.data(), true);
  start_acceleration_.assign(w_.begin(), w_.end());
}

template <int D>
PressureSolveStats ImplicitPressure<D>::project(const SphParticles<D>& p, const NeighborSearch& search, double dt) {
  const std::size_t n = p.n, n_fluid = p.fluid;
  const ImplicitPressureSpec& ps = scene_.sph.implicit_pressure;
  PressureSolveStats st;
  rate_.resize(n), mass_term_.resize(n), rhs_.resize(n), r_.resize(n), z_.resize(n), d_.resize(n), q_.resize(n), w_rate_.resize(n);
  active_.resize(n);
  // The velocity carries the pressure of the step's start (the viscous solve saw it); the solve
  // replaces it with the end's (an incremental pressure correction: in a steady state the two
  // agree, and the viscous and pressure parts of the step no longer split).
#pragma omp parallel for schedule(static)
  for (std::size_t q = 0; q < n_fluid * D; ++q) p.v[q] -= dt * start_acceleration_[q];
  rates(p, search, p.v, true, rate_.data());
  const double dt2 = dt * dt;
  std::size_t rows = 0;
#pragma omp parallel for schedule(static) reduction(+ : rows)
  for (std::size_t k = 0; k < n; ++k) {
    const TaitEquationOfState& eos = eos_[p.group[k]];
    const double ratio = p.rho[k] / eos.rho0, r2 = ratio * ratio;
    const double c2 = TaitEquationOfState::gamma * eos.b / eos.rho0 * r2 * r2 * r2;  // dp/dρ
    const double rho2 = p.rho[k] * p.rho[k];
    mass_term_[k] = p.m[k] * rho2 / c2;
    active_[k] = k < n_fluid || diag_[k] > 0;
    rows += active_[k];
    rhs_[k] = p.m[k] * (p.p[k] / c2 + dt * rate_[k]);
    diag_[k] = mass_term_[k] + dt2 * diag_[k];
  }
  st.rows = rows;
  // Jacobi-preconditioned conjugate gradients from π^n, to |r| <= tolerance |b|.
  const double bb = sum(n, [&](std::size_t k) { return active_[k] ? rhs_[k] * rhs_[k] : 0.0; });
  const double limit2 = ps.tolerance * ps.tolerance * bb;
  apply(p, search, dt, x_.data(), q_.data());
  double rz = sum(n, [&](std::size_t k) {
    if (!active_[k]) return r_[k] = z_[k] = d_[k] = 0.0;
    r_[k] = rhs_[k] - q_[k], z_[k] = r_[k] / diag_[k], d_[k] = z_[k];
    return r_[k] * z_[k];
  });
  double rr = sum(n, [&](std::size_t k) { return r_[k] * r_[k]; });
  while (rr > limit2 && st.iterations < ps.max_iterations) {
    apply(p, search, dt, d_.data(), q_.data());
    const double dad = sum(n, [&](std::size_t k) { return d_[k] * q_[k]; });
    if (!(dad > 0)) break;
    const double alpha = rz / dad;
    rr = sum(n, [&](std::size_t k) {
      x_[k] += alpha * d_[k], r_[k] -= alpha * q_[k];
      return r_[k] * r_[k];
    });
    const double rz_new = sum(n, [&](std::size_t k) {
      z_[k] = active_[k] ? r_[k] / diag_[k] : 0;
      return r_[k] * z_[k];
    });
    const double beta = rz_new / rz;
    rz = rz_new;
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < n; ++k) d_[k] = z_[k] + beta * d_[k];
    ++st.iterations;
  }
  st.converged = rr <= limit2;
  accelerations(p, search, x_.data(), true);
#pragma omp parallel for schedule(static)
  for (std::size_t q = 0; q < n_fluid * D; ++q) p.v[q] += dt * w_[q];
  rates(p, search, p.v, true, rate_.data());
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) p.rho[k] += dt * rate_[k];
  return st;
}

template class ImplicitPressure<2>;
template class ImplicitPressure<3>;

}  // namespace cf
