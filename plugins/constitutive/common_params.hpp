// Parameter declarations shared by the Bingham family, so each law states them the same way.
#pragma once

#include "plugin/plugin_api.hpp"

namespace cf::bingham_family {

inline ParamSpec yield_stress() {
  ParamSpec p;
  p.name = "yield_stress";
  p.unit = "Pa";
  p.description = "Bingham yield stress tau0";
  p.min = 0;
  return p;
}

inline ParamSpec plastic_viscosity() {
  ParamSpec p;
  p.name = "plastic_viscosity";
  p.unit = "Pa.s";
  p.description = "plastic (Bingham) viscosity eta_b";
  p.min = 0;
  p.min_inclusive = false;
  return p;
}

// The yield test every law of the family shares: the stress has reached tau0.
inline std::uint8_t yielded(double mu_app, double shear_rate, double tau0) { return mu_app * shear_rate >= tau0 ? 1 : 0; }

}  // namespace cf::bingham_family
