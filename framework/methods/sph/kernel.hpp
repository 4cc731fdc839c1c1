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
  double dw_dr(double r) const {  // ∂W/∂r
    const double q = r / h;
    if (q < 1) return alpha * (-3 * q + 2.25 * q * q) / h;
    if (q < 2) return -alpha * 0.75 * (2 - q) * (2 - q) / h;
    return 0;
  }
};

}  // namespace cf
