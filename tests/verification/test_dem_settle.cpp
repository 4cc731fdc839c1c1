// The settle stage (scene settle:; the source gives only the particle counts, dissertation §4.4): a cup filled
// by settling through a collar, struck off at its rim, then clumped and bonded by the standing-time
// model in the settled contacts (configs/verification/dem_settle_fill.yaml).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support/support.hpp"

namespace cf::test {
namespace {

const std::string kScene = source_path("configs/verification/dem_settle_fill.yaml");

// One step of the flow after the stage: the state is the settled, struck-off bed.
TEST(DemSettle, FillsTheCupStrikesItOffAndStartsTheClockAtZero) {
  const std::string out = scratch_dir("dem_settle_fill");
  Result r = run_cfsim("run " + kScene + " -o " + out + " -q --set time.end=1e-4");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_json(out + "/summary.json");
  const auto& m = s["metrics"];
  // The bed came to rest: the mean kinetic energy per particle fell below the bound after rising
  // above it (the fall), well before max_time.
  EXPECT_EQ(m["settle.reached"], 1.0);
  EXPECT_LT(m["settle.kinetic_energy_per_particle_J"].get<double>(), 1e-9);
  EXPECT_GT(m["settle.peak_kinetic_energy_per_particle_J"].get<double>(), 1e-9);
  EXPECT_LT(m["settle.time_s"].get<double>(), 1.5);
  // Struck off at the rim: every centre at or below 20 mm, some removed; the run's particles are the
  // survivors, and the clock restarted (the simulated time is the flow's alone).
  EXPECT_LE(m["max_height_m"].get<double>(), 0.02 + 1e-6);
  EXPECT_GT(m["settle.removed"].get<double>(), 0);
  const double n = m["settle.particles"].get<double>();
  EXPECT_EQ(s["particles"]["total"].get<double>(), n);
  EXPECT_EQ(n + m["settle.removed"].get<double>(), m["settle.particles_before_strike_off"].get<double>());
  EXPECT_NEAR(s["simulated_time_s"].get<double>(), 1e-4, 1e-12);
  // A random packing in the cup: the particles' volume over the cup's (radius 15 mm, 20 mm) with
  // radii uniform in 1-1.5 mm, E[r^3] = (1.5^4 - 1)/(4 x 0.5) mm^3. Against a wall a packing is
  // looser than in bulk (0.55-0.64, case (6) of test_dem_verification.cpp), and the strike-off leaves the top layer
  // partly empty: 0.50-0.64.
  const double v_mean = 4.0 / 3.0 * M_PI * (std::pow(1.5e-3, 4) - std::pow(1e-3, 4)) / (4 * 0.5e-3);
  const double fraction = n * v_mean / (M_PI * 0.015 * 0.015 * 0.02);
  EXPECT_GT(fraction, 0.50) << n;
  EXPECT_LT(fraction, 0.64) << n;
  // The standing-time set-up came after the stage: N_h = 8.19 % of the settled count as clumps of
  // 10 (nearest whole number of clumps), bonds between free touching particles.
  EXPECT_NEAR(m["standing_time.clumped_particles_target"].get<double>(), 0.0819 * n, 0.001 * n);
  EXPECT_EQ(m["standing_time.clumps_requested"].get<double>(), std::floor(0.0819 * n / 10 + 0.5));
  EXPECT_EQ(m["standing_time.clumps_made"], m["standing_time.clumps_requested"]);
  EXPECT_GT(m["standing_time.bonds_placed"].get<double>(), n);  // a settled bed: > 2 contacts per particle
}

TEST(DemSettle, AWallOfOneStageNeedsTheStage) {
  Result r = run_cfsim("validate " + kScene + " --set settle=null");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("a wall of one stage needs a settle: stage"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace cf::test
