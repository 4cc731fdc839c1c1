// DEM flow table (dissertation §3.3, §4.4): the quick variant of configs/flow_table/dem_series1.yaml
// (r 2-4 mm, about 1 600 particles), filled by the settle stage, the cone lifted, run until the
// spread probe says the spreading has stopped. What a bed this coarse can honestly be held to: the
// cone is filled and struck off, the flow starts and stops within the run, and the spread is within
// 10 % of the experiment's 210 mm. The variant's rolling resistance was calibrated on it (mu_r = 0.028
// gave 216, 200 and 205 mm for seeds 1-3, docs/calibration_dem.md), so this pins the calibration rather than validating it
// independently; 10 % allows for the grain-scale scatter of a 1 600-particle bed across platforms.
// The acceptance figure (5 %) is the full variant's (tests/slow/test_flow_table_dem_full.cpp).
#include <gtest/gtest.h>

#include <string>

#include "support/support.hpp"

namespace cf::test {
namespace {

TEST(FlowTableDem, QuickSeries1FillsSpreadsAndStops) {
  const std::string dir = scratch_dir("flow_table_dem_quick");
  Result r = run_cfsim("run " + source_path("configs/flow_table/dem_series1.yaml") + " --variant quick -o " + dir +
                       " -q --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_json(dir + "/summary.json");
  const auto& m = s["metrics"];
  EXPECT_EQ(s["status"], "completed");
  EXPECT_EQ(s["ended_by"].get<std::string>().rfind("spread:", 0), 0u) << s["ended_by"];
  // The settle stage reached its bound and the strike-off removed the heap above the rim.
  EXPECT_EQ(m["settle.reached"], 1.0);
  EXPECT_GT(m["settle.removed"].get<double>(), 0);
  // The cone (0.344 L) holds N r-uniform 2-4 mm spheres at a random packing fraction 0.55-0.64:
  // N = phi V / (4/3 pi E[r^3]), E[r^3] = (4^4 - 2^4)/(4 x 2) mm^3 = 30 mm^3.
  const double n = s["particles"]["total"].get<double>(), v_mean = 4.0 / 3.0 * 3.14159265 * 30e-9;
  const double fraction = n * v_mean / 0.344e-3;
  EXPECT_GT(fraction, 0.55) << n;
  EXPECT_LT(fraction, 0.64) << n;
  // The flow stopped after the cone cleared (the criterion is looked at from 3 s on).
  EXPECT_EQ(m["spread_stopped"], true);
  EXPECT_GE(m["spread_stop_time_s"].get<double>(), 3.0 - 1e-9);
  EXPECT_NEAR(m["spread_mm"].get<double>(), 210.0, 21.0);
}

}  // namespace
}  // namespace cf::test
