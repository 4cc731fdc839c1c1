// Cubic spline kernel of Monaghan & Lattanzio (1985), support radius 2H (dissertation eqs. 5-5 to 5-8).
#pragma once

namespace cf {

struct CubicSpline {
  double h = 1, alpha = 1;  // α_d / H^d folded in
  CubicSpline(int dim, double H);
  // Inline: the pair loops call them once per pair.
  double w(double r) const {
    const double q = r / h;
    if (q < 1) return alpha * (1 - 1.5 * q * q + 0.75 * q * q * q);
    if (q < 2) return alpha * 0.25 * (2 - q) * (2 - q) * (2 - q);
    return 0;
  }
  // (∂W/∂r) / r, as the pair loops write it: α/H² (2.25 q − 3) for q < 1, −0.75 α/H (2 − q)² / r for q < 2.
  double dw_dr_over_r(double r) const {
    const double q = r / h;
    if (q < 1) return alpha / (h * h) * (2.25 * q - 3);
    if (q < 2) return -0.75 * alpha / h * (2 - q) * (2 - q) / r;
    return 0;
  }
  double dw_dr(double r) const {  // ∂W/∂r
    const double q = r / h;
    if (q < 1) return alpha * (-3 * q + 2.25 * q * q) / h;
    if (q < 2) return -alpha * 0.75 * (2 - q) * (2 - q) / h;
    return 0;
  }
};

}  // namespace cf
