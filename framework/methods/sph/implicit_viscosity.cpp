#include "methods/sph/implicit_viscosity.hpp"

#include <algorithm>
#include <cmath>

namespace cf {

template <int D>
std::size_t ImplicitViscosity<D>::bytes() const {
  std::size_t b = matrix_.bytes() + solver_.bytes() + pattern_.bytes();
  for (const auto* v : {&pair_w_, &wall_rhs_, &vstar_, &rhs_, &picard_prev_, &visc_acc_start_}) b += v->capacity() * sizeof(double);
  return b;
}

template <int D>
ViscousWeights ImplicitViscosity<D>::weights(const SphParticles<D>& p, const NeighborSearch& search, double dt) {
  if (!pattern_.current(search, p.fluid, matrix_.rows)) build_pair_pattern(search, p.fluid, matrix_, pattern_);
  const std::uint32_t* list0 = search.begin(0);
  pair_w_.resize(search.end(p.fluid - 1) - list0);
  matrix_.diag.resize(p.fluid * D);
  wall_rhs_.resize(p.fluid * D);
  const double h = kernel_.h;
  return {dt, 0.01 * h * h, list0, pair_w_.data(), matrix_.diag.data(), wall_rhs_.data()};
}

// The weights at the current positions, densities and μ_app (a Picard iteration's).
template <int D>
void ImplicitViscosity<D>::pair_weights(const SphParticles<D>& p, const NeighborSearch& search, double dt) {
  const ViscousWeights vw = weights(p, search, dt);
  const double h = kernel_.h, support2 = 4 * h * h;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < p.fluid; ++i) {
    for (int a = 0; a < D; ++a) vw.wall_diag[i * D + a] = 0, vw.wall_rhs[i * D + a] = 0;
    for (const std::uint32_t* it = search.begin(i); it != search.end(i); ++it) {
      const std::uint32_t j = *it;
      vw.pair[it - vw.list0] = 0;
      double d[3] = {0, 0, 0};
      for (int a = 0; a < D; ++a) d[a] = p.x[i * D + a] - p.x[j * D + a];
      scene_.domain.min_image(d);
      const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      if (r2 >= support2 || r2 == 0) continue;
      const double r = std::sqrt(r2);
      add_viscous_weight(p, groups_, vw, i, j, d, r2, kernel_.gradient_factor(r, 1 / r), it);
    }
  }
}

// Rows of M + Δt L over the fluid particles from the pair weights: a per-particle wall law's drag
// adds to the diagonal (per component) and the right-hand side. The matrix is symmetric positive
// definite, and an M-matrix.
template <int D>
void ImplicitViscosity<D>::assemble(const SphParticles<D>& p, double dt, const double* drag, const double* drag_velocity) {
  const std::size_t n_fluid = p.fluid;
  std::vector<double>& diag = matrix_.diag;
  // Each row keeps its nonzero pairs, in column order, and sums them into its diagonal.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_fluid; ++i) {
    double sum = 0;
    std::uint32_t out = matrix_.row_start[i];
    for (std::uint32_t q = matrix_.row_start[i]; q < matrix_.row_start[i + 1]; ++q) {
      const double w = pair_w_[pattern_.entry[q]];
      if (w == 0) continue;
      matrix_.cols[out] = pattern_.cols[q], matrix_.vals[out++] = -w;
      sum += w;
    }
    matrix_.row_end[i] = out;
    for (int a = 0; a < D; ++a) {
      diag[i * D + a] += p.m[i];
      if (drag) {
        diag[i * D + a] += dt * p.m[i] * drag[i * D + a];
        wall_rhs_[i * D + a] += dt * p.m[i] * drag_velocity[i * D + a];
      }
      diag[i * D + a] += sum;
    }
  }
}

// The first Picard iteration uses the μ of the corrector. The guess is v* plus the last step's
// viscous acceleration, which is close to the answer in a steady or slowly varying flow.
template <int D>
void ImplicitViscosity<D>::correct(const SphParticles<D>& p, const NeighborSearch& search, double dt, const double* drag,
                                   const double* drag_velocity, bool weights_filled, ViscousSolveStats& st,
                                   const std::function<void()>& update_viscosity) {
  const ImplicitViscositySpec& iv = scene_.sph.implicit;
  const std::size_t n = p.fluid * D;
  vstar_.resize(n);
  visc_acc_start_.assign(p.visc_acc, p.visc_acc + n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) vstar_[i] = p.vn[i] + dt * p.acc[i];
  rhs_.resize(n);
  st.converged = true;
  const LinearSolverSettings settings{iv.tolerance, iv.max_iterations, iv.preconditioner};
  for (int k = 0; k < iv.picard_iterations; ++k) {
    if (k > 0) {
      picard_prev_.assign(p.v, p.v + n);
      update_viscosity();
    }
    if (k > 0 || !weights_filled) pair_weights(p, search, dt);
    assemble(p, dt, drag, drag_velocity);
#pragma omp parallel for schedule(static)
    for (std::size_t q = 0; q < n; ++q) {
      rhs_[q] = p.m[q / D] * vstar_[q] + wall_rhs_[q];
      if (k == 0) p.v[q] = vstar_[q] + dt * p.visc_acc[q];
    }
    const LinearSolveResult res = solver_.solve(matrix_, rhs_.data(), p.v, settings);
    st.solves = k + 1;
    st.iterations += res.iterations;
    st.iterations_max = std::max(st.iterations_max, res.iterations);
    st.converged &= res.converged;
    if (k > 0) {
      double change = 0, norm = 0;
      for (std::size_t q = 0; q < n; ++q) change += (p.v[q] - picard_prev_[q]) * (p.v[q] - picard_prev_[q]), norm += p.v[q] * p.v[q];
      if (change <= iv.picard_tolerance * iv.picard_tolerance * norm) break;
    }
  }
#pragma omp parallel for schedule(static)
  for (std::size_t q = 0; q < n; ++q) p.visc_acc[q] = (p.v[q] - vstar_[q]) / dt;
}

template class ImplicitViscosity<2>;
template class ImplicitViscosity<3>;

}  // namespace cf
