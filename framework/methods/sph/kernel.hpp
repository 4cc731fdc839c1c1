// Cubic spline kernel of Monaghan & Lattanzio (1985), support radius 2H (dissertation eqs. 5-5 to 5-8).
#pragma once

namespace cf {

struct CubicSpline {
  double h = 1, alpha = 1;  // α_d / H^d folded in
  CubicSpline(int dim, double H);
  // ∇_i W = gradient_factor (x_i − x_j): (∂W/∂r) / r at 0 < r < 2H, from r and 1/r (the pair loops
  // have both): α/H² (2.25 q − 3) for q < 1, −0.75 α/H (2 − q)² / r for q < 2. Inline: once per pair.
  double gradient_factor(double r, double inv_r) const {
    const double q = r * inv_h_;
    return q < 1 ? c_inner_ * (2.25 * q - 3) : c_outer_ * (2 - q) * (2 - q) * inv_r;
  }

 private:
  double inv_h_ = 1, c_inner_ = 1, c_outer_ = 1;
};

}  // namespace cf
