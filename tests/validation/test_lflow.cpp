// L-flow test (dissertation §3.5, §5.4): the quick variants of configs/lflow/ (dx = 1 cm, 10 x 25 mortar
// particles in 2D) against what the dissertation reports. These are regression tests of the quick
// size: its distances are not converged in the spacing (docs/lflow_results.md, "Convergence in the
// spacing"), and the vgm flows are fragile (the same, "Why the vgm L-flow is fragile"), so what is
// asserted are the orderings and stops that hold at this size, each far from its threshold. Each
// case runs until the front probe's stop criterion (front speed < 0.015 m/s over 0.5 s, looked at
// once the gate is up at 2.5 s) or the end wall ends it.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>
#include <string>

#include "support/support.hpp"

namespace cf::test {
namespace {

struct Case {
  double distance_mm = 0, stop_time_s = 0;
  bool stopped = false;
  nlohmann::json metrics;
  std::string dir;
};

// A field_means probe's column at the sample nearest t (its CSV: t, moving, fields...).
double csv_at(const std::string& path, const std::string& column, double t) {
  std::istringstream in(read_text(path));
  std::string line;
  std::getline(in, line);
  int col = -1, k = 0;
  for (std::istringstream h(line); std::getline(h, line, ','); ++k)
    if (line == column) col = k;
  EXPECT_GE(col, 0) << column << " not in " << path;
  double best = INFINITY, value = NAN;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string cell;
    double t_row = NAN, v = NAN;
    for (k = 0; std::getline(row, cell, ','); ++k) {
      if (k == 0) t_row = std::stod(cell);
      if (k == col) v = std::stod(cell);
    }
    if (std::abs(t_row - t) < best) best = std::abs(t_row - t), value = v;
  }
  return value;
}

// Each test runs its cases in folders of its own (`test`): tests that share a scene run in parallel.
Case run_quick(const std::string& test, const std::string& config, const std::string& extra = "") {
  const std::string name = config.substr(0, config.find('.'));
  const std::string dir = scratch_dir("lflow_" + test + "_" + name);
  Result r = run_cfsim("run " + source_path("configs/lflow/" + config) + " --variant quick -o " + dir + " -q --threads 1" + extra);
  EXPECT_EQ(r.exit_code, 0) << config << "\n" << r.output;
  const auto s = read_json(dir + "/summary.json");
  EXPECT_EQ(s["status"], "completed") << config;
  Case c;
  c.dir = dir;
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

// Dissertation §5.4 (corrected: the text prints the reverse): the final distance grows with W/C.
// At this size No.5 stops in the channel (about 150 mm) while No.6 and No.7 slide on to the end wall
// (700 mm beyond the gate, at 22 and 16 s): they are run to 10 s, where they are beyond 300 mm and
// still moving. τ_f* (the mean over the moving mortar) falls with flow time (dissertation §5.4,
// Figs. 5.6-5.8): from 1 s to 5 s it falls in all three, by a factor of 2.5 to 3.
TEST(LFlowQuick, VgmSlipFrontDistanceGrowsWithWcNo5StopsAndTauFStarFalls) {
  std::map<int, Case> c;
  c[5] = run_quick("vgm", "series5_vgm_slip.yaml");
  for (int series : {6, 7}) c[series] = run_quick("vgm", "series" + std::to_string(series) + "_vgm_slip.yaml", " --set time.end=10");
  EXPECT_TRUE(c[5].stopped) << c[5].distance_mm << " mm";
  EXPECT_LT(c[5].distance_mm, 250) << "No.5 stops well short of the end wall";
  EXPECT_GT(c[5].distance_mm, 20) << "the mortar leaves the chamber: the front passes the gate";
  for (int series : {6, 7}) {
    EXPECT_FALSE(c[series].stopped) << "series " << series << " still moves at 10 s";
    EXPECT_GT(c[series].distance_mm, 300) << "series " << series;
  }
  EXPECT_LT(c[6].distance_mm, c[7].distance_mm) << "No.6 flows slower than No.7 (ch. 5.4)";
  for (int series : {5, 6, 7}) {
    const std::string means = c[series].dir + "/vgm_means.csv";
    EXPECT_GT(csv_at(means, "tau_f_star", 1.0), 1.5 * csv_at(means, "tau_f_star", 5.0)) << "series " << series;
  }
}

TEST(LFlowQuick, BinghamSlipFrontDistanceGrowsFromNo5ToNo7AndEveryFlowStops) {
  std::map<int, Case> c;
  for (int series : {5, 6, 7}) {
    c[series] = run_quick("bingham", "series" + std::to_string(series) + "_bingham_slip.yaml");
    EXPECT_TRUE(c[series].stopped) << "series " << series << ": " << c[series].distance_mm << " mm";
    EXPECT_LT(c[series].distance_mm, 600) << "series " << series << " stops well short of the end wall";
  }
  EXPECT_LT(c[5].distance_mm, c[6].distance_mm);
  EXPECT_LT(c[6].distance_mm, c[7].distance_mm);
}

// The wall law: no-slip walls hold the mortar back well short of Murata's slip resistance, which
// (Table 5.1 read per velocity, the default) is close to free slip (series 5, which stops in the
// channel; series 6 reaches the end wall with either).
TEST(LFlowQuick, NoSlipWallsHoldTheMortarBackSlipResistanceIsNearFreeSlip) {
  const Case no_slip = run_quick("walls", "series5_vgm_no_slip.yaml");
  const Case slip = run_quick("walls", "series5_vgm_slip.yaml");
  const Case free_slip = run_quick("walls", "series5_vgm_free_slip.yaml");
  EXPECT_TRUE(no_slip.stopped);
  EXPECT_LT(no_slip.distance_mm, 0.5 * slip.distance_mm);
  // Table 5.1's slip resistance read per velocity (No.5: tau_sy = 2 Pa, eta_s = 100 Pa.s/m) is a
  // few pascals at the flow's speeds, beside failure stresses of hundreds: the distance is that of
  // free slip (plugins/boundary/murata_slip/README.md, "Reading Table 5.1").
  EXPECT_NEAR(slip.distance_mm, free_slip.distance_mm, 0.05 * free_slip.distance_mm);
}

}  // namespace cf::test
