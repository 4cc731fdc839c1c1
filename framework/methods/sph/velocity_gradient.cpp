#include "methods/sph/velocity_gradient.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace cf {

template <int D>
void VelocityGradient<D>::shear_rates(const SphParticles<D>& p, const NeighborSearch& search) {
  using Mat = Eigen::Matrix<double, D, D>;
  // Per particle: B's upper triangle (B is symmetric: Σ V d ⊗ d), then G row-major.
  constexpr int SB = D * (D + 1) / 2, W = SB + D * D;
  slabs_.prepare(p.fluid, W);
  volume_.resize(p.n);
  const double h = kernel_.h;
  const double support2 = 4 * h * h;
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < p.n; ++i) volume_[i] = p.m[i] / p.rho[i];
    slabs_.clear_own();
    double* acc = slabs_.slab();
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < p.fluid; ++i) {
      double xi[D], vi[D], own[W] = {};
      for (int a = 0; a < D; ++a) xi[a] = p.x[i * D + a], vi[a] = p.v[i * D + a];
      const double vol_i = volume_[i];
      for (const std::uint32_t* it = search.begin(i); it != search.end(i); ++it) {
        const std::uint32_t j = *it;
        double d[3] = {0, 0, 0};
        for (int a = 0; a < D; ++a) d[a] = xi[a] - p.x[j * D + a];
        domain_.min_image(d);
        const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        if (r2 >= support2 || r2 == 0) continue;
        const bool j_fluid = j < p.fluid;
        double wall = 1;  // a no-slip wall particle carries the mirrored velocity
        if (!j_fluid) {
          if (groups_[p.group[j] - p.materials].no_slip) wall = no_slip_factor(p, j, d);
          else continue;  // free slip: the wall does not shear the fluid
        }
        const double r = std::sqrt(r2);
        const double fr = kernel_.gradient_factor(r, 1 / r);  // ∇_i W = fr (x_i − x_j)
        const double fi = volume_[j] * fr, fj = vol_i * fr;
        // Both sides get V (x_other − x_self) ⊗ ∇_self W = −V d ⊗ (fr d), and likewise for v.
        double bb[SB], gg[D * D];
        for (int a = 0, k = 0; a < D; ++a)
          for (int b = a; b < D; ++b) bb[k++] = -d[a] * d[b];
        for (int a = 0; a < D; ++a) {
          const double dva = wall * (p.v[j * D + a] - vi[a]);
          for (int b = 0; b < D; ++b) gg[a * D + b] = dva * d[b];
        }
        for (int k = 0; k < SB; ++k) own[k] += fi * bb[k];
        for (int k = 0; k < D * D; ++k) own[SB + k] += fi * gg[k];
        if (j_fluid) {
          double* out = acc + static_cast<std::size_t>(j) * W;
          for (int k = 0; k < SB; ++k) out[k] += fj * bb[k];
          for (int k = 0; k < D * D; ++k) out[SB + k] += fj * gg[k];
        }
      }
      double* out = acc + i * W;
      for (int k = 0; k < W; ++k) out[k] += own[k];
    }
#pragma omp barrier
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < p.fluid; ++i) {
      Mat B, G;
      for (int a = 0, k = 0; a < D; ++a)
        for (int b = a; b < D; ++b, ++k) B(a, b) = B(b, a) = slabs_.sum(i, k);
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) G(a, b) = slabs_.sum(i, SB + a * D + b);
      // A particle with too few neighbours for B to be invertible keeps the plain sum (B ≈ I in the bulk).
      Mat grad = std::abs(B.determinant()) > 1e-3 ? Mat(G * B.inverse()) : Mat(G);
      Mat strain = grad + grad.transpose();
      // Deviatoric: compression adds no shear rate and no bulk viscosity.
      strain.diagonal().array() -= strain.trace() / D;
      p.gamma[i] = std::sqrt(0.5 * (strain.array() * strain.array()).sum());
    }
  }
}

template class VelocityGradient<2>;
template class VelocityGradient<3>;

}  // namespace cf
