// Bad scenes and the exact messages they get: file:line:col, the key path, what was expected and
// the valid range ("did you mean" for near misses). Each case edits one spot of a small valid
// scene; the last cases go through the cfsim program for its exit codes.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "plugin/registry.hpp"
#include "probes/probes.hpp"
#include "scene/run_model.hpp"
#include "support/support.hpp"

namespace {

namespace fs = std::filesystem;
using cf::test::run_shell;
using cf::test::scratch_dir;
using cf::test::write_text;

// Line numbers matter: the expected messages below name them.
const char* const kBase =
    "name: tiny\n"                                                                                       // 1
    "method: sph\n"                                                                                      // 2
    "dimension: 2\n"                                                                                     // 3
    "domain: {min: [-0.1, -0.1], max: [0.6, 0.5]}\n"                                                     // 4
    "gravity: [0, -9.81]\n"                                                                              // 5
    "sph:\n"                                                                                             // 6
    "  spacing: 0.02\n"                                                                                  // 7
    "  sound_speed: 20\n"                                                                                // 8
    "materials:\n"                                                                                       // 9
    "  water: {law: newtonian, density: 1000, viscosity: 0}\n"                                           // 10
    "boundaries:\n"                                                                                      // 11
    "  tank: {}\n"                                                                                       // 12
    "regions:\n"                                                                                         // 13
    "  - {name: column, material: water, box: {min: [0.02, 0.02], max: [0.2, 0.2]}}\n"                   // 14
    "  - {name: tank, boundary: tank, walls: {min: [0, 0], max: [0.5, 0.4], sides: [x-, x+, y-]}}\n"     // 15
    "time: {end: 0.01}\n";                                                                               // 16

struct BadScene {
  const char* name;
  const char* find;     // text of kBase to replace ("" : none)
  const char* replace;  // its replacement
  std::vector<std::string> overrides;
  // The whole message. {file}: the scene file; {plugins}: the plugin folder; {constitutive}: the
  // constitutive plugins found there, as the loader lists them.
  const char* expected;
};

void PrintTo(const BadScene& c, std::ostream* os) { *os << c.name; }

std::string substitute(std::string text, const std::string& key, const std::string& value) {
  for (auto at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size()))
    text.replace(at, key.size(), value);
  return text;
}

