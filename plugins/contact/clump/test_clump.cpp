// Unit tests of the `clump` plugin: a rigid-link law that computes no force, and how a scene may
// name it (only under dem.clumps).
#include <gtest/gtest.h>

#include <string>

#include "testing/law_testing.hpp"

namespace {

using namespace cf::plugin_testing;

const char* const kScene =
    "name: c\nmethod: dem\ndimension: 3\ndomain: {min: [-1, -1, -1], max: [1, 1, 1]}\n"
    "materials: {grains: {density: 2000, law: LAW, normal_stiffness: 100, shear_stiffness: 10, friction: 0.1}}\n"
    "regions: [{material: grains, radius: 0.01, points: [[0, 0, 0], [0.02, 0, 0]]}]\n"
    "dem: {clumps: {law: CLUMP, members: [[0, 1]]}}\n"
    "time: {end: 0.1}\n";

std::string scene(const std::string& law, const std::string& clump) {
  std::string s = kScene;
  s.replace(s.find("LAW"), 3, law);
  s.replace(s.find("CLUMP"), 5, clump);
  return s;
}

std::string resolve_error(const std::string& text) {
  cf::Scene s = cf::parse_scene_text(text, "c.yaml");
  cf::PluginLoader loader({CFSIM_PLUGIN_DIR});
  try {
    cf::RunModel model(std::move(s), loader);
  } catch (const cf::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(ClumpPlugin, IsARigidLinkWithoutForceOrParameters) {
  const auto& info = load_plugin(cf::PluginKind::contact, "clump").info;
  EXPECT_EQ(info.contact_role, cf::ContactRole::rigid_link);
  EXPECT_FALSE(info.make_contact);
  EXPECT_TRUE(info.params.empty());
  EXPECT_TRUE(info.fields.empty());
}

TEST(ClumpPlugin, AScenesClumpsMayNameIt) { EXPECT_EQ(resolve_error(scene("linear", "clump")), "(no error)"); }

TEST(ClumpPlugin, IsRefusedAsAContactForceLaw) {
  const std::string msg = resolve_error(scene("clump", "clump"));
  EXPECT_NE(msg.find("c.yaml:5:37: materials.grains.law: 'clump' is a rigid-link law: it links the particles of dem.clumps and computes no contact forces"), std::string::npos)
      << msg;
}

TEST(ClumpPlugin, ClumpsRefuseAForceLaw) {
  const std::string msg = resolve_error(scene("linear", "linear"));
  EXPECT_NE(msg.find("clumps need a rigid-link law (such as clump); 'linear' computes contact forces"), std::string::npos) << msg;
}
