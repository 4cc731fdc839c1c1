// The decades of the stiff-law sweeps of docs/stability.md that the suite leaves out
// (tests/verification/test_stability.cpp runs beta = 1, 1e3, 1e5 s and mu_y / eta_b = 10, 1e3,
// 1e6, and vgm's pre-failure viscosity at 1e3 and 1e6 Pa.s): the same checks at every other decade.
#include <gtest/gtest.h>

#include "verification/stability_cases.hpp"

namespace cf::test {
namespace {

class PapanastasiouSweep : public ::testing::TestWithParam<double> {};
TEST_P(PapanastasiouSweep, PlugFlowAtTheAcousticStep) {
  const double beta = GetParam();
  stability::check_plug_flow("configs/stability/plug_flow_papanastasiou.yaml", "sweep_beta_" + std::to_string(static_cast<long>(beta)),
                             "materials.paste.beta", beta, beta >= 10);
}
INSTANTIATE_TEST_SUITE_P(Beta, PapanastasiouSweep, ::testing::Values(10.0, 100.0, 1e4));

class BiViscositySweep : public ::testing::TestWithParam<double> {};
TEST_P(BiViscositySweep, PlugFlowAtTheAcousticStep) {
  const double ratio = GetParam();
  stability::check_plug_flow("configs/stability/plug_flow_bi_viscosity.yaml", "sweep_ratio_" + std::to_string(static_cast<long>(ratio)),
                             "materials.paste.viscosity_ratio", ratio, ratio >= 100);
}
INSTANTIATE_TEST_SUITE_P(Ratio, BiViscositySweep, ::testing::Values(100.0, 1e4, 1e5));

class VgmSweep : public ::testing::TestWithParam<double> {};
TEST_P(VgmSweep, PlugFlowAtTheAcousticStep) {
  stability::check_vgm_plug_flow(GetParam(), "sweep_vgm_" + std::to_string(static_cast<long>(GetParam())));
}
INSTANTIATE_TEST_SUITE_P(PreFailureViscosity, VgmSweep, ::testing::Values(1e4, 1e5));

}  // namespace
}  // namespace cf::test
