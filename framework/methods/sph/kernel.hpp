// Cubic spline kernel of Monaghan & Lattanzio (1985), support radius 2H (dissertation eqs. 5-5 to 5-8).
#pragma once

namespace cf {

struct CubicSpline {
  double h = 1, alpha = 1;  // α_d / H^d folded in
  CubicSpline(int dim, double H);
  double w(double r) const;
  double dw_dr(double r) const;  // ∂W/∂r
};

}  // namespace cf
