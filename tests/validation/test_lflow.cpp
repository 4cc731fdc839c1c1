// L-flow test (dissertation §3.5, §5.4): the quick variants of configs/lflow/ (dx = 1 cm, 10 x 25 mortar
// particles in 2D) against what the dissertation reports that a run this coarse can honestly be held
// to: the orderings, not its (missing) curves. Each case runs until the front probe's stop criterion
// (front speed < 0.015 m/s over 0.5 s, looked at once the gate is up at 2.5 s) ends it.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "support/support.hpp"

namespace cf::test {
namespace {

struct Case {
  double distance_mm = 0, stop_time_s = 0;
  bool stopped = false;
  nlohmann::json metrics;
};

Case run_quick(const std::string& config) {
  const std::string name = config.substr(0, config.find('.'));
  const std::string dir = scratch_dir("lflow_" + name);
  Result r = run_cfsim("run " + source_path("configs/lflow/" + config) + " --variant quick -o " + dir + " -q --threads 1");
  EXPECT_EQ(r.exit_code, 0) << config << "\n" << r.output;
  const auto s = read_json(dir + "/summary.json");
  EXPECT_EQ(s["status"], "completed") << config;
  Case c;
  c.metrics = s["metrics"];
  c.distance_mm = c.metrics["front_distance_mm"].get<double>();
  c.stopped = c.metrics["front_stopped"].get<bool>();
  if (c.stopped) {
    c.stop_time_s = c.metrics["front_stop_time_s"].get<double>();
    // The gate is up at 2.5 s and the criterion needs a whole 0.5 s window after it; the front
    // stopped before the criterion fired.
    EXPECT_GE(s["simulated_time_s"].get<double>(), 3.0 - 1e-9) << config;
    EXPECT_LE(c.stop_time_s, s["simulated_time_s"].get<double>() - 0.25 + 1e-9) << config;
  }
  return c;
}

}  // namespace

// Dissertation §5.4 (corrected: the text prints the reverse): the final distance grows with W/C,
// No.5 < No.6 < No.7. No.5 and
// No.6 stop in the channel. No.7 does not at this size: its front keeps moving at about 0.03 m/s
// until it meets the channel's end wall (700 mm beyond the gate), so what is asserted for it is
// that it runs the channel's length (the criterion then fires at the wall, which is no stop of the
// flow: docs/lflow_results.md).
TEST(LFlowQuick, VgmSlipFrontDistanceGrowsFromNo5ToNo7No5AndNo6Stop) {
  std::map<int, Case> c;
  for (int series : {5, 6, 7}) c[series] = run_quick("series" + std::to_string(series) + "_vgm_slip.yaml");
  for (int series : {5, 6}) {
    EXPECT_TRUE(c[series].stopped) << "series " << series << ": " << c[series].distance_mm << " mm";
    EXPECT_LT(c[series].distance_mm, 600) << "series " << series << " stops well short of the end wall";
  }
  EXPECT_GT(c[7].distance_mm, 650) << "No.7 runs the channel's length";
  EXPECT_LT(c[5].distance_mm, c[6].distance_mm);
  EXPECT_LT(c[6].distance_mm, c[7].distance_mm);
  // The mortar leaves the chamber in every case: the front passes the gate.
  EXPECT_GT(c[5].distance_mm, 20);
}

TEST(LFlowQuick, BinghamSlipFrontDistanceGrowsFromNo5ToNo7AndEveryFlowStops) {
  std::map<int, Case> c;
  for (int series : {5, 6, 7}) {
    c[series] = run_quick("series" + std::to_string(series) + "_bingham_slip.yaml");
    EXPECT_TRUE(c[series].stopped) << "series " << series << ": " << c[series].distance_mm << " mm";
    EXPECT_LT(c[series].distance_mm, 600) << "series " << series << " stops well short of the end wall";
  }
  EXPECT_LT(c[5].distance_mm, c[6].distance_mm);
  EXPECT_LT(c[6].distance_mm, c[7].distance_mm);
}

// The wall law: no-slip walls hold the mortar back well short of Murata's slip resistance, which
// is close to free slip (series 6, the middle mortar).
TEST(LFlowQuick, Series6NoSlipWallsHoldTheMortarBackSlipResistanceIsNearFreeSlip) {
  const Case no_slip = run_quick("series6_vgm_no_slip.yaml");
  const Case slip = run_quick("series6_vgm_slip.yaml");
  const Case free_slip = run_quick("series6_vgm_free_slip.yaml");
  EXPECT_TRUE(no_slip.stopped);
  EXPECT_TRUE(free_slip.stopped);
  EXPECT_LT(no_slip.distance_mm, 0.9 * slip.distance_mm);
  // No.6's slip resistance (tau_sy = 1 Pa, eta_s = 40 Pa.s/m: a few pascals at the flow's speeds)
  // is small beside its failure stress (hundreds of pascals): the distance is that of free slip, to
  // within the jitter of the stop time (the front creeps near the threshold speed at the end).
  EXPECT_NEAR(slip.distance_mm, free_slip.distance_mm, 0.05 * free_slip.distance_mm);
  // Dissertation §5.4: tau_f* falls with flow time and is larger low in the column than high in it.
  const auto& m = slip.metrics;
  EXPECT_LT(m["vgm_means_tau_f_star_last"].get<double>(), m["vgm_means_tau_f_star_first"].get<double>());
  EXPECT_GT(m["vgm_low_tau_f_star_first"].get<double>(), m["vgm_high_tau_f_star_first"].get<double>());
}

}  // namespace cf::test
