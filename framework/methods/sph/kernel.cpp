#include "methods/sph/kernel.hpp"

#include <cmath>

namespace cf {

CubicSpline::CubicSpline(int dim, double H) : h(H) {
  alpha = dim == 2 ? 10.0 / (7.0 * M_PI * H * H) : 1.0 / (M_PI * H * H * H);
}

}  // namespace cf
