// The scene description is immutable once resolved: the run model holds it const, and methods and
// probes are built from a const run model, so no framework code can write into it (the type
// system shows it; the run below shows the description unchanged by a set-up that seeds clumps).
#include <gtest/gtest.h>

#include <type_traits>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include "core/particle_store.hpp"
#include "methods/dem/dem.hpp"
#include "methods/registry.hpp"
#include "methods/sph/sph.hpp"
#include "plugin/registry.hpp"
#include "probes/probes.hpp"
#include "scene/run_model.hpp"
#include "support/support.hpp"

namespace cf::test {
namespace {

static_assert(std::is_same_v<decltype(std::declval<const RunModel&>().scene()), const Scene&>,
              "the run model hands out the description as const only");
static_assert(std::is_same_v<decltype(&make_sph), std::unique_ptr<Method> (*)(const RunModel&)>);
static_assert(std::is_same_v<decltype(&make_dem), std::unique_ptr<Method> (*)(const RunModel&)>);
static_assert(std::is_same_v<decltype(MethodEntry::make), std::unique_ptr<Method> (*)(const RunModel&)>);
static_assert(std::is_same_v<decltype(&make_probes), std::vector<std::unique_ptr<Probe>> (*)(const RunModel&)>);

}  // namespace

// What of a scene could still change behind const: the YAML trees it keeps (plugin parameters,
// probe specs; YAML::Node is a handle, const only on the surface) and the clumps it lists.
std::string description_dump(const Scene& s) {
  YAML::Emitter out;
  out << YAML::BeginSeq;
  for (const PluginUse* use : s.plugin_uses()) out << use->params;
  for (const auto& p : s.probes) out << p.node;
  out << YAML::EndSeq;
  std::vector<std::int64_t> ids;
  for (const auto& c : s.dem.clumps) ids.insert(ids.end(), c.members.begin(), c.members.end());
  return fmt::format("{} clumps {} [{}] values {}", out.c_str(), s.dem.clumps.size(), fmt::join(ids, " "), s.values.size());
}

TEST(RunModel, ARunSeedingClumpsLeavesTheDescriptionAsItWas) {
  // The standing-time set-up seeds clumps (it wrote them into the scene before the run model).
  PluginLoader loader({CFSIM_PLUGIN_DIR});
  const RunModel model(parse_scene_file(source_path("configs/verification/dem_standing_time.yaml"), {"run.deterministic=true"}),
                       loader);
  const Scene& scene = model.scene();
  const std::string before = description_dump(scene);
  auto method = find_method(scene.method).make(model);
  auto probes = make_probes(model);
  ParticleStore store;
  method->setup(store);
  ASSERT_GT(method->metrics().at("standing_time.clumps_made"), 0) << "the set-up seeded clumps";
  for (int step = 0; step < 20; ++step) {
    method->begin_step(store);
    method->advance(store);
    for (auto& p : probes) p->sample(store, method->material_particle_count(), method->clock().time);
  }
  EXPECT_EQ(description_dump(scene), before);
  // The resolved values (the plugins' parameters, the standing-time stiffnesses) are the model's.
  EXPECT_GT(model.values().size(), scene.values.size());
}

TEST(RunModel, AWallWhoseLawIsItsTractionIsFreeSlipInTheModelNotInTheDescription) {
  PluginLoader loader({CFSIM_PLUGIN_DIR});
  const RunModel model(parse_scene_file(source_path("configs/verification/slip_channel.yaml")), loader);
  std::size_t murata = 0;
  for (std::size_t b = 0; b < model.scene().boundaries.size(); ++b) {
    if (!model.boundary_law(b) || !model.boundary_law(b)->info().replaces_wall_viscosity) continue;
    ++murata;
    EXPECT_TRUE(model.scene().boundaries[b].no_slip) << "the description keeps what the file says (the default)";
    EXPECT_FALSE(model.no_slip(b));
  }
  EXPECT_GT(murata, 0u);
}

}  // namespace cf::test
