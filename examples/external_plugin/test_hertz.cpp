// The cfsim contact conformance kit on the hertz plugin, out of tree: the kit is a header of the
// installed package (<prefix>/include/cfsim/testing/contact_conformance.hpp). Hertz contacts have
// no dashpot: a head-on impact rebounds at e = 1.
#include "testing/contact_conformance.hpp"

namespace {

cf::conformance::ContactCase hertz(std::string label, std::map<std::string, double> params) {
  cf::conformance::ContactCase c;
  c.plugin = "hertz";
  c.label = std::move(label);
  c.params = std::move(params);
  c.params["stiffness_radius"] = 1e-3;
  c.restitution = 1;
  return c;
}

}  // namespace

INSTANTIATE_TEST_SUITE_P(Hertz, ContactLawConformance,
                         ::testing::Values(hertz("glass", {{"youngs_modulus", 1e7}, {"friction", 0.5}}),
                                           hertz("frictionless", {{"youngs_modulus", 1e6}, {"friction", 0}})),
                         cf::conformance::contact_case_name);
