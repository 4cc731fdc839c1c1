#include "methods/sph/kernel.hpp"

#include <cmath>

namespace cf {

CubicSpline::CubicSpline(int dim, double H) : h(H) {
  alpha = dim == 2 ? 10.0 / (7.0 * M_PI * H * H) : 1.0 / (M_PI * H * H * H);
  inv_h_ = 1 / H;
  c_inner_ = alpha / (H * H);
  c_outer_ = -0.75 * alpha / H;
}

}  // namespace cf
