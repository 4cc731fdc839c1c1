// σ_n for the laws that ask for it: max(p, 0) (the dissertation's default), or, for a material with
// `normal_stress: hydrostatic`, ρ0 |g| (z_free − z), z_free the free surface above the particle: the
// highest fluid particle of its column (width 2H across the up axis) plus half a spacing.
#pragma once

#include <vector>

#include "methods/sph/particles.hpp"

namespace cf {

template <int D>
class NormalStress {
 public:
  // Throws InputError for a hydrostatic material whose law uses no σ_n, or gravity off the axes.
  explicit NormalStress(const RunModel& model);
  bool any_hydrostatic() const { return any_hydrostatic_; }
  void compute(const SphParticles<D>& p);
  std::size_t bytes() const { return column_top_.capacity() * sizeof(double); }

 private:
  std::size_t column_of(const double* x) const;
  const Scene& scene_;
  double h_, dx_;
  std::vector<double> rho0_;       // per material
  std::vector<char> hydrostatic_;  // per material
  bool any_hydrostatic_ = false;
  int up_ = D - 1;
  double up_sign_ = 1, g_ = 0;
  int columns_[2] = {1, 1};
  std::vector<double> column_top_;
};

}  // namespace cf
