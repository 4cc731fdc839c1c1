// DEM flow table of series 1 at the dissertation's size (the acceptance run; dissertation §4.4): r uniform
// 1-2 mm in the reconstructed JIS cone, filled by the settle stage, the calibrated base set
// (docs/calibration_dem.md). The spread must be within 5 % of the experiment's 210 mm (Table 3.1).
// Slow: about 10^9 particle-steps.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support/support.hpp"

namespace cf::test {
namespace {

TEST(FlowTableDemFull, Series1SpreadWithinFivePercentOf210mm) {
  const std::string dir = scratch_dir("flow_table_dem_full_series1");
  Result r = run_cfsim("run " + source_path("configs/flow_table/dem_series1.yaml") + " -o " + dir + " -q --set output.vtk=false");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_json(dir + "/summary.json");
  const auto& m = s["metrics"];
  EXPECT_EQ(m["settle.reached"], 1.0);
  EXPECT_EQ(m["spread_stopped"], true);
  EXPECT_NEAR(m["spread_mm"].get<double>(), 210.0, 0.05 * 210.0);
}

}  // namespace
}  // namespace cf::test
