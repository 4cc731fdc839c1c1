#include "methods/sph/velocity_gradient.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace cf {

template <int D>
void VelocityGradient<D>::shear_rates(const SphParticles<D>& p, const NeighborSearch& search) {
  using Mat = Eigen::Matrix<double, D, D>;
  constexpr int W = 2 * D * D;  // B then G, row-major
  slabs_.prepare(p.fluid, W);
  const double h = kernel_.h;
  const double support2 = 4 * h * h;
#pragma omp parallel
  {
    slabs_.clear_own();
    double* acc = slabs_.slab();
#pragma omp for schedule(static, 64)
    for (std::size_t i = 0; i < p.fluid; ++i) {
      for (const std::uint32_t* it = search.begin(i); it != search.end(i); ++it) {
        const std::uint32_t j = *it;
        double d[3] = {0, 0, 0};
        for (int a = 0; a < D; ++a) d[a] = p.x[i * D + a] - p.x[j * D + a];
        domain_.min_image(d);
        const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        if (r2 >= support2 || r2 == 0) continue;
        const double r = std::sqrt(r2);
        const double fr = kernel_.dw_dr(r) / r;  // ∇_i W = fr (x_i − x_j) = −∇_j W
        const double fi = p.m[j] / p.rho[j] * fr, fj = p.m[i] / p.rho[i] * fr;
        const bool j_fluid = j < p.fluid;
        double wall = 1;  // a no-slip wall particle carries the mirrored velocity
        if (!j_fluid) {
          if (groups_[p.group[j] - p.materials].spec->no_slip) wall = no_slip_factor(p, j, d);
          else continue;  // free slip: the wall does not shear the fluid
        }
        for (int a = 0; a < D; ++a)
          for (int b = 0; b < D; ++b) {
            // Both sides get V (x_other − x_self) ⊗ ∇_self W = −V d ⊗ (fr d), and likewise for v.
            const double bb = -d[a] * d[b];
            const double gg = wall * (p.v[j * D + a] - p.v[i * D + a]) * d[b];
            acc[i * W + a * D + b] += fi * bb;
            acc[i * W + D * D + a * D + b] += fi * gg;
            if (j_fluid) acc[j * W + a * D + b] += fj * bb, acc[j * W + D * D + a * D + b] += fj * gg;
          }
      }
    }
#pragma omp barrier
#pragma omp for schedule(static, 64)
    for (std::size_t i = 0; i < p.fluid; ++i) {
      Mat B, G;
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) B(a, b) = slabs_.sum(i, a * D + b), G(a, b) = slabs_.sum(i, D * D + a * D + b);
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
