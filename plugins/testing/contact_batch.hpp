// A batch of contacts for a contact law's unit tests, with the law's state and zeroed outputs:
// `xi` is the first state array (a shear spring, dim per contact) and `roll` the second (a
// rolling moment, spin per contact); a law reads only the arrays its FieldSpecs declare. Arrays
// are structures of arrays as in ContactBatch, with stride n: at(array, k, c) is component c of
// contact k.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "plugin/plugin_api.hpp"

namespace cf::plugin_testing {

struct ContactTestBatch {
  int dim, spin;
  std::size_t n;
  std::vector<double> normal, overlap, rv, rw, ai, aj, meff, reff, rmin, xi, roll, force, ti, tj;
  std::vector<std::uint8_t> fresh, bonded;
  std::vector<double*> state;
  explicit ContactTestBatch(int d, std::size_t count = 1)
      : dim(d), spin(d == 3 ? 3 : 1), n(count), normal(n * d, 0.0), overlap(n, 0.0), rv(n * d, 0.0), rw(n * spin, 0.0),
        ai(n * d, 0.0), aj(n * d, 0.0), meff(n, 1e-4), reff(n, 1e-3), rmin(n, 1e-3), xi(n * d, 0.0), roll(n * spin, 0.0),
        force(n * d, 0.0), ti(n * spin, 0.0), tj(n * spin, 0.0), fresh(n, 0), bonded(n, 0) {}
  cf::ContactBatch view(double dt) {
    state = {xi.data(), roll.data()};
    cf::ContactBatch b;
    b.dim = dim, b.spin = spin, b.n = n, b.stride = n, b.dt = dt;
    b.normal = normal.data(), b.overlap = overlap.data(), b.rel_velocity = rv.data(), b.rel_omega = rw.data();
    b.arm_i = ai.data(), b.arm_j = aj.data(), b.eff_mass = meff.data(), b.eff_radius = reff.data(), b.min_radius = rmin.data();
    b.fresh = fresh.data(), b.bonded = bonded.data(), b.state = state.data();
    b.force = force.data(), b.torque_i = ti.data(), b.torque_j = tj.data();
    return b;
  }
  double& at(std::vector<double>& array, std::size_t k, int c) { return array[c * n + k]; }
  void zero_outputs() {
    std::fill(force.begin(), force.end(), 0.0), std::fill(ti.begin(), ti.end(), 0.0), std::fill(tj.begin(), tj.end(), 0.0);
  }
};

}  // namespace cf::plugin_testing
