// The Murata slip channel (configs/verification/slip_channel.yaml) at 10 and 20 particles across
// (label `slow`): the slip-velocity error must fall at first order, the rate the free-slip
// viscous truncation at the wall allows. Measured: slip above yield 2.2 % -> 1.09 % of the scale,
// residual slip of the sticking wall 4.5 % -> 2.3 %.
#include <gtest/gtest.h>

#include <cmath>

#include "support/support.hpp"

namespace cf::test {
namespace {

double slip_error(const std::string& tag, double spacing, const std::string& extra = "") {
  const std::string out = scratch_dir("slow_slip_channel_" + tag + "_" + std::to_string(spacing));
  Result r = run_cfsim("run " + source_path("configs/verification/slip_channel.yaml") + " -o " + out +
                       " -q --threads 2 --set output.vtk=false --set sph.spacing=" + std::to_string(spacing) + " " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto m = read_json(out + "/summary.json")["metrics"];
  return std::abs(m["profile_slip_velocity"].get<double>() - m["profile_slip_velocity_exact"].get<double>()) /
         m["profile_scale"].get<double>();
}

TEST(SlowConvergence, MurataSlipVelocityFirstOrder) {
  const double e1 = slip_error("slip", 1e-4), e2 = slip_error("slip", 5e-5);
  EXPECT_LT(e2, 0.014);
  EXPECT_GT(std::log(e1 / e2) / std::log(2.0), 0.8);
}

TEST(SlowConvergence, MurataStickFirstOrder) {
  const std::string stick = "--set boundaries.plates.yield_stress=1e-3 --set probes.0.slip_yield_stress=1e-3";
  const double e1 = slip_error("stick", 1e-4, stick), e2 = slip_error("stick", 5e-5, stick);
  EXPECT_LT(e2, 0.03);
  EXPECT_GT(std::log(e1 / e2) / std::log(2.0), 0.8);
}

// 3D, 10 across (area dx^2 per wall-adjacent particle): measured +2.2 % of the scale, as in 2D.
TEST(SlowConvergence, MurataSlipChannel3D) {
  const std::string out = scratch_dir("slow_slip_channel_3d");
  Result r = run_cfsim("run " + source_path("configs/verification/slip_channel_3d.yaml") + " -o " + out +
                       " -q --threads 2 --set output.vtk=false");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_json(out + "/summary.json");
  EXPECT_EQ(s["dimension"], 3);
  const auto& m = s["metrics"];
  EXPECT_NEAR(m["profile_slip_velocity"].get<double>(), m["profile_slip_velocity_exact"].get<double>(),
              0.03 * m["profile_scale"].get<double>());
  EXPECT_LT(m["profile_error"].get<double>(), 0.033);
}

}  // namespace
}  // namespace cf::test
