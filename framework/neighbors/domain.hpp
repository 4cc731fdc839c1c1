// The simulation box: bounds, and which axes are periodic.
#pragma once

#include <array>
#include <cmath>

namespace cf {

struct Domain {
  int dim = 2;
  std::array<double, 3> lo{0, 0, 0};
  std::array<double, 3> hi{1, 1, 1};
  std::array<bool, 3> periodic{false, false, false};

  double length(int a) const { return hi[a] - lo[a]; }
  bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }

  // Shortest image of a displacement along periodic axes.
  void min_image(double* d) const {
    for (int a = 0; a < dim; ++a)
      if (periodic[a]) d[a] -= length(a) * std::nearbyint(d[a] / length(a));
  }
  // Maps a position back into the box along periodic axes.
  void wrap(double* x) const {
    for (int a = 0; a < dim; ++a)
      if (periodic[a]) {
        double L = length(a);
        x[a] -= L * std::floor((x[a] - lo[a]) / L);
        if (x[a] >= hi[a]) x[a] -= L;  // rounding at the upper edge
      }
  }
  bool inside(const double* x) const {
    for (int a = 0; a < dim; ++a)
      if (!periodic[a] && (x[a] < lo[a] || x[a] > hi[a])) return false;
    return true;
  }
};

}  // namespace cf
