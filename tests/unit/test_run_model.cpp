// The scene description is immutable once resolved: the run model holds it const, and methods and
// probes are built from a const run model, so no framework code can write into it (the type
// system shows it; the run below shows the description unchanged by a set-up that seeds clumps).
#include <gtest/gtest.h>

#include <type_traits>
#include <utility>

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

TEST(RunModel, TheStandingTimeSetUpSeedsItsClumpsWithoutTouchingTheDescription) {
  PluginLoader loader({CFSIM_PLUGIN_DIR});
  const RunModel model(parse_scene_file(source_path("configs/verification/dem_standing_time.yaml"), {"run.deterministic=true"}),
                       loader);
  const Scene& scene = model.scene();
  const std::size_t clumps_given = scene.dem.clumps.size(), values = scene.values.size();
  YAML::Emitter before;
  before << YAML::Load(scene.text);
  auto method = find_method(scene.method).make(model);
  ParticleStore store;
  method->setup(store);
  ASSERT_GT(method->metrics().at("standing_time.clumps_made"), 0) << "the set-up seeded clumps";
  EXPECT_EQ(scene.dem.clumps.size(), clumps_given);
  EXPECT_EQ(scene.values.size(), values);
  YAML::Emitter after;
  after << YAML::Load(scene.text);
  EXPECT_EQ(std::string(before.c_str()), std::string(after.c_str()));
  // The resolved values (the plugins' parameters, the standing-time stiffnesses) are the model's.
  EXPECT_GT(model.values().size(), values);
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
