// Tait's equation of state for weakly compressible SPH (Monaghan 1994; dissertation eq. 5-13):
// p = B ((ρ/ρ0)^γ − 1), B = c0² ρ0 / γ, γ = 7. The SPH step and the hydrostatic probe share it.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace cf {

struct TaitEquationOfState {
  static constexpr double gamma = 7;  // pressure() expands the power by hand
  double rho0 = 1, b = 1;
  TaitEquationOfState(double sound_speed, double reference_density)
      : rho0(reference_density), b(sound_speed * sound_speed * reference_density / gamma) {}
  double pressure(double rho) const {
    const double x = rho / rho0, x2 = x * x;
    return b * (x2 * x2 * x2 * x - 1);  // γ = 7, without pow()
  }
  // The density at which the pressure is p (the hydrostatic start, the probe's reference).
  double density(double p) const { return rho0 * std::pow(1 + p / b, 1 / gamma); }
};

// p_i from ρ_i with the equation of state of particle i's group.
inline void tait_pressures(const std::vector<TaitEquationOfState>& eos, const std::int32_t* group, const double* rho,
                           double* p, std::size_t n) {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) p[i] = eos[group[i]].pressure(rho[i]);
}

}  // namespace cf
