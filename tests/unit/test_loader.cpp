// The plugin loader: where it looks, that it loads only what a scene names, and what it says when a
// library is missing, broken, built for another ABI, or registers a name already taken. The broken
// libraries are built in tests/fixtures (CFSIM_FIXTURE_DIR).
#include <dlfcn.h>
#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "plugin/registry.hpp"
#include "scene/run_model.hpp"
#include "support/support.hpp"

namespace {

namespace fs = std::filesystem;
using cf::PluginKind;
using cf::PluginLoader;

const std::string kPlugins = CFSIM_PLUGIN_DIR;
const std::string kFixtures = CFSIM_FIXTURE_DIR;

std::string fixture(const std::string& name) { return kFixtures + "/cfplugin_constitutive_" + name + ".so"; }

const cf::SourceLocation kWhere{"scene.yaml", 3, 7, "materials.paste.law"};
const std::string kWhereStr = "scene.yaml:3:7: materials.paste.law: ";

// The message require() throws, or "" if it succeeds.
std::string require_error(PluginLoader& loader, PluginKind kind, const std::string& name) {
  try {
    loader.require(kind, name, kWhere);
  } catch (const cf::InputError& e) {
    return e.what();
  }
  return "";
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// A small valid scene; `material` is the flow mapping of material 'paste', `extra` adds top-level keys.
std::string scene_text(const std::string& material, const std::string& boundary = "{}", const std::string& extra = "") {
  return "name: loader\nmethod: sph\ndimension: 2\n" + extra +
         "domain: {min: [-0.1, -0.1], max: [0.5, 0.5]}\n"
         "gravity: [0, -9.81]\n"
         "sph: {spacing: 0.02, sound_speed: 20}\n"
         "materials:\n  paste: " + material + "\n"
         "boundaries:\n  tank: " + boundary + "\n"
         "regions:\n"
         "  - {name: column, material: paste, box: {min: [0.02, 0.02], max: [0.2, 0.2]}}\n"
         "  - {name: tank, boundary: tank, walls: {min: [0, 0], max: [0.4, 0.4], sides: [x-, x+, y-]}}\n"
         "time: {end: 0.01}\n";
}

std::string resolve_error(const std::string& text, PluginLoader& loader) {
  try {
    cf::Scene scene = cf::parse_scene_text(text, "scene.yaml");
    const cf::RunModel model(scene, loader);
  } catch (const cf::InputError& e) {
    return e.what();
  }
  return "";
}

std::set<std::string> loaded_names(const PluginLoader& loader) {
  std::set<std::string> names;
  for (const auto& rp : loader.loaded()) names.insert(std::string(cf::to_string(rp.info.kind)) + " " + rp.info.name);
  return names;
}

// Clears $CFSIM_PLUGIN_PATH for a test and puts it back afterwards.
class PluginPathEnv {
 public:
  PluginPathEnv() {
    if (const char* v = getenv("CFSIM_PLUGIN_PATH")) saved_ = v, had_ = true;
    unsetenv("CFSIM_PLUGIN_PATH");
  }
  ~PluginPathEnv() {
    if (had_) setenv("CFSIM_PLUGIN_PATH", saved_.c_str(), 1);
    else unsetenv("CFSIM_PLUGIN_PATH");
  }

 private:
  std::string saved_;
  bool had_ = false;
};

// ---- the four ways a library can fail ------------------------------------------------------------

TEST(Loader, WrongAbiVersionNamesBothVersions) {
  PluginLoader loader({kPlugins, kFixtures});
  EXPECT_EQ(require_error(loader, PluginKind::constitutive, "wrong_abi"),
            kWhereStr + "plugin library " + fixture("wrong_abi") + " was built for plugin ABI version 999, this cfsim has " +
                "version " + std::to_string(cf::kPluginAbiVersion) + ": rebuild the plugin against this cfsim");
  EXPECT_TRUE(loader.loaded().empty());
}

TEST(Loader, LibraryThatFailsToLoadGivesTheLoadersMessage) {
  // What the dynamic loader itself says about this library.
  const std::string path = fixture("unresolved");
  ASSERT_TRUE(fs::exists(path));
  dlerror();
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  ASSERT_EQ(handle, nullptr) << "the fixture was meant not to load";
  const std::string dl_message = dlerror();
  EXPECT_NE(dl_message.find("undefined symbol: cf_fixture_symbol_nobody_defines"), std::string::npos) << dl_message;

  PluginLoader loader({kPlugins, kFixtures});
  EXPECT_EQ(require_error(loader, PluginKind::constitutive, "unresolved"),
            kWhereStr + "cannot load plugin library " + path + ": " + dl_message);
  EXPECT_TRUE(loader.loaded().empty());
}

TEST(Loader, LibraryWithoutEntryPoints) {
  PluginLoader loader({kPlugins, kFixtures});
  EXPECT_EQ(require_error(loader, PluginKind::constitutive, "no_entry"),
            kWhereStr + fixture("no_entry") + " is not a cfsim plugin: it lacks cf_plugin_abi_version() or cf_register_plugins()");
}

TEST(Loader, TwoLibrariesRegisteringOneNameNameBothLibraries) {
  PluginLoader loader({kPlugins, kFixtures});
  ASSERT_EQ(require_error(loader, PluginKind::constitutive, "newtonian"), "");
  const std::string shipped = kPlugins + "/cfplugin_constitutive_newtonian.so";
  EXPECT_EQ(loader.loaded().at(0).library, shipped);
  EXPECT_EQ(require_error(loader, PluginKind::constitutive, "dupe"),
            kWhereStr + "two plugins register constitutive 'newtonian': " + shipped + " and " + fixture("dupe"));
  // The impostor did not replace the shipped plugin.
  ASSERT_EQ(loader.loaded().size(), 1u);
  EXPECT_EQ(loader.loaded()[0].library, shipped);
  EXPECT_EQ(loader.loaded()[0].info.version, "1.0");
}

TEST(Loader, RegistrationsStayPutWhenFurtherLibrariesLoad) {
  // A scene keeps a pointer to each plugin's registration: loading the next library must not move
  // the earlier ones (with a vector they moved, and the first law's fields read as none).
  PluginLoader loader({kPlugins});
  const cf::RegisteredPlugin& vgm = loader.require(PluginKind::constitutive, "vgm", {});
  const std::size_t fields = vgm.info.fields.size();
  ASSERT_GT(fields, 0u);
  for (const char* other : {"newtonian", "bingham", "regularized_bingham", "bi_viscosity"})
    loader.require(PluginKind::constitutive, other, {});
  loader.require(PluginKind::boundary, "repulsive", {});
  EXPECT_EQ(&loader.loaded().front(), &vgm);
  EXPECT_EQ(vgm.info.name, "vgm");
  EXPECT_EQ(vgm.info.fields.size(), fields);
}

TEST(Loader, LibraryThatRegistersAnotherNameIsNotTakenForTheOneAsked) {
  // On its own the dupe library loads, but it does not provide the plugin its file name promises.
  PluginLoader loader({kFixtures});
  EXPECT_EQ(require_error(loader, PluginKind::constitutive, "dupe"),
            kWhereStr + fixture("dupe") + " does not register constitutive plugin 'dupe'");
  // Refused whole: none of its registrations stays.
  EXPECT_TRUE(loader.loaded().empty());
}

TEST(Loader, RefusedLibraryLeavesNothingBehind) {
  // Asked first, the impostor is refused and its 'newtonian' must not shadow the shipped one.
  PluginLoader loader({kPlugins, kFixtures});
  EXPECT_EQ(require_error(loader, PluginKind::constitutive, "dupe"),
            kWhereStr + fixture("dupe") + " does not register constitutive plugin 'dupe'");
  EXPECT_TRUE(loader.loaded().empty());
  ASSERT_EQ(require_error(loader, PluginKind::constitutive, "newtonian"), "");
  ASSERT_EQ(loader.loaded().size(), 1u);
  EXPECT_EQ(loader.loaded()[0].library, kPlugins + "/cfplugin_constitutive_newtonian.so");
  EXPECT_EQ(loader.loaded()[0].info.version, "1.0");
}

// `cfsim plugins` opens the folders in search-path order: the shipped newtonian comes first, and the
// impostor on the user's path is the one reported.
TEST(Loader, ListingAllReportsADuplicateAndKeepsTheShippedPlugin) {
  PluginLoader loader({kPlugins, kFixtures});
  std::vector<std::string> problems;
  loader.load_all(&problems);
  const std::string shipped = kPlugins + "/cfplugin_constitutive_newtonian.so";
  bool reported = false;
  for (const auto& p : problems)
    reported |= p.find("two plugins register constitutive 'newtonian': " + shipped + " and " + fixture("dupe")) != std::string::npos;
  EXPECT_TRUE(reported) << join(problems);
  for (const auto& rp : loader.loaded())
    if (rp.info.name == "newtonian") {
      EXPECT_EQ(rp.library, shipped);
    }
}

TEST(Loader, CfsimPluginsWarnsWithoutALocation) {
  // A message with no location is shown as it is.
  EXPECT_EQ(std::string(cf::InputError(cf::SourceLocation{}, "no place").what()), "no place");
  auto r = cf::test::run_shell("CFSIM_PLUGIN_PATH=" + kFixtures + " " CFSIM_BINARY " plugins");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: two plugins register constitutive 'newtonian': "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" and " + fixture("dupe") + "\n"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("<input>"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("(version 0-dupe)"), std::string::npos) << r.output;
}

// ---- unknown names ------------------------------------------------------------------------------

TEST(Loader, UnknownPluginListsWhatExistsAndTheNearestName) {
  PluginLoader loader({kPlugins});
  const auto names = loader.available(PluginKind::constitutive);
  for (const char* shipped : {"newtonian", "bingham", "regularized_bingham", "bi_viscosity"})
    EXPECT_NE(std::find(names.begin(), names.end(), shipped), names.end()) << shipped;
  EXPECT_EQ(require_error(loader, PluginKind::constitutive, "binghm"),
            kWhereStr + "unknown constitutive plugin 'binghm' (did you mean 'bingham'?); available: " + join(names) +
                " (searched " + kPlugins + ")");
  // Nothing close: no suggestion, still the list.
  EXPECT_EQ(require_error(loader, PluginKind::constitutive, "xyzzy_model"),
            kWhereStr + "unknown constitutive plugin 'xyzzy_model'; available: " + join(names) + " (searched " + kPlugins + ")");
  // Kinds are separate name spaces: a constitutive law is no boundary law.
  const auto boundaries = loader.available(PluginKind::boundary);
  EXPECT_EQ(require_error(loader, PluginKind::boundary, "newtonian"),
            kWhereStr + "unknown boundary plugin 'newtonian'; available: " + join(boundaries) + " (searched " + kPlugins + ")");
  EXPECT_TRUE(loader.loaded().empty());
}

// ---- search path --------------------------------------------------------------------------------

TEST(Loader, SearchPathOrderIsBuiltinSceneThenEnvironment) {
  PluginPathEnv env;
  setenv("CFSIM_PLUGIN_PATH", "/env/a::/env/b", 1);
  auto dirs = PluginLoader::search_path({"/scene/one", "/scene/two"});
  ASSERT_EQ(dirs.size(), 5u);
  EXPECT_EQ(dirs[0], PluginLoader::builtin_dir());
  EXPECT_EQ(std::vector<std::string>(dirs.begin() + 1, dirs.end()),
            (std::vector<std::string>{"/scene/one", "/scene/two", "/env/a", "/env/b"}));
  // The test binary sits in the build's bin/, like cfsim: its built-in folder is the build's plugins.
  EXPECT_EQ(fs::weakly_canonical(dirs[0]), fs::weakly_canonical(kPlugins));
}

TEST(Loader, ScenePluginPathsAreSearched) {
  PluginPathEnv env;
  const std::string mat = "{law: test_fluid, density: 1000, viscosity: 0.001}";
  // Without plugin_paths the plugin is not found.
  {
    cf::Scene scene = cf::parse_scene_text(scene_text(mat), "scene.yaml");
    PluginLoader loader(PluginLoader::search_path(scene.plugin_paths));
    EXPECT_NE(resolve_error(scene_text(mat), loader).find("unknown constitutive plugin 'test_fluid'"), std::string::npos);
  }
  // An absolute folder.
  {
    const std::string text = scene_text(mat, "{}", "plugin_paths: [" + kFixtures + "]\n");
    cf::Scene scene = cf::parse_scene_text(text, "scene.yaml");
    ASSERT_EQ(scene.plugin_paths, std::vector<std::string>{kFixtures});
    PluginLoader loader(PluginLoader::search_path(scene.plugin_paths));
    const cf::RunModel model(scene, loader);
    ASSERT_EQ(loader.loaded().size(), 1u);
    EXPECT_EQ(loader.loaded()[0].library, fixture("test_fluid"));
    EXPECT_DOUBLE_EQ(model.material_law(0).values["viscosity"], 0.001);
  }
  // A relative folder is relative to the scene file.
  {
    const std::string dir = cf::test::scratch_dir("loader_relative_paths");
    fs::create_directories(dir + "/my_plugins");
    fs::copy_file(fixture("test_fluid"), dir + "/my_plugins/cfplugin_constitutive_test_fluid.so");
    const std::string file = dir + "/scene.yaml";
    cf::test::write_text(file, scene_text(mat, "{}", "plugin_paths: [my_plugins]\n"));
    cf::Scene scene = cf::parse_scene_file(file);
    ASSERT_EQ(scene.plugin_paths, std::vector<std::string>{dir + "/my_plugins"});
    PluginLoader loader(PluginLoader::search_path(scene.plugin_paths));
    const cf::RunModel model(scene, loader);
    ASSERT_EQ(loader.loaded().size(), 1u);
    EXPECT_EQ(loader.loaded()[0].library, dir + "/my_plugins/cfplugin_constitutive_test_fluid.so");
  }
}

TEST(Loader, EnvironmentPluginPathIsSearched) {
  PluginPathEnv env;
  const std::string text = scene_text("{law: test_fluid, density: 1000}");
  setenv("CFSIM_PLUGIN_PATH", ("/nonexistent/cfsim-plugins:" + kFixtures).c_str(), 1);
  cf::Scene scene = cf::parse_scene_text(text, "scene.yaml");
  PluginLoader loader(PluginLoader::search_path(scene.plugin_paths));
  const cf::RunModel model(scene, loader);
  EXPECT_EQ(loaded_names(loader), (std::set<std::string>{"constitutive test_fluid"}));

  // The same through the cfsim program.
  const std::string file = cf::test::scratch_dir("loader_env") + "/scene.yaml";
  cf::test::write_text(file, text);
  auto with = cf::test::run_shell("CFSIM_PLUGIN_PATH=" + kFixtures + " " CFSIM_BINARY " validate " + file);
  EXPECT_EQ(with.exit_code, 0) << with.output;
  auto without = cf::test::run_shell("env -u CFSIM_PLUGIN_PATH " CFSIM_BINARY " validate " + file);
  EXPECT_EQ(without.exit_code, 2) << without.output;
  EXPECT_NE(without.output.find("unknown constitutive plugin 'test_fluid'"), std::string::npos) << without.output;
}

// ---- only what the scene names ------------------------------------------------------------------

TEST(Loader, LoadsExactlyTheScenesPlugins) {
  PluginPathEnv env;
  {
    cf::Scene scene = cf::parse_scene_text(
        scene_text("{law: regularized_bingham, density: 2100, yield_stress: 10, plastic_viscosity: 1}",
                   "{law: repulsive}"),
        "scene.yaml");
    PluginLoader loader({kPlugins, kFixtures});
    const cf::RunModel model(scene, loader);
    EXPECT_EQ(loaded_names(loader), (std::set<std::string>{"constitutive regularized_bingham", "boundary repulsive"}));
    for (const auto& rp : loader.loaded()) EXPECT_EQ(fs::path(rp.library).parent_path(), fs::path(kPlugins));
  }
  {
    // Two materials with one law: one library, opened once.
    std::string text = scene_text("{law: newtonian, density: 1000, viscosity: 0}");
    text.replace(text.find("boundaries:"), 11, "  oil: {law: newtonian, density: 900, viscosity: 0.1}\nboundaries:");
    cf::Scene scene = cf::parse_scene_text(text, "scene.yaml");
    PluginLoader loader({kPlugins, kFixtures});
    const cf::RunModel model(scene, loader);
    EXPECT_EQ(loaded_names(loader), (std::set<std::string>{"constitutive newtonian"}));
    EXPECT_EQ(loader.loaded().size(), 1u);
  }
}

TEST(Loader, MissingLibraryOnlyAffectsScenesThatNameIt) {
  const std::string dir = cf::test::scratch_dir("loader_missing_library") + "/plugins";
  fs::copy(kPlugins, dir, fs::copy_options::recursive);
  ASSERT_TRUE(fs::remove(dir + "/cfplugin_constitutive_bingham.so"));

  PluginLoader newtonian_loader({dir});
  EXPECT_EQ(resolve_error(scene_text("{law: newtonian, density: 1000, viscosity: 0}"), newtonian_loader), "");
  EXPECT_EQ(loaded_names(newtonian_loader), (std::set<std::string>{"constitutive newtonian"}));

  PluginLoader bingham_loader({dir});
  const auto names = bingham_loader.available(PluginKind::constitutive);
  EXPECT_EQ(std::find(names.begin(), names.end(), "bingham"), names.end());
  EXPECT_EQ(resolve_error(scene_text("{law: bingham, density: 2100, yield_stress: 10, plastic_viscosity: 1}"), bingham_loader),
            "scene.yaml:8:11: materials.paste.law: unknown constitutive plugin 'bingham'; available: " + join(names) +
                " (searched " + dir + ")");
  EXPECT_TRUE(bingham_loader.loaded().empty());
}

// ---- cfsim plugins ------------------------------------------------------------------------------

TEST(Loader, CfsimPluginsListsEveryShippedPluginWithItsParameters) {
  auto r = cf::test::run_shell("env -u CFSIM_PLUGIN_PATH " CFSIM_BINARY " plugins");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
  PluginLoader loader({kPlugins});
  std::vector<std::string> problems;
  loader.load_all(&problems);
  EXPECT_TRUE(problems.empty()) << join(problems);
  // Every library in the plugin folder, and those this project ships by name.
  std::set<std::string> expected;
  for (const auto& entry : fs::directory_iterator(kPlugins)) {
    std::string f = entry.path().filename().string();
    if (f.rfind("cfplugin_", 0) == 0) expected.insert(f);
  }
  for (const char* shipped : {"cfplugin_constitutive_newtonian.so", "cfplugin_constitutive_bingham.so",
                              "cfplugin_constitutive_regularized_bingham.so", "cfplugin_constitutive_bi_viscosity.so",
                              "cfplugin_boundary_repulsive.so", "cfplugin_boundary_murata_slip.so"})
    EXPECT_TRUE(expected.count(shipped)) << shipped;
  // The listing in blocks: a heading line per plugin, its details indented below it.
  std::vector<std::string> blocks;
  for (size_t at = 0; at < r.output.size();) {
    size_t eol = r.output.find('\n', at);
    if (eol == std::string::npos) eol = r.output.size();
    const std::string line = r.output.substr(at, eol - at);
    if (!line.empty() && line[0] != ' ') blocks.push_back("");
    if (!blocks.empty()) blocks.back() += line + "\n";
    at = eol + 1;
  }
  std::set<std::string> listed;
  for (const auto& rp : loader.loaded()) {
    listed.insert(fs::path(rp.library).filename().string());
    const std::string head = std::string(cf::to_string(rp.info.kind)) + " " + rp.info.name + " (version " + rp.info.version + ") — ";
    auto block = std::find_if(blocks.begin(), blocks.end(), [&](const std::string& b) { return b.rfind(head, 0) == 0; });
    ASSERT_NE(block, blocks.end()) << head << "\n" << r.output;
    EXPECT_NE(block->find("\n  library: " + rp.library + "\n"), std::string::npos) << *block;
    for (const auto& p : rp.info.params) EXPECT_NE(block->find("\n    " + p.name + " "), std::string::npos) << p.name << "\n" << *block;
  }
  EXPECT_EQ(blocks.size(), loader.loaded().size()) << r.output;
  EXPECT_EQ(listed, expected);
}

TEST(Loader, CfsimPluginsShowsOne) {
  auto r = cf::test::run_shell("env -u CFSIM_PLUGIN_PATH " CFSIM_BINARY " plugins bingham");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.rfind("constitutive bingham (version 1.0) — Bingham plastic, Bercovier-Engelman regularisation\n", 0), 0u)
      << r.output;
  EXPECT_NE(r.output.find("  law: mu_app = eta_b + tau0 / sqrt(gamma_dot^2 + epsilon^2)"), std::string::npos) << r.output;
  for (const char* p : {"\n    yield_stress ", "\n    plastic_viscosity ", "\n    epsilon "})
    EXPECT_NE(r.output.find(p), std::string::npos) << p << "\n" << r.output;
  for (const char* other : {"regularized_bingham", "newtonian", "bi_viscosity", "repulsive"})
    EXPECT_EQ(r.output.find(other), std::string::npos) << other << "\n" << r.output;

  auto bad = cf::test::run_shell("env -u CFSIM_PLUGIN_PATH " CFSIM_BINARY " plugins binghm");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("cfsim: no plugin 'binghm' (did you mean 'bingham'?); available: "), std::string::npos) << bad.output;
}

}  // namespace
