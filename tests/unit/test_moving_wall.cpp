// Moving boundary particles follow their velocity program exactly (a gate lifted at 0.1 m/s), a
// repulsive wall keeps the fluid on its side, and a wall without adhesion lets the fluid part from
// it (a lid lifted off a layer).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>

#include "core/particle_store.hpp"
#include "methods/sph/sph.hpp"
#include "plugin/registry.hpp"
#include "scene/run_model.hpp"

namespace {

const char* kScene = R"(
name: gate
method: sph
dimension: 2
domain: {min: [-0.1, -0.1], max: [0.5, 0.6]}
gravity: [0, -9.81]
sph: {spacing: 0.01, sound_speed: 15}
materials:
  water: {law: newtonian, density: 1000, viscosity: 0}
boundaries:
  tank: {law: repulsive}
  gate: {motion: [{until: 0.05, velocity: [0, 0.1]}, {until: 0.08, velocity: [0.05, -0.02]}]}
regions:
  - {name: column, material: water, box: {min: [0.01, 0.01], max: [0.1, 0.2]}}
  - {name: tank, boundary: tank, walls: {min: [0, 0], max: [0.4, 0.4], sides: [x-, x+, y-]}}
  - {name: gate, boundary: gate, box: {min: [0.12, 0.01], max: [0.14, 0.3]}}
time: {end: 0.1}
)";

struct GateRun {
  cf::PluginLoader loader{{CFSIM_PLUGIN_DIR}};
  cf::RunModel model{cf::parse_scene_text(kScene, "gate.yaml"), loader};
  std::unique_ptr<cf::Method> method;
  cf::ParticleStore store;
  GateRun() {
    method = cf::make_sph(model);
    method->setup(store);
  }
  std::map<std::int64_t, std::array<double, 2>> positions(std::int32_t group) const {
    std::map<std::int64_t, std::array<double, 2>> out;
    const double* x = store.f64("position");
    const std::int32_t* g = store.i32("group");
    for (std::size_t i = 0; i < store.size(); ++i)
      if (g[i] == group) out[store.ids()[i]] = {x[2 * i], x[2 * i + 1]};
    return out;
  }
};

TEST(MovingWall, GateFollowsItsVelocityProgram) {
  GateRun r;
  const std::int32_t gate = 2;  // groups: material 0, then boundaries tank (1) and gate (2)
  auto start = r.positions(gate);
  ASSERT_FALSE(start.empty());
  while (r.method->clock().time < r.model.scene().time.end) {
    r.method->begin_step(r.store);
    r.method->advance(r.store);
  }
  const double t = r.method->clock().time;
  ASSERT_NEAR(t, 0.1, 1e-12);
  // 0.05 s up at 0.1 m/s, 0.03 s at (0.05, -0.02) m/s, then at rest.
  const double dx = 0.03 * 0.05, dy = 0.05 * 0.1 - 0.03 * 0.02;
  auto end = r.positions(gate);
  for (const auto& [id, p] : start) {
    EXPECT_NEAR(end[id][0] - p[0], dx, 1e-12) << "id " << id;
    EXPECT_NEAR(end[id][1] - p[1], dy, 1e-12) << "id " << id;
  }
  const double* v = r.store.f64("velocity");
  const std::int32_t* g = r.store.i32("group");
  for (std::size_t i = 0; i < r.store.size(); ++i)
    if (g[i] == gate) {
      EXPECT_EQ(v[2 * i + 1], 0.0) << "at rest after the program";
    }
}

TEST(MovingWall, RepulsiveWallKeepsTheFluidInside) {
  GateRun r;
  while (r.method->clock().time < r.model.scene().time.end) {
    r.method->begin_step(r.store);
    r.method->advance(r.store);
  }
  const double* x = r.store.f64("position");
  for (std::size_t i = 0; i < r.method->material_particle_count(); ++i) {
    EXPECT_GT(x[2 * i], 0.0) << "fluid particle behind the left wall";
    EXPECT_GT(x[2 * i + 1], 0.0) << "fluid particle below the floor";
  }
}

// A 5 cm layer of water under a lid that touches it; the lid rises 2 cm in 0.04 s, far faster than
// the layer could follow by gravity. With adhesion (the default) the parting lid leaves the layer's top
// in tension and the WCSPH pressure pulls water up after it; with `adhesion: false` the lid only
// pushes, and the layer's top stays where it was.
// Returns how far the layer's highest particle rose.
double top_rise(bool adhesion) {
  std::string text = R"(
name: lid
method: sph
dimension: 2
domain: {min: [-0.05, -0.05], max: [0.15, 0.2]}
gravity: [0, -9.81]
sph: {spacing: 0.005, sound_speed: 15}
materials:
  water: {law: newtonian, density: 1000, viscosity: 1.0e-3}
boundaries:
  tank: {viscous: free_slip}
  lid: {viscous: free_slip, adhesion: ADHESION, motion: [{until: 0.04, velocity: [0, 0.5]}]}
regions:
  - {name: layer, material: water, box: {min: [0.005, 0.005], max: [0.095, 0.05]}, pressure: hydrostatic}
  - {name: tank, boundary: tank, walls: {min: [0, 0], max: [0.1, 0.15], sides: [x-, x+, y-]}}
  - {name: lid, boundary: lid, box: {min: [0.005, 0.055], max: [0.095, 0.065]}}
time: {end: 0.04}
)";
  text.replace(text.find("ADHESION"), 8, adhesion ? "true" : "false");
  cf::Scene scene = cf::parse_scene_text(text, "lid.yaml");
  cf::PluginLoader loader{{CFSIM_PLUGIN_DIR}};
  const cf::RunModel model(scene, loader);
  auto method = cf::make_sph(model);
  cf::ParticleStore store;
  method->setup(store);
  auto top = [&] {
    const double* x = store.f64("position");
    double y = -1;
    for (std::size_t i = 0; i < method->material_particle_count(); ++i) y = std::max(y, x[2 * i + 1]);
    return y;
  };
  const double start = top();
  while (method->clock().time < scene.time.end - 1e-12) {
    method->begin_step(store);
    method->advance(store);
  }
  return top() - start;
}

TEST(MovingWall, WithoutAdhesionTheFluidPartsFromALiftedLid) {
  const double dx = 0.005;
  const double free = top_rise(false), stuck = top_rise(true);
  // Measured: 0.11 dx without adhesion (the top relaxes as the lid's particles leave its kernel; under a
  // lid at rest it moves 0.002 dx), 4.3 dx with it.
  EXPECT_LT(free, 0.25 * dx) << "the layer's top rose after a lid that cannot pull";
  EXPECT_GT(stuck, 1.0 * dx) << "with adhesion the lid should drag the top layer up (the case adhesion: false exists for)";
}

}  // namespace
