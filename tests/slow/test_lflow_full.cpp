// L-flow test at the dissertation's resolution (dissertation §3.5, §5.4): the full variants of
// configs/lflow/ (2D, dx = 0.1/31 m, 31 x 77 = 2387 mortar particles; the source has 2376), each
// run until the front stops. Hours on two cores: label slow. Results: docs/lflow_results.md. These
// are the dissertation's claims, not yet what the code gives: the one full case run so far (series 5,
// vgm + slip) had not stopped at 14.9 s (452 mm, front at 0.022 m/s), so expect the stop checks to fail.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "support/support.hpp"

namespace cf::test {
namespace {

double full_distance_mm(const std::string& config) {
  const std::string name = config.substr(0, config.find('.'));
  const std::string dir = scratch_dir("lflow_full_" + name);
  Result r = run_cfsim("run " + source_path("configs/lflow/" + config) + " -o " + dir + " -q --threads 2");
  EXPECT_EQ(r.exit_code, 0) << config << "\n" << r.output;
  const auto s = read_json(dir + "/summary.json");
  EXPECT_TRUE(s["metrics"]["front_stopped"].get<bool>()) << config << " did not stop by time.end";
  return s["metrics"]["front_distance_mm"].get<double>();
}

}  // namespace

// Dissertation §5.4 (corrected: the text prints "increase with the decrease of W/C"): the final
// distance grows with W/C for both laws with slip resistance.
TEST(LFlowFull, FinalDistanceGrowsWithWaterCementRatio) {
  for (const char* model : {"vgm_slip", "bingham_slip"}) {
    std::map<int, double> d;
    for (int series : {5, 6, 7}) d[series] = full_distance_mm("series" + std::to_string(series) + "_" + model + ".yaml");
    EXPECT_LT(d[5], d[6]) << model;
    EXPECT_LT(d[6], d[7]) << model;
  }
}

// No-slip walls hold every mortar back more than Murata's slip resistance, free slip less.
TEST(LFlowFull, WallLawOrdersTheDistance) {
  for (int series : {5, 6, 7}) {
    const std::string s = "series" + std::to_string(series) + "_";
    const double no_slip = full_distance_mm(s + "vgm_no_slip.yaml"), slip = full_distance_mm(s + "vgm_slip.yaml"),
                 free_slip = full_distance_mm(s + "vgm_free_slip.yaml");
    EXPECT_LT(no_slip, slip) << series;
    EXPECT_LE(slip, free_slip) << series;
  }
}

}  // namespace cf::test
