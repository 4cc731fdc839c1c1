#include "methods/sph/implicit_viscosity.hpp"

#include <algorithm>
#include <cmath>

namespace cf {

template <int D>
std::size_t ImplicitViscosity<D>::bytes() const {
  std::size_t b = matrix_.bytes() + solver_.bytes() + row_fill_.capacity() * sizeof(std::uint32_t);
  for (const auto* v : {&pair_w_, &wall_rhs_, &vstar_, &rhs_, &picard_prev_}) b += v->capacity() * sizeof(double);
  return b;
}

// Rows of M + Δt L over the fluid particles, at the current positions, densities and μ_app.
// The Morris term of the explicit pass, a_i = −Σ_j m_j k_ij (v_i − v_j), gives the symmetric
// weights w_ij = Δt m_i m_j k_ij ≥ 0; a no-slip wall particle has a known velocity, so it adds to
// the diagonal and to the right-hand side only, as does a per-particle wall law's drag (whose
// diagonal differs per component). The matrix is symmetric positive definite.
template <int D>
void ImplicitViscosity<D>::assemble(const SphParticles<D>& p, const NeighborSearch& search, double dt, const double* drag,
                                    const double* drag_velocity) {
  const int nm = p.materials;
  const std::size_t n_fluid = p.fluid;
  const double h = kernel_.h;
  const double eta2 = 0.01 * h * h, support2 = 4 * h * h;
  const std::uint32_t* list0 = search.begin(0);
  const std::size_t entries = search.end(n_fluid - 1) - list0;
  std::vector<double>& diag = matrix_.diag;
  pair_w_.assign(entries, 0.0);
  diag.assign(n_fluid * D, 0.0);
  wall_rhs_.assign(n_fluid * D, 0.0);
#pragma omp parallel for schedule(static, 64)
  for (std::size_t i = 0; i < n_fluid; ++i) {
    const double mui = p.mu[i];
    if (!(mui > 0)) continue;
    for (const std::uint32_t* it = search.begin(i); it != search.end(i); ++it) {
      const std::uint32_t j = *it;
      double d[3] = {0, 0, 0};
      for (int a = 0; a < D; ++a) d[a] = p.x[i * D + a] - p.x[j * D + a];
      scene_.domain.min_image(d);
      const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      if (r2 >= support2 || r2 == 0) continue;
      const bool j_fluid = j < n_fluid;
      double muj = mui, wall = 1;
      if (j_fluid) muj = p.mu[j];
      else if (groups_[p.group[j] - nm].spec->no_slip) wall = no_slip_factor(p, j, d);
      else continue;  // free slip: no tangential coupling
      if (!(muj > 0)) continue;
      const double r = std::sqrt(r2);
      const double w = -dt * p.m[i] * p.m[j] * wall * 4 * mui * muj / (mui + muj) / (p.rho[i] * p.rho[j]) *
                       (r * kernel_.dw_dr(r)) / (r2 + eta2);
      if (j_fluid) {
        pair_w_[it - list0] = w;
      } else {
        for (int a = 0; a < D; ++a) diag[i * D + a] += w, wall_rhs_[i * D + a] += w * p.v[j * D + a];
      }
    }
  }
  // Fluid pairs are listed once (half list): each adds a row entry on both sides.
  std::vector<std::uint32_t>& row_start = matrix_.row_start;
  matrix_.rows = n_fluid;
  row_start.assign(n_fluid + 1, 0);
  for (std::size_t i = 0; i < n_fluid; ++i)
    for (const std::uint32_t* it = search.begin(i); it != search.end(i); ++it)
      if (pair_w_[it - list0] != 0) ++row_start[i + 1], ++row_start[*it + 1];
  for (std::size_t i = 0; i < n_fluid; ++i) row_start[i + 1] += row_start[i];
  matrix_.cols.resize(row_start[n_fluid]);
  matrix_.vals.resize(row_start[n_fluid]);
  row_fill_.assign(row_start.begin(), row_start.end() - 1);
  for (std::size_t i = 0; i < n_fluid; ++i) {
    for (int a = 0; a < D; ++a) {
      diag[i * D + a] += p.m[i];
      if (drag) {
        diag[i * D + a] += dt * p.m[i] * drag[i * D + a];
        wall_rhs_[i * D + a] += dt * p.m[i] * drag_velocity[i * D + a];
      }
    }
    for (const std::uint32_t* it = search.begin(i); it != search.end(i); ++it) {
      const double w = pair_w_[it - list0];
      if (w == 0) continue;
      const std::uint32_t j = *it;
      matrix_.cols[row_fill_[i]] = j, matrix_.vals[row_fill_[i]++] = -w;
      matrix_.cols[row_fill_[j]] = static_cast<std::uint32_t>(i), matrix_.vals[row_fill_[j]++] = -w;
      for (int a = 0; a < D; ++a) diag[i * D + a] += w, diag[j * D + a] += w;
    }
  }
}

// The first Picard iteration uses the μ of the corrector. The guess is v* plus the last step's
// viscous acceleration, which is close to the answer in a steady or slowly varying flow.
template <int D>
void ImplicitViscosity<D>::correct(const SphParticles<D>& p, const NeighborSearch& search, double dt, const double* drag,
                                   const double* drag_velocity, StepStats& st, const std::function<void()>& update_viscosity) {
  const ImplicitViscositySpec& iv = scene_.sph.implicit;
  const std::size_t n = p.fluid * D;
  vstar_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) vstar_[i] = p.vn[i] + dt * p.acc[i];
  rhs_.resize(n);
  st.converged = true;
  const LinearSolverSettings settings{iv.tolerance, iv.max_iterations};
  for (int k = 0; k < iv.picard_iterations; ++k) {
    if (k > 0) {
      picard_prev_.assign(p.v, p.v + n);
      update_viscosity();
    }
    assemble(p, search, dt, drag, drag_velocity);
#pragma omp parallel for schedule(static)
    for (std::size_t q = 0; q < n; ++q) {
      rhs_[q] = p.m[q / D] * vstar_[q] + wall_rhs_[q];
      if (k == 0) p.v[q] = vstar_[q] + dt * p.visc_acc[q];
    }
    const LinearSolveResult res = solver_.solve(matrix_, rhs_.data(), p.v, settings);
    st.viscous_solves = k + 1;
    st.linear_iterations += res.iterations;
    st.linear_iterations_max = std::max(st.linear_iterations_max, res.iterations);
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
