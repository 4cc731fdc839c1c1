// A probe ends a run: the front probe's stop criterion (the L-flow's "flow regarded as stopped when
// the front speed < 0.015 m/s", dissertation §5.4), its lines on stdout, and the field_means box, through
// the cfsim program.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "core/particle_store.hpp"
#include "plugin/registry.hpp"
#include "probes/probes.hpp"
#include "scene/run_model.hpp"
#include "support/support.hpp"

namespace cf::test {
namespace {

// A rigid block translating at 0.01 m/s with nothing acting on it (no gravity, no walls): its front,
// the farthest particle at x0 = 0.095 m at t = 0, is x0 + 0.01 t exactly, so the front speed over
// any window is 0.01 m/s.
const char* kBlock = R"(name: front_stop_block
method: sph
dimension: 2
domain: {min: [-0.1, -0.1], max: [0.4, 0.2]}
sph: {spacing: 0.01, sound_speed: 10}
materials:
  water: {law: newtonian, density: 1000, viscosity: 1}
regions:
  - {name: block, material: water, box: {min: [0, 0], max: [0.1, 0.05]}, offset: [0.5, 0.5], velocity: [0.01, 0]}
time: {end: 0.2}
output: {vtk: false, probe_interval: 0.005}
probes:
  - {type: front, name: front, axis: x, origin: 0.05, stop_speed: STOP, stop_window: 0.02, stop_after: 0.05, print_interval: 0.05}
  - {type: field_means, name: left, fields: [density], min_speed: 0, max: [0.05, 1]}
  - {type: field_means, name: right, fields: [density], min_speed: 0, min: [0.05, -1]}
)";

std::string with_stop(const std::string& stop) {
  std::string s = kBlock;
  return s.replace(s.find("STOP"), 4, stop);
}

}  // namespace

