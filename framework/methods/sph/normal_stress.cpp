#include "methods/sph/normal_stress.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/errors.hpp"
#include "plugin/registry.hpp"

namespace cf {

template <int D>
NormalStress<D>::NormalStress(const RunModel& model)
    : scene_(model.scene()), h_(scene_.sph.smoothing_ratio * scene_.sph.spacing), dx_(scene_.sph.spacing) {
  const Scene& scene = model.scene();
  g_ = gravity_magnitude(scene);
  for (const auto& m : scene.materials) {
    rho0_.push_back(m.density);
    hydrostatic_.push_back(m.hydrostatic_normal_stress);
    if (!m.hydrostatic_normal_stress) continue;
    any_hydrostatic_ = true;
    if (!model.law(m.law).info().needs_normal_stress)
      throw InputError(m.normal_stress_where, fmt::format("law '{}' of material '{}' uses no normal stress", m.law.name, m.name));
    int axis = -1, nonzero = 0;
    for (int a = 0; a < D; ++a)
      if (scene.gravity[a] != 0) axis = a, ++nonzero;
    if (nonzero != 1)
      throw InputError(m.normal_stress_where, "a hydrostatic normal stress needs gravity along one coordinate axis (it "
                                              "measures depth along it)");
    up_ = axis, up_sign_ = scene.gravity[axis] < 0 ? 1 : -1;
  }
  if (any_hydrostatic_) {
    for (int a = 0, k = 0; a < D; ++a)
      if (a != up_) columns_[k++] = std::max(1, static_cast<int>(std::ceil(scene.domain.length(a) / (2 * h_))));
    column_top_.resize(static_cast<std::size_t>(columns_[0]) * columns_[1]);
  }
}

// The vertical column of width 2H (across the up axis) that holds position x.
template <int D>
std::size_t NormalStress<D>::column_of(const double* x) const {
  std::size_t index = 0;
  for (int a = 0, k = 0; a < D; ++a) {
    if (a == up_) continue;
    const int c = static_cast<int>(std::floor((x[a] - scene_.domain.lo[a]) / (2 * h_)));
    index = index * columns_[k] + std::clamp(c, 0, columns_[k] - 1);
    ++k;
  }
  return index;
}

template <int D>
void NormalStress<D>::compute(const SphParticles<D>& p) {
  if (any_hydrostatic_) {
    std::fill(column_top_.begin(), column_top_.end(), -std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < p.fluid; ++i) {
      double& top = column_top_[column_of(p.x + i * D)];
      top = std::max(top, up_sign_ * p.x[i * D + up_]);
    }
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < p.fluid; ++i) {
    if (hydrostatic_[p.group[i]]) {
      const double depth = column_top_[column_of(p.x + i * D)] + 0.5 * dx_ - up_sign_ * p.x[i * D + up_];
      p.sigma_n[i] = rho0_[p.group[i]] * g_ * std::max(depth, 0.0);
    } else {
      p.sigma_n[i] = std::max(p.p[i], 0.0);
    }
  }
}

template class NormalStress<2>;
template class NormalStress<3>;

}  // namespace cf
