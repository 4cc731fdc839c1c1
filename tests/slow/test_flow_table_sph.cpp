// SPH flow table (dissertation §3.3): configs/flow_table/sph_series5_vgm.yaml, mortar No.5
// (vgm) in 3D at dx = 5 mm, the cone lifted in 3 s. About 16 thousand particles and 10^5 steps:
// hours on two cores, so slow. What it is held to: the run ends by the spread's stop criterion, the
// mortar spread beyond the cone's 100 mm base, and the spread is round (the four radii agree).
// The dissertation's 168 mm (Table 3.1) is reported beside it (docs/lflow_results.md), not
// asserted: the SPH flow table is not a calibrated case of the source.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "support/support.hpp"

namespace cf::test {

TEST(FlowTableSph, Series5VgmSpreadsBeyondTheConeAndStops) {
  const std::string dir = scratch_dir("flow_table_sph_series5_vgm");
  Result r = run_cfsim("run " + source_path("configs/flow_table/sph_series5_vgm.yaml") + " -o " + dir + " -q --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_json(dir + "/summary.json");
  const auto& m = s["metrics"];
  EXPECT_TRUE(m["front_px_stopped"].get<bool>());
  double lo = 1e9, hi = 0, sum = 0;
  for (const char* k : {"front_px_distance_mm", "front_mx_distance_mm", "front_py_distance_mm", "front_my_distance_mm"}) {
    const double v = m[k].get<double>();
    lo = std::min(lo, v), hi = std::max(hi, v), sum += v;
  }
  const double spread_mm = sum / 2 + 5;  // two diameters' mean, plus a spacing (particle centres)
  EXPECT_GT(spread_mm, 100);
  EXPECT_LT(hi - lo, 0.1 * hi) << "the four radii of a round spread";
}

}  // namespace cf::test
