// The cfsim conformance kit on the herschel_bulkley plugin, out of tree: the kit is a header of the
// installed package (<prefix>/include/cfsim/testing/conformance.hpp).
#include "testing/conformance.hpp"

namespace {

cf::conformance::LawCase hb(std::string label, std::map<std::string, double> params) {
  cf::conformance::LawCase c;
  c.plugin = "herschel_bulkley";
  c.label = std::move(label);
  c.params = std::move(params);
  return c;
}

}  // namespace

INSTANTIATE_TEST_SUITE_P(HerschelBulkley, ConstitutiveLawConformance,
                         ::testing::Values(hb("shear_thinning", {{"yield_stress", 20}, {"consistency", 5}, {"flow_index", 0.6}}),
                                           hb("shear_thickening", {{"yield_stress", 20}, {"consistency", 5}, {"flow_index", 1.4}}),
                                           hb("power_law", {{"yield_stress", 0}, {"consistency", 2}, {"flow_index", 0.5}})),
                         cf::conformance::case_name);
