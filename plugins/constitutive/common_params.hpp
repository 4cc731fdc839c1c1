// Parameter declarations shared by the Bingham family, so each law states them the same way.
#pragma once

#include "plugin/plugin_api.hpp"

namespace cf::bingham_family {

inline ParamSpec yield_stress() { return ParamSpec::number("yield_stress", "Pa", "Bingham yield stress tau0").at_least(0); }

inline ParamSpec plastic_viscosity() {
  return ParamSpec::number("plastic_viscosity", "Pa.s", "plastic (Bingham) viscosity eta_b").above(0);
}

// The yield test every law of the family shares: the stress has reached tau0.
inline std::uint8_t yielded(double mu_app, double shear_rate, double tau0) { return mu_app * shear_rate >= tau0 ? 1 : 0; }

}  // namespace cf::bingham_family
