#include "methods/sph/kernel.hpp"

#include <cmath>

namespace cf {

CubicSpline::CubicSpline(int dim, double H) : h(H) {
  alpha = dim == 2 ? 10.0 / (7.0 * M_PI * H * H) : 1.0 / (M_PI * H * H * H);
}

double CubicSpline::w(double r) const {
  const double q = r / h;
  if (q < 1) return alpha * (1 - 1.5 * q * q + 0.75 * q * q * q);
  if (q < 2) return alpha * 0.25 * (2 - q) * (2 - q) * (2 - q);
  return 0;
}

double CubicSpline::dw_dr(double r) const {
  const double q = r / h;
  if (q < 1) return alpha * (-3 * q + 2.25 * q * q) / h;
  if (q < 2) return -alpha * 0.75 * (2 - q) * (2 - q) / h;
  return 0;
}

}  // namespace cf
