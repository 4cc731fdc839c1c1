// The verification scenes at finer resolutions (label `slow`, not in CI): the errors must fall
// from the coarse values asserted in tests/verification at the rate the scheme promises.
// tools/verification_report.py runs the full ladder of resolutions and writes docs/verification.md.
#include <gtest/gtest.h>

#include <cmath>

#include "support/support.hpp"

namespace cf::test {
namespace {

nlohmann::json run_at(const std::string& scene, const std::string& tag, double spacing) {
  const std::string out = scratch_dir("slow_" + tag + "_" + std::to_string(spacing));
  Result r = run_cfsim("run " + source_path("configs/verification/" + scene) + " -o " + out +
                       " -q --threads 2 --set output.vtk=false --set sph.spacing=" + std::to_string(spacing));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return read_json(out + "/summary.json")["metrics"];
}

double order(double e_coarse, double e_fine, double ratio) { return std::log(e_coarse / e_fine) / std::log(ratio); }

// Second order with the mirrored no-slip wall: 1.4 % -> 0.36 % -> 0.097 % at 10, 20, 40 across.
TEST(SlowConvergence, PoiseuilleNewtonianSecondOrder) {
  const double e1 = run_at("poiseuille.yaml", "poiseuille", 1e-4)["profile_error"];
  const double e2 = run_at("poiseuille.yaml", "poiseuille", 5e-5)["profile_error"];
  const double e3 = run_at("poiseuille.yaml", "poiseuille", 2.5e-5)["profile_error"];
  EXPECT_GT(order(e1, e2, 2), 1.7);
  EXPECT_GT(order(e2, e3, 2), 1.7);
  EXPECT_LT(e3, 0.0015);
}

class SlowBingham : public ::testing::TestWithParam<const char*> {};

// Against the law's own steady flow: 8.5 % at 10 across, 3 % at 20 (order ~1.5).
TEST_P(SlowBingham, ErrorFallsWithResolution) {
  const std::string law = GetParam();
  const double e1 = run_at("bingham_poiseuille_" + law + ".yaml", law, 0.01)["profile_error_vs_law"];
  const double e2 = run_at("bingham_poiseuille_" + law + ".yaml", law, 0.005)["profile_error_vs_law"];
  EXPECT_LT(e2, 0.04);
  EXPECT_GT(order(e1, e2, 2), 1.0);
}

INSTANTIATE_TEST_SUITE_P(Laws, SlowBingham, ::testing::Values("bingham", "regularized_bingham", "bi_viscosity"));

// At dx = 0.01 the pressure error is 2.3 % (0.9 % at 0.02): the artificial viscosity, which damps
// the acoustic start-up, shrinks with H. The density bound of the issue holds at every size.
TEST(SlowConvergence, StillWaterFiner) {
  auto m = run_at("still_water.yaml", "still_water", 0.01);
  EXPECT_LT(m["max_density_error"].get<double>(), 0.01);
  EXPECT_LT(m["pressure_error"].get<double>(), 0.03);
  EXPECT_LT(m["max_surface_drift_spacings"].get<double>(), 0.02);
}

// At dx = 0.01 (the benchmark's fine size) the front stays within 15 % of Martin & Moyce.
TEST(SlowConvergence, DamBreakFine) {
  auto m = run_at("dam_break.yaml", "dam_break", 0.01);
  for (int k = 1; k <= 3; ++k) EXPECT_LT(std::abs(m["front_error_T" + std::to_string(k)].get<double>()), 0.15);
}

}  // namespace
}  // namespace cf::test