TEST(FrontStop, EndsTheRunAtTheFirstSampleAWholeWindowAfterStopAfterWithTheSpeedBelowTheThreshold) {
  const std::string dir = scratch_dir("front_stop_block");
  write_text(dir + "/stops.yaml", with_stop("0.015"));
  Result r = run_cfsim("run " + dir + "/stops.yaml -o " + dir + "/stops --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_json(dir + "/stops/summary.json");
  EXPECT_EQ(s["status"], "completed");
  EXPECT_EQ(s["ended_by"].get<std::string>().rfind("front: ", 0), 0u) << s["ended_by"];
  const auto& m = s["metrics"];
  ASSERT_TRUE(m["front_stopped"].get<bool>());
  // The criterion is looked at from stop_after + stop_window = 0.07 s on; samples every 0.005 s.
  const double t_end = s["simulated_time_s"].get<double>();
  EXPECT_GE(t_end, 0.07 - 1e-12);
  EXPECT_LT(t_end, 0.075 + 1e-3);
  // The block was never faster than the threshold: it counts as stopped from the first whole
  // window on, dated at that window's centre (0.01 s, to the sampling), not at the run's end.
  EXPECT_NEAR(m["front_stop_time_s"].get<double>(), 0.01, 0.0055);
  // Front = 0.095 + 0.01 t - origin (0.05), in mm; its speed over the window 0.01 m/s.
  EXPECT_NEAR(m["front_distance_mm"].get<double>(), 45 + 10 * t_end, 1e-6);
  EXPECT_NEAR(m["front_final_speed_m_per_s"].get<double>(), 0.01, 1e-9);
  // stdout: a line per print_interval, then where the front stopped.
  EXPECT_NE(r.output.find("t = 0.00 s  front = 45.0 mm  speed = -"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("t = 0.05 s  front = 45.5 mm  speed = 0.010 m/s"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("front stopped at 45.7 mm"), std::string::npos) << r.output;

  // Slower threshold than the block: it never stops; the run goes to time.end, no stop time.
  write_text(dir + "/runs.yaml", with_stop("0.005"));
  r = run_cfsim("run " + dir + "/runs.yaml -o " + dir + "/runs --threads 1 -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s2 = read_json(dir + "/runs/summary.json");
  EXPECT_EQ(s2["ended_by"], "time.end");
  EXPECT_FALSE(s2["metrics"]["front_stopped"].get<bool>());
  EXPECT_FALSE(s2["metrics"].contains("front_stop_time_s"));
  EXPECT_NEAR(s2["metrics"]["front_distance_mm"].get<double>(), 45 + 10 * 0.2, 1e-6);
  EXPECT_EQ(r.output.find("t = 0.05 s"), std::string::npos) << "-q prints no probe lines";

  // The field_means box: 5 of the block's 10 columns lie left of x = 0.05 for the whole run.
  const std::string left = read_text(dir + "/runs/left.csv"), right = read_text(dir + "/runs/right.csv");
  EXPECT_EQ(left.substr(0, left.find('\n')), "t,moving,density");
  EXPECT_NE(left.find("\n0.2,25,"), std::string::npos) << left.substr(left.size() > 200 ? left.size() - 200 : 0);
  EXPECT_NE(right.find("\n0.2,25,"), std::string::npos) << right.substr(right.size() > 200 ? right.size() - 200 : 0);
}

// The front decelerates uniformly, v(t) = 0.1 (1 - t/2) m/s, and rests from t = 2 s: its speed falls
// below 0.015 m/s at t = 1.7 s. The criterion (window 0.5 s, looked at from 2.5 s) fires at 3.0 s;
// the stop time is when the speed fell below the threshold. A window's mean speed of a linear v is
// v at its centre, so the date is exact to the sampling (0.01 s).
TEST(FrontStop, TheStopTimeIsWhenTheFrontSpeedFellBelowTheThresholdNotWhenTheCriterionFired) {
  PluginLoader loader({CFSIM_PLUGIN_DIR});
  std::string text = with_stop("0.015");
  text.replace(text.find("stop_window: 0.02, stop_after: 0.05"), 35, "stop_window: 0.5, stop_after: 2.5");
  const RunModel model(parse_scene_text(text, "front_stop.yaml"), loader);
  auto probes = make_probes(model);
  Probe& front = *probes.at(0);
  ParticleStore store;
  store.declare({"position", FieldType::f64, 2, true, true, "sph"});
  store.resize(1);
  double fired = -1;
  for (int k = 0; k <= 500 && fired < 0; ++k) {
    const double t = 0.01 * k, tm = std::min(t, 2.0);
    store.f64("position")[0] = 0.05 + 0.1 * (tm - tm * tm / 4);
    front.sample(store, 1, t);
    if (!front.stop_reason().empty()) fired = t;
  }
  EXPECT_NEAR(fired, 3.0, 1e-9);
  nlohmann::json metrics = nlohmann::json::object(), errors = nlohmann::json::array();
  front.finish(metrics, errors);
  EXPECT_EQ(metrics["front_stopped"], true);
  EXPECT_NEAR(metrics["front_stop_time_s"].get<double>(), 1.7, 0.011);
  EXPECT_NEAR(metrics["front_distance_mm"].get<double>(), 100.0, 1e-9);
}

TEST(FrontStop, BadCriterionValuesAreInputErrors) {
  const std::string dir = scratch_dir("front_stop_errors");
  write_text(dir + "/neg.yaml", with_stop("-1"));
  Result r = run_cfsim("validate " + dir + "/neg.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("stop_speed must be >= 0 m/s"), std::string::npos) << r.output;
  std::string box = with_stop("0.015");
  box.replace(box.find("max: [0.05, 1]"), 14, "max: [0.05]");
  write_text(dir + "/box.yaml", box);
  r = run_cfsim("validate " + dir + "/box.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("'max' needs 2 coordinates, got 1"), std::string::npos) << r.output;
}

}  // namespace cf::test

namespace cf::test {

// Probe values take units like every other value of a scene; a wrong one is a located error.
TEST(FrontStop, ProbeValuesTakeUnitsAndAWrongUnitIsALocatedError) {
  const std::string dir = scratch_dir("front_stop_units");
  std::string text = with_stop("\"15 mm/s\"");
  text.replace(text.find("stop_window: 0.02"), 17, "stop_window: \"20 ms\"");
  text.replace(text.find("max: [0.05, 1]"), 14, "max: [\"50 mm\", 1 m]");  // a list of quantities
  write_text(dir + "/units.yaml", text);
  Result r = run_cfsim("run " + dir + "/units.yaml -o " + dir + "/units --threads 1 -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  write_text(dir + "/plain.yaml", with_stop("0.015"));
  r = run_cfsim("run " + dir + "/plain.yaml -o " + dir + "/plain --threads 1 -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto with_units = read_json(dir + "/units/summary.json"), plain = read_json(dir + "/plain/summary.json");
  EXPECT_EQ(with_units["metrics"]["front_stop_time_s"], plain["metrics"]["front_stop_time_s"]);
  EXPECT_EQ(with_units["metrics"]["front_distance_mm"], plain["metrics"]["front_distance_mm"]);
  EXPECT_EQ(read_text(dir + "/units/left.csv"), read_text(dir + "/plain/left.csv"));

  text = with_stop("0.015");
  text.replace(text.find("stop_window: 0.02"), 17, "stop_window: \"0.5 m\"");
  write_text(dir + "/wrong.yaml", text);
  r = run_cfsim("validate " + dir + "/wrong.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  // The line and column of the value, the key path, what was expected.
  EXPECT_NE(r.output.find("cfsim: " + dir + "/wrong.yaml:13:87: probes.0.stop_window: '0.5 m' has dimension m, expected s"),
            std::string::npos)
      << r.output;
}

}  // namespace cf::test
