// Scene variants: `variants: {NAME: {KEY.PATH: value}}` selected with --variant NAME apply like
// --set, before it; the resolved scene carries no variants block; errors point at the variant
// entry or name the variants there are.
#include <string>

#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "scene/scene.hpp"
#include "support/support.hpp"

namespace {

using cf::test::scratch_dir;
using cf::test::write_text;

const char* const kScene =
    "name: tiny\n"                                                              // 1
    "method: sph\n"                                                             // 2
    "dimension: 2\n"                                                            // 3
    "domain: {min: [-0.1, -0.1], max: [0.6, 0.5]}\n"                            // 4
    "gravity: [0, -9.81]\n"                                                     // 5
    "sph: {spacing: 0.02, sound_speed: 20}\n"                                   // 6
    "materials:\n"                                                              // 7
    "  water: {law: newtonian, density: 1000, viscosity: 0}\n"                  // 8
    "regions:\n"                                                                // 9
    "  - {name: column, material: water, box: {min: [0, 0], max: [0.2, 0.2]}}\n"  // 10
    "time: {end: 0.5}\n"                                                        // 11
    "variants:\n"                                                               // 12
    "  quick:\n"                                                                // 13
    "    sph.spacing: 0.04\n"                                                   // 14
    "    time.end: 0.1\n"                                                       // 15
    "    regions.0.box.max: [0.1, 0.1]\n"                                       // 16
    "  typo:\n"                                                                 // 17
    "    sph.spacng: 0.04\n";                                                   // 18

std::string scene_file(const std::string& name, const std::string& text = kScene) {
  const std::string file = scratch_dir("variants_" + name) + "/scene.yaml";
  write_text(file, text);
  return file;
}

const cf::ResolvedValue* value_of(const cf::Scene& s, const std::string& key) {
  for (const auto& v : s.values)
    if (v.path == key) return &v;
  return nullptr;
}

TEST(SceneVariants, NoVariantKeepsTheFileValues) {
  cf::Scene s = cf::parse_scene_file(scene_file("none"));
  EXPECT_DOUBLE_EQ(s.sph.spacing, 0.02);
  EXPECT_DOUBLE_EQ(s.time.end, 0.5);
  EXPECT_EQ(s.variant, "");
  EXPECT_EQ(s.text.find("variants"), std::string::npos) << s.text;
}

TEST(SceneVariants, VariantAppliesItsValuesWithTheirSource) {
  const std::string file = scene_file("quick");
  cf::Scene s = cf::parse_scene_file(file, {}, "quick");
  EXPECT_EQ(s.variant, "quick");
  EXPECT_DOUBLE_EQ(s.sph.spacing, 0.04);
  EXPECT_DOUBLE_EQ(s.time.end, 0.1);
  const auto* x = value_of(s, "regions.0.box.max.0");
  ASSERT_NE(x, nullptr);
  EXPECT_DOUBLE_EQ(x->value, 0.1);
  // --explain names where each value came from: the variant's line in the file.
  EXPECT_EQ(value_of(s, "sph.spacing")->source, file + ":14:18");
  EXPECT_EQ(value_of(s, "sph.sound_speed")->source, file + ":6:35");
  // The resolved scene is the variant itself: it reparses to the same values without --variant.
  EXPECT_EQ(s.text.find("variants"), std::string::npos) << s.text;
  cf::Scene again = cf::parse_scene_text(s.text, file);
  EXPECT_DOUBLE_EQ(again.sph.spacing, 0.04);
  EXPECT_DOUBLE_EQ(again.time.end, 0.1);
}

TEST(SceneVariants, SetOverridesTheVariant) {
  cf::Scene s = cf::parse_scene_file(scene_file("set"), {"time.end=0.2"}, "quick");
  EXPECT_DOUBLE_EQ(s.time.end, 0.2);
  EXPECT_DOUBLE_EQ(s.sph.spacing, 0.04);
}

std::string error_of(const std::string& file, const std::string& variant) {
  try {
    cf::parse_scene_file(file, {}, variant);
  } catch (const cf::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneVariants, UnknownVariantListsTheVariants) {
  const std::string file = scene_file("unknown");
  EXPECT_EQ(error_of(file, "quik"), "--variant: quik: " + file + " has no variant 'quik'; its variants: quick, typo");
}

TEST(SceneVariants, BadKeyInAVariantPointsAtTheVariantEntry) {
  const std::string file = scene_file("typo");
  const std::string err = error_of(file, "typo");
  EXPECT_EQ(err.rfind(file + ":18:5: sph.spacng: unknown key 'spacng' (did you mean 'spacing'?)", 0), 0u) << err;
}

TEST(SceneVariants, VariantOfASceneWithoutVariants) {
  std::string text = kScene;
  text.erase(text.find("variants:"));
  const std::string file = scene_file("without", text);
  EXPECT_EQ(error_of(file, "quick"), "--variant: quick: " + file + " defines no variants");
}

TEST(SceneVariants, AVariantMustBeAMapping) {
  std::string text = kScene;
  text.erase(text.find("variants:"));
  text += "variants:\n  quick: [sph.spacing, 0.04]\n";
  const std::string file = scene_file("not_map", text);
  EXPECT_EQ(error_of(file, ""), file + ":13:10: variants.quick: a variant is a mapping of KEY.PATH: value (e.g. sph.spacing: 0.01)");
}

// Through the program: the run records its variant, and the scene.yaml it writes (what a resume
// reads) is the variant's resolved scene.
TEST(SceneVariants, RunRecordsTheVariant) {
  const std::string file = scene_file("run");
  const std::string out = scratch_dir("variants_run_out");
  auto r = cf::test::run_cfsim("run -q --variant quick -o " + out + " " + file);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto summary = cf::test::read_json(out + "/summary.json");
  EXPECT_EQ(summary["variant"], "quick");
  EXPECT_EQ(cf::test::read_json(out + "/run.json")["variant"], "quick");
  cf::Scene written = cf::parse_scene_file(out + "/scene.yaml");
  EXPECT_DOUBLE_EQ(written.sph.spacing, 0.04);
  EXPECT_DOUBLE_EQ(written.time.end, 0.1);
}

}  // namespace
