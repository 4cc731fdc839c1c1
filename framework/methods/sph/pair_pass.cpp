#include "methods/sph/pair_pass.hpp"

#include <algorithm>
#include <cmath>

namespace cf {

template <int D>
double PairPass<D>::run(const SphParticles<D>& p, const NeighborSearch& search, bool explicit_viscosity,
                        const ViscousWeights* weights) {
  const bool periodic = scene_.domain.any_periodic();
  if (periodic && explicit_viscosity) return pass<true, true, false>(p, search, nullptr);
  if (explicit_viscosity) return pass<false, true, false>(p, search, nullptr);
  if (periodic) return weights ? pass<true, false, true>(p, search, weights) : pass<true, false, false>(p, search, nullptr);
  return weights ? pass<false, false, true>(p, search, weights) : pass<false, false, false>(p, search, nullptr);
}

template <int D>
template <bool Periodic, bool Viscous, bool Weights>
double PairPass<D>::pass(const SphParticles<D>& p, const NeighborSearch& search, const ViscousWeights* weights) {
  constexpr int W = D + 1;  // acceleration, density rate
  const int nm = p.materials;
  const double h = kernel_.h;
  const double alpha_c0_h = scene_.sph.artificial_viscosity * scene_.sph.sound_speed * h;
  // Density diffusion between particles of one material: D_i = delta h c0 sum_j psi_ji . grad_i W_ij
  // m_j / rho_j, psi_ji = 2 (rho_j - rho_i - (rho_j - rho_i)_hydrostatic) x_ji / |x_ji|^2 (Molteni
  // & Colagrossi 2009; the hydrostatic part, rho0 g . x_ji / c0^2, taken out as Fourtakas et al.
  // 2019 do, so that a column at rest is left alone).
  const double delta_h_c0 = scene_.sph.density_diffusion * scene_.sph.sound_speed * h;
  const double inv_c02 = 1 / (scene_.sph.sound_speed * scene_.sph.sound_speed);
  const double eta2 = 0.01 * h * h;
  const double support2 = 4 * h * h;
  const Domain& dom = scene_.domain;
  const std::size_t n = p.n, n_fluid = p.fluid;
  double max_vterm = 0;
  slabs_.prepare(n, W);
#pragma omp parallel reduction(max : max_vterm)
  {
    slabs_.clear_own();
    double* out = slabs_.slab();
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) p.p_rho2[i] = p.p[i] / (p.rho[i] * p.rho[i]);
    // One contiguous range of rows per thread: a row's neighbours are mostly in the thread's own
    // range (particles are sorted by cell), which measured about 10 % faster on 2 threads than
    // interleaved chunks of 64 rows.
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n_fluid; ++i) {
      double xi[D], vi[D], acc[D] = {};
      for (int a = 0; a < D; ++a) xi[a] = p.x[i * D + a], vi[a] = p.v[i * D + a];
      double drho = 0;
      const double pi = p.p_rho2[i], rhoi = p.rho[i], mi = p.m[i];
      const double mui = Viscous ? p.mu[i] : 0;
      const std::int32_t gi = p.group[i];
      const double rho0_i = scene_.materials[gi].density;
      if constexpr (Weights)
        for (int a = 0; a < D; ++a) weights->wall_diag[i * D + a] = 0, weights->wall_rhs[i * D + a] = 0;
      for (const std::uint32_t* it = search.begin(i); it != search.end(i); ++it) {
        const std::uint32_t j = *it;
        if constexpr (Weights) weights->pair[it - weights->list0] = 0;
        double d[3] = {0, 0, 0}, dv[D];
        for (int a = 0; a < D; ++a) d[a] = xi[a] - p.x[j * D + a], dv[a] = vi[a] - p.v[j * D + a];
        if constexpr (Periodic) dom.min_image(d);
        double r2 = 0, vr = 0;
        for (int a = 0; a < D; ++a) r2 += d[a] * d[a], vr += dv[a] * d[a];
        if (r2 >= support2 || r2 == 0) continue;
        const double r = std::sqrt(r2), inv_r = 1 / r;
        const double fr = kernel_.gradient_factor(r, inv_r);  // ∇_i W = fr (x_i − x_j)
        if constexpr (Weights) add_viscous_weight(p, groups_, *weights, i, j, d, r2, fr, it);
        const double mj = p.m[j];
        const bool j_fluid = j < n_fluid;
        drho += mj * vr * fr;
        out[j * W + D] += mi * vr * fr;
        if (delta_h_c0 > 0 && j_fluid && p.group[j] == gi) {
          double gd = 0;
          for (int a = 0; a < D; ++a) gd += scene_.gravity[a] * d[a];
          const double jump = (p.rho[j] - rhoi) + rho0_i * gd * inv_c02;  // less the hydrostatic difference
          const double flux = 2 * delta_h_c0 * jump * fr;
          drho -= flux * mj / p.rho[j];
          out[j * W + D] += flux * mi / rhoi;
        }
        max_vterm = std::max(max_vterm, std::abs(vr) * inv_r * inv_r);
        // The pair's symmetric part: −(P_i + P_j) + Π_ij, with the masses applied per side. Π uses
        // c̄_ij = c0: the Tait sound speed c0 (ρ/ρ0)³ differs from it by 3δ, about 3 % at δ = 1 %.
        double common = -(pi + p.p_rho2[j]);
        if (!j_fluid && !groups_[p.group[j] - nm].spec->adhesion) common = -(std::max(pi, 0.0) + std::max(p.p_rho2[j], 0.0));
        if (vr < 0) common += 2 * alpha_c0_h * vr / ((r2 + eta2) * (rhoi + p.rho[j]));
        common *= fr;
        double visc = 0;
        if constexpr (Viscous) {
          if (mui > 0) {
            double muj = mui;  // a no-slip wall takes the fluid's own viscosity
            bool coupled = true;
            double wall = 1;
            if (j_fluid) muj = p.mu[j];
            else if ((coupled = groups_[p.group[j] - nm].no_slip)) wall = no_slip_factor(p, j, d);
            // (free slip: no tangential coupling)
            if (coupled && muj > 0) visc = wall * 4 * mui * muj / (mui + muj) / (rhoi * p.rho[j]) * (r2 * fr) / (r2 + eta2);
          }
        }
        for (int a = 0; a < D; ++a) {
          const double pair = common * d[a] + visc * dv[a];  // force on i per unit (m_i m_j)
          acc[a] += mj * pair;
          if (j_fluid) out[j * W + a] -= mi * pair;
        }
      }
      for (int a = 0; a < D; ++a) out[i * W + a] += acc[a];
      out[i * W + D] += drho;
    }
#pragma omp barrier
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const bool fluid = i < n_fluid;
      for (int a = 0; a < D; ++a) p.acc[i * D + a] = fluid ? slabs_.sum(i, a) + scene_.gravity[a] : 0;
      p.drho[i] = slabs_.sum(i, D);
    }
  }
  return h * max_vterm;
}

template class PairPass<2>;
template class PairPass<3>;

}  // namespace cf