std::string constitutive_plugins() {
  cf::PluginLoader loader({CFSIM_PLUGIN_DIR});
  auto names = loader.available(cf::PluginKind::constitutive);
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// Parses, resolves the plugins and makes the probes as `cfsim validate` does; returns the error
// message ("" if none).
std::string error_of(const std::string& file, const cf::Overrides& overrides) {
  try {
    cf::Scene scene = cf::parse_scene_file(file, overrides);
    cf::PluginLoader loader({CFSIM_PLUGIN_DIR});
    const cf::RunModel model(scene, loader);
    cf::make_probes(model);
  } catch (const cf::InputError& e) {
    return e.what();
  }
  return "";
}

const std::vector<BadScene>& bad_scenes() {
  static const std::vector<BadScene> table = {
      {"yaml_syntax", "viscosity: 0}", "viscosity: 0", {},
       "{file}:11:11: YAML syntax error: end of map flow not found (a '{' before this point is never closed with '}')"},
      {"unknown_top_key", "gravity:", "gravty:", {},
       "{file}:5:1: gravty: unknown key 'gravty' (did you mean 'gravity'?); valid keys: name, description, method, "
       "dimension, domain, gravity, plugin_paths, sph, dem, materials, boundaries, regions, time, output, probes, run, variants, settle"},
      {"unknown_deep_key", "box: {min:", "box: {mn:", {},
       "{file}:14:43: regions.0.box.mn: unknown key 'mn' (did you mean 'min'?); valid keys: min, max"},
      {"unknown_sph_key", "  sound_speed: 20\n", "  sound_speed: 20\n  cfll: 0.3\n", {},
       "{file}:9:3: sph.cfll: unknown key 'cfll' (did you mean 'cfl'?); valid keys: spacing, smoothing_ratio, "
       "sound_speed, artificial_viscosity, density_diffusion, cfl, max_density_error, skin, viscosity, implicit, pressure, "
       "implicit_pressure"},
      {"implicit_pressure_without_density_diffusion", "  sound_speed: 20\n",
       "  sound_speed: 20\n  pressure: implicit\n  density_diffusion: 0.1\n", {},
       "{file}:10:22: sph.density_diffusion: 'density_diffusion' is not available with 'pressure: implicit'"},
      {"implicit_pressure_settings_need_it", "  sound_speed: 20\n", "  sound_speed: 20\n  implicit_pressure: {tolerance: 1e-8}\n", {},
       "{file}:9:22: sph.implicit_pressure: the implicit pressure solver's settings need 'pressure: implicit'"},
      {"duplicate_key", "  sound_speed: 20\n", "  sound_speed: 20\n  spacing: 0.01\n", {},
       "{file}:9:3: sph.spacing: key 'spacing' given twice (first at line 7)"},
      {"missing_required_key", "  sound_speed: 20\n", "", {},
       "{file}:7:3: sph.sound_speed: missing key (a number or a quantity in m/s, > 0)"},
      {"list_for_number", "spacing: 0.02", "spacing: [0.02]", {},
       "{file}:7:12: sph.spacing: expected a number or a quantity in m, > 0; got a list"},
      {"negative_spacing", "spacing: 0.02", "spacing: -0.02", {},
       "{file}:7:12: sph.spacing: spacing must be > 0 m, got -0.02"},
      {"bad_unit", "spacing: 0.02", "spacing: \"2 furlong\"", {},
       "{file}:7:12: sph.spacing: unknown unit 'furlong' (known: m, cm, mm, um, km, kg, g, mg, s, ms, min, h, K, mol, N, "
       "kN, Pa, mPa, kPa, MPa, GPa, J, kJ, rad, deg, %, 1, degC, combined with '.', '/' and '^'); expected a number or a "
       "quantity in m, > 0"},
      {"bad_unit_in_product", "spacing: 0.02", "spacing: \"2 mm.furlong^2\"", {},
       "{file}:7:12: sph.spacing: unknown unit 'furlong' in 'mm.furlong^2' (known: m, cm, mm, um, km, kg, g, mg, s, ms, min, "
       "h, K, mol, N, kN, Pa, mPa, kPa, MPa, GPa, J, kJ, rad, deg, %, 1, degC, combined with '.', '/' and '^'); expected a "
       "number or a quantity in m, > 0"},
      {"time_for_length", "spacing: 0.02", "spacing: \"4 s\"", {},
       "{file}:7:12: sph.spacing: '4 s' has dimension s, expected m (a quantity in m)"},
      {"unknown_method", "method: sph", "method: sphh", {},
       "{file}:2:9: method: 'sphh' is not one of sph, dem (did you mean 'sph'?)"},
      {"dimension_4", "dimension: 2", "dimension: 4", {}, "{file}:3:12: dimension: dimension must be an integer in [2, 3], got 4"},
      {"unknown_material", "material: water,", "material: watr,", {},
       "{file}:14:30: regions.0.material: no material 'watr' under materials (did you mean 'water'?); defined: water"},
      {"unknown_boundary", "boundary: tank,", "boundary: tnk,", {},
       "{file}:15:28: regions.1.boundary: no boundary 'tnk' under boundaries (did you mean 'tank'?); defined: tank"},
      {"material_and_boundary", "material: water,", "material: water, boundary: tank,", {},
       "{file}:14:5: regions.0: a region names a material (fluid) or a boundary, not both"},
      {"two_shapes", "max: [0.2, 0.2]}}", "max: [0.2, 0.2]}, cylinder: {base: [0, 0], axis: [0, 1], height: 1, radius: 1}}", {},
       "{file}:14:5: regions.0: a region has exactly one shape, one of box, cylinder, cone, polygon, plane, walls; "
       "this one has 2: box, cylinder"},
      {"no_shape", ", box: {min: [0.02, 0.02], max: [0.2, 0.2]}", "", {},
       "{file}:14:5: regions.0: a region has exactly one shape, one of box, cylinder, cone, polygon, plane, walls; "
       "this one has none"},
      {"motion_out_of_order", "tank: {}", "tank: {motion: [{until: 0.5, velocity: [0, 0]}, {until: 0.2, velocity: [1, 0]}]}", {},
       "{file}:12:59: boundaries.tank.motion.1.until: segments must end in increasing time (previous ends at 0.5 s)"},
      {"bad_wall_side", "sides: [x-, x+, y-]", "sides: [x-, x+, w-]", {},
       "{file}:15:88: regions.1.walls.sides.2: 'w-' is not a side; use x-, x+, y-, y+"},
      {"unknown_probe_type", "time:", "probes:\n  - {type: fornt, name: f}\ntime:", {},
       "{file}:17:12: probes.0.type: 'fornt' is not one of front, hydrostatic, velocity_profile, field_means, motion, balance, spread, impact, separation, acceleration, conservation, bed (did you mean 'front'?)"},
      // A probe's own keys (make_probes) are reported where the key is, not where the probe starts.
      {"unknown_probe_key", "time:", "probes:\n  - {type: front, name: f, axiss: x}\ntime:", {},
       "{file}:17:28: probes.0.axiss: unknown key 'axiss' of a front probe (did you mean 'axis'?); valid keys: type, name, "
       "origin, column_width, viscosity, density, fit_after, stop_speed, stop_window, stop_after, print_interval, axis, reference"},
      {"bad_probe_axis", "time:", "probes:\n  - {type: front, axis: w}\ntime:", {},
       "{file}:17:19: probes.0.axis: 'w' is not one of x, y, -x, -y"},
      {"missing_law", "law: newtonian, ", "", {},
       "{file}:10:10: materials.water.law: missing key: the name of the constitutive law (a plugin; `cfsim plugins` "
       "lists them)"},
      // Plugins and their parameters (the run model).
      {"unknown_plugin", "law: newtonian", "law: newtonain", {},
       "{file}:10:11: materials.water.law: unknown constitutive plugin 'newtonain' (did you mean 'newtonian'?); "
       "available: {constitutive} (searched {plugins})"},
      {"unknown_plugin_parameter", "viscosity: 0}", "viscosty: 0}", {},
       "{file}:10:42: materials.water.viscosty: unknown parameter 'viscosty' of constitutive 'newtonian' (did you mean "
       "'viscosity'?); its parameters: viscosity"},
      {"negative_viscosity", "viscosity: 0}", "viscosity: -1}", {},
       "{file}:10:53: materials.water.viscosity: viscosity must be >= 0 Pa.s, got -1 (dynamic viscosity mu)"},
      {"negative_viscosity_with_unit", "viscosity: 0}", "viscosity: \"-5 mPa.s\"}", {},
       "{file}:10:53: materials.water.viscosity: viscosity must be >= 0 Pa.s, got -5 mPa.s (dynamic viscosity mu)"},
      {"negative_plastic_viscosity", "law: newtonian, density: 1000, viscosity: 0",
       "law: bingham, density: 2100, yield_stress: 10, plastic_viscosity: -2", {},
       "{file}:10:77: materials.water.plastic_viscosity: plastic_viscosity must be > 0 Pa.s, got -2 (plastic (Bingham) "
       "viscosity eta_b)"},
      {"beta_zero", "law: newtonian, density: 1000, viscosity: 0",
       "law: regularized_bingham, density: 2100, yield_stress: 10, plastic_viscosity: 1, beta: 0", {},
       "{file}:10:98: materials.water.beta: beta must be > 0 s, got 0 (regularisation time (larger: closer to the ideal "
       "law, stiffer))"},
      {"cap_below_plastic_viscosity", "law: newtonian, density: 1000, viscosity: 0",
       "law: bi_viscosity, density: 2100, yield_stress: 10, plastic_viscosity: 1, viscosity_ratio: 0.5", {},
       "{file}:10:102: materials.water.viscosity_ratio: viscosity_ratio must be > 1, got 0.5 (mu_y / eta_b: pre-yield "
       "viscosity over plastic viscosity (mu_y must exceed eta_b))"},
      {"missing_plugin_parameter", "law: newtonian, density: 1000, viscosity: 0", "law: bingham, density: 2100, yield_stress: 10",
       {},
       "{file}:10:11: materials.water.law: constitutive 'bingham' needs parameter 'plastic_viscosity' (plastic (Bingham) "
       "viscosity eta_b, Pa.s, > 0)"},
      {"unknown_preset", "viscosity: 0}", "viscosity: 0, preset: thick}", {},
       "{file}:10:64: materials.water.preset: constitutive 'newtonian' has no preset 'thick'; presets: none"},
      {"boundary_law_relation", "tank: {}", "tank: {law: repulsive, p1: 2, p2: 4}", {},
       "{file}:12:10: boundaries.tank.law: boundary 'repulsive': p1 must exceed p2 (the force must repel at short range)"},
      // Values from the command line are reported as "--set", not as a place in the file.
      {"set_bad_value", "", "", {"sph.spacing=-1"}, "--set: sph.spacing: spacing must be > 0 m, got -1"},
      {"set_unknown_key", "", "", {"sph.spacingg=0.01"},
       "--set: sph.spacingg: unknown key 'spacingg' (did you mean 'spacing'?); valid keys: spacing, smoothing_ratio, "
       "sound_speed, artificial_viscosity, density_diffusion, cfl, max_density_error, skin, viscosity, implicit, pressure, "
       "implicit_pressure"},
      {"implicit_settings_with_explicit_viscosity", "  sound_speed: 20\n", "  sound_speed: 20\n  implicit: {tolerance: 1e-8}\n", {},
       "{file}:9:13: sph.implicit: the implicit solver's settings need 'viscosity: implicit'"},
      {"implicit_tolerance_out_of_range", "  sound_speed: 20\n",
       "  sound_speed: 20\n  viscosity: implicit\n  implicit: {tolerance: 2}\n", {},
       "{file}:10:25: sph.implicit.tolerance: tolerance must be in (0, 1), got 2"},
      {"set_plugin_parameter", "", "", {"materials.water.viscosity=-3"},
       "--set: materials.water.viscosity: viscosity must be >= 0 Pa.s, got -3 (dynamic viscosity mu)"},
      {"set_singular_materials", "", "", {"material.water.viscosity=3"},
       "--set: material.water.viscosity: unknown key 'material' (did you mean 'materials'?); valid keys: name, description, "
       "method, dimension, domain, gravity, plugin_paths, sph, dem, materials, boundaries, regions, time, output, probes, run, "
       "variants, settle"},
      {"set_below_a_value", "", "", {"sph.spacing.x=1"}, "--set: sph.spacing.x: 'sph.spacing' is a single value, it has no key 'x'"},
      {"set_bad_index", "", "", {"regions.5.name=x"}, "--set: regions.5.name: '5' is not an index of the list"},
      {"set_no_value", "", "", {"sph.spacing"}, "--set: sph.spacing: expected KEY.PATH=VALUE"},
      {"set_empty_key", "", "", {"sph..spacing=1"},
       "--set: sph..spacing: expected KEY.PATH=VALUE with no empty key between the dots"},
  };
  return table;
}

class SceneErrorTable : public ::testing::TestWithParam<BadScene> {};

TEST(SceneErrorsTable, HasAtLeastTwentyCases) { EXPECT_GE(bad_scenes().size(), 20u); }

// The table's base scene is valid: every error below comes from its one edit.
TEST(SceneErrorsTable, BaseSceneIsValid) {
  const std::string file = scratch_dir("scene_errors_base") + "/scene.yaml";
  write_text(file, kBase);
  EXPECT_EQ(error_of(file, {}), "");
}

TEST_P(SceneErrorTable, ExactMessage) {
  const BadScene& c = GetParam();
  std::string text = kBase;
  if (*c.find) {
    auto at = text.find(c.find);
    ASSERT_NE(at, std::string::npos) << "the base scene has no '" << c.find << "'";
    text.replace(at, std::string(c.find).size(), c.replace);
  }
  const std::string file = scratch_dir(std::string("scene_errors_") + c.name) + "/scene.yaml";
  write_text(file, text);
  std::string expected = substitute(c.expected, "{file}", file);
  expected = substitute(expected, "{plugins}", CFSIM_PLUGIN_DIR);
  expected = substitute(expected, "{constitutive}", constitutive_plugins());
  EXPECT_EQ(error_of(file, c.overrides), expected) << "scene:\n" << text;
}

INSTANTIATE_TEST_SUITE_P(SceneErrors, SceneErrorTable, ::testing::ValuesIn(bad_scenes()),
                         [](const ::testing::TestParamInfo<BadScene>& info) { return std::string(info.param.name); });

TEST(SceneErrorsFile, UnreadableFile) {
  const std::string file = scratch_dir("scene_errors_unreadable") + "/missing.yaml";
  EXPECT_EQ(error_of(file, {}), file + ": cannot read the scene file");
}

TEST(SceneErrorsFile, NotAMapping) {
  const std::string file = scratch_dir("scene_errors_list") + "/scene.yaml";
  write_text(file, "- a\n- b\n");
  EXPECT_EQ(error_of(file, {}), file + ":1:1: a scene file is a YAML mapping (key: value pairs)");
}

// `cfsim validate` and `cfsim run`: 2 for bad input, the message on stderr; 0 for a valid scene.
std::string stderr_of(const std::string& args, int& code) {
  // run_shell merges the streams; inside the subshell stdout goes away and stderr takes its place.
  auto r = run_shell("( " + std::string(CFSIM_BINARY) + " " + args + " 2>&1 >/dev/null )");
  code = r.exit_code;
  return r.output;
}

TEST(SceneErrorsCli, ValidateExitCodes) {
  const std::string dir = scratch_dir("scene_errors_cli_validate");
  const std::string bad = dir + "/bad.yaml";
  std::string text = kBase;
  text.replace(text.find("spacing: 0.02"), 13, "spacing: -0.02");
  write_text(bad, text);
  int code = -1;
  EXPECT_EQ(stderr_of("validate " + bad, code), "cfsim: " + bad + ":7:12: sph.spacing: spacing must be > 0 m, got -0.02\n");
  EXPECT_EQ(code, 2);

  // A --set value is checked like a file value, and reported as coming from --set.
  const std::string good = dir + "/good.yaml";
  write_text(good, kBase);
  EXPECT_EQ(stderr_of("validate " + good + " --set time.end=-1", code), "cfsim: --set: time.end: end must be > 0 s, got -1\n");
  EXPECT_EQ(code, 2);

  auto ok = cf::test::run_cfsim("validate " + good);
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  const std::string dam = cf::test::source_path("configs/verification/dam_break.yaml");
  ok = cf::test::run_cfsim("validate " + dam);
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_EQ(ok.output, dam + ": valid\n");
}

TEST(SceneErrorsCli, RunBadSceneExitsTwo) {
  const std::string dir = scratch_dir("scene_errors_cli_run");
  const std::string bad = dir + "/bad.yaml";
  std::string text = kBase;
  text.replace(text.find("law: newtonian"), 14, "law: newtonain");
  write_text(bad, text);
  int code = -1;
  const std::string err = stderr_of("run -q -o " + dir + "/out " + bad, code);
  EXPECT_EQ(code, 2);
  EXPECT_EQ(err.rfind("cfsim: " + bad + ":10:11: materials.water.law: unknown constitutive plugin 'newtonain' (did you mean "
                      "'newtonian'?); available: ",
                      0),
            0u)
      << err;
  // Nothing ran: no output folder was made.
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

}  // namespace
