// The spread probe (framework/probes): the mean of diameters through the centre of the particles
// on the table, and the criterion that ends a run when the spreading has stopped. Particles are
// placed by hand, so the diameters are known exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/errors.hpp"
#include "core/particle_store.hpp"
#include "probes/probes.hpp"
#include "plugin/registry.hpp"
#include "scene/run_model.hpp"

namespace cf::test {
namespace {

std::string scene_text(const std::string& probe) {
  return R"(name: spread_probe
method: dem
dimension: 3
domain: {min: [-0.3, -0.3, -0.01], max: [0.3, 0.3, 0.1]}
dem: {}
materials:
  grains: {density: 2000, law: linear, normal_stiffness: 1.0e4, shear_stiffness: 1.0e4, friction: 0.5}
regions:
  - {name: one, material: grains, radius: 1 mm, points: [[0, 0, 0.001]]}
time: {end: 1}
probes:
  - )" + probe + "\n";
}

std::unique_ptr<Probe> make_probe(const std::string& probe) {
  PluginLoader loader({CFSIM_PLUGIN_DIR});
  const RunModel model(parse_scene_text(scene_text(probe), "spread_probe.yaml"), loader);
  auto probes = make_probes(model);
  return std::move(probes.at(0));
}

// A pancake of radius R (centres) on the table around (cx, cy): particles of radius r on the
// eight half-lines at multiples of 45 degrees, every 2 mm out to R; plus one grain far out but
// 12 mm above the table (not on it), one far out at 22.5 degrees (off every diameter's line; with
// gap: 1 it counts on that line) and one that rolled away, 30 mm beyond the edge on the 0-degree line.
struct Pancake {
  double cx = 0.02, cy = -0.01, r = 0.0015;
  void place(ParticleStore& store, double R) const {
    std::vector<std::array<double, 3>> pts;
    pts.push_back({cx, cy, r});
    for (int k = 0; k < 8; ++k)
      for (int m = 1; m <= static_cast<int>(std::lround(R / 0.002)); ++m)
        pts.push_back({cx + 0.002 * m * std::cos(k * M_PI / 4), cy + 0.002 * m * std::sin(k * M_PI / 4), r});
    pts.push_back({cx + 2 * R, cy, 0.012});
    pts.push_back({cx + 2 * R * std::cos(M_PI / 8), cy + 2 * R * std::sin(M_PI / 8), r});
    pts.push_back({cx + R + 0.03, cy, r});
    store.resize(pts.size());
    double* x = store.f64("position");
    double* rad = store.f64("radius");
    for (std::size_t i = 0; i < pts.size(); ++i) {
      for (int a = 0; a < 3; ++a) x[i * 3 + a] = pts[i][a];
      rad[i] = r;
    }
  }
};

ParticleStore dem_store() {
  ParticleStore store;
  store.declare({"position", FieldType::f64, 3, true, true, "dem"});
  store.declare({"radius", FieldType::f64, 1, true, true, "dem"});
  return store;
}

TEST(SpreadProbe, DiametersAreTheEdgeToEdgeExtentThroughTheCentre) {
  for (const std::string centre : {"", ", centre: [0.02, -0.01]"}) {
    auto probe = make_probe("{type: spread" + centre + "}");
    ParticleStore store = dem_store();
    Pancake p;
    p.place(store, 0.05);
    probe->sample(store, store.size(), 0);
    const auto& row = probe->rows().back();
    ASSERT_EQ(row.size(), 3u + 4u);  // t, spread, speed, d0..d3
    // Every diameter: centre to the last grain (50 mm) plus its radius, on both sides: 103 mm; the
    // grain 30 mm beyond the edge is past a gap wider than 10 mm.
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(row[3 + k], 2 * (0.05 + p.r), 1e-12) << "direction " << k << centre;
    EXPECT_NEAR(row[1], 0.103, 1e-12);
  }
}

TEST(SpreadProbe, EightDirectionsSeeTheirOwnLines) {
  // 8 diameters: the ones at 22.5 degrees steps see the line's own grains only near the centre
  // (band 5 mm), except the one through the far grain at 22.5 degrees (100 mm out).
  auto probe = make_probe("{type: spread, directions: 8, centre: [0.02, -0.01], gap: 1}");
  ParticleStore store = dem_store();
  Pancake p;
  p.place(store, 0.05);
  probe->sample(store, store.size(), 0);
  const auto& row = probe->rows().back();
  ASSERT_EQ(row.size(), 3u + 8u);
  EXPECT_NEAR(row[3 + 0], 0.103 + 0.03, 1e-12);  // no gap is too wide: the stray grain counts
  EXPECT_NEAR(row[3 + 2], 0.103, 1e-12);
  // Direction 1 (22.5 deg): the far grain at +100 mm (the gap to it does not count here); on the
  // other side the grains of the
  // 0- and 45-degree lines within 5 mm of the line: those at s sin(22.5 deg) <= 5 mm, s <= 13 mm
  // (the 12 mm ones).
  EXPECT_NEAR(row[3 + 1], (0.1 + p.r) + (0.012 * std::cos(M_PI / 8) + p.r), 1e-12);
}

// The radius grows at 0.1 m/s from t = 0.2 s to t = 1.2 s, then stays: with hold 0.5 s and
// stop_speed 5 mm/s (2.5 mm over the window) the spreading counts as stopped from where the radius
// is within 2.5 mm of its end, 0.025 s before 1.2 s (the grains sit on a 2 mm grid, so a little
// earlier still), and the run ends 0.5 s later. Before the growth (t < 0.2 s) nothing moves, which
// is no stop.
TEST(SpreadProbe, EndsTheRunWhenTheSpreadingHasStopped) {
  auto probe = make_probe("{type: spread, centre: [0.02, -0.01]}");
  ParticleStore store = dem_store();
  Pancake p;
  double ended = -1;
  for (int k = 0; k <= 300 && ended < 0; ++k) {
    const double t = 0.01 * k;
    const double R = 0.02 + 0.1 * std::clamp(t - 0.2, 0.0, 1.0);
    p.place(store, std::round(R / 0.002) * 0.002);
    probe->sample(store, store.size(), t);
    if (!probe->stop_reason().empty()) ended = t;
  }
  EXPECT_NEAR(ended, 1.7 - 0.03, 0.011);
  nlohmann::json metrics = nlohmann::json::object(), errors = nlohmann::json::array();
  probe->finish(metrics, errors);
  EXPECT_EQ(metrics["spread_stopped"], true);
  EXPECT_NEAR(metrics["spread_stop_time_s"].get<double>(), 1.2 - 0.03, 0.011);
  EXPECT_NEAR(metrics["spread_mm"].get<double>(), 2 * (120 + 1.5), 1e-9);
}

TEST(SpreadProbe, AStillPileNeverStopsAndEndRunFalseKeepsGoing) {
  auto still = make_probe("{type: spread}");
  auto growing = make_probe("{type: spread, end_run: false, after: 0.3}");
  ParticleStore store = dem_store();
  Pancake p;
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.01 * k;
    p.place(store, 0.04);
    still->sample(store, store.size(), t);
    p.place(store, std::round((0.02 + 0.1 * std::min(t, 0.5)) / 0.002) * 0.002);
    growing->sample(store, store.size(), t);
    EXPECT_TRUE(still->stop_reason().empty()) << t;
    EXPECT_TRUE(growing->stop_reason().empty()) << t;
  }
  nlohmann::json metrics = nlohmann::json::object(), errors = nlohmann::json::array();
  still->finish(metrics, errors);
  EXPECT_EQ(metrics["spread_stopped"], false);
  EXPECT_TRUE(metrics["spread_stop_time_s"].is_null());
  nlohmann::json m2 = nlohmann::json::object();
  growing->finish(m2, errors);
  EXPECT_EQ(m2["spread_stopped"], true);  // measured, though it does not end the run
  EXPECT_NEAR(m2["spread_stop_time_s"].get<double>(), 0.5 - 0.03, 0.011);
}

TEST(SpreadProbe, BadParametersAreInputErrors) {
  for (const std::string bad : {"{type: spread, layer: 0}", "{type: spread, directions: 2.5}", "{type: spread, hold: -1}",
                                "{type: spread, centre: [0.1]}", "{type: spread, up: w}", "{type: spread, diameter: 3}"}) {
    EXPECT_THROW(make_probe(bad), InputError) << bad;
  }
}

}  // namespace
}  // namespace cf::test
