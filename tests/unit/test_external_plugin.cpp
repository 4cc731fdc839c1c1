// The out-of-tree plugin path, end to end: install this build, build examples/external_plugin
// against the installed package in a separate tree (no VTK anywhere in that build), run the
// installed cfsim on the example's scene with the new plugin, and run the conformance kit, as a
// third party would, from the installed header. Also: the engine exports no plugin entry point.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <string>

#include "support/support.hpp"
#define CFSIM_CONFORMANCE_NO_SUITE
#include "testing/conformance.hpp"

namespace {

namespace fs = std::filesystem;

#ifndef CFSIM_CMAKE_COMMAND
#define CFSIM_CMAKE_COMMAND "cmake"
#endif
#ifndef CFSIM_CMAKE_GENERATOR
#define CFSIM_CMAKE_GENERATOR ""
#endif
#ifndef CFSIM_CXX_COMPILER
#define CFSIM_CXX_COMPILER ""
#endif

std::string q(const std::string& s) { return "'" + s + "'"; }

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Mentions of VTK in a file of the plugin's build tree (paths of the tree itself taken out, so
// that a folder name cannot fake a hit).
std::string vtk_mentions(const std::string& file, const std::string& tree) {
  std::string text = cf::test::read_text(file);
  for (std::size_t at; (at = text.find(tree)) != std::string::npos;) text.erase(at, tree.size());
  const std::string low = lower(text);
  const std::size_t at = low.find("vtk");
  return at == std::string::npos ? "" : text.substr(at > 80 ? at - 80 : 0, 160);
}

std::string defined_dynamic_symbols(const std::string& file) {
  auto r = cf::test::run_shell("nm -D --defined-only " + q(file));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return r.output;
}

}  // namespace

TEST(ExternalPlugin, EngineExportsNoPluginEntryPoint) {
  // The executable must not define the entry points a plugin library defines: dlsym on a plugin's
  // handle could otherwise be answered by the engine.
  const std::string engine = defined_dynamic_symbols(CFSIM_BINARY);
  EXPECT_EQ(engine.find("cf_register_plugins"), std::string::npos) << engine;
  EXPECT_EQ(engine.find("cf_plugin_abi_version"), std::string::npos) << engine;
  // The same grep on a plugin finds both, and nothing else of it is exported.
  const std::string plugin = defined_dynamic_symbols(std::string(CFSIM_PLUGIN_DIR) + "/cfplugin_constitutive_bingham.so");
  EXPECT_NE(plugin.find(" T cf_register_plugins"), std::string::npos) << plugin;
  EXPECT_NE(plugin.find(" T cf_plugin_abi_version"), std::string::npos) << plugin;
  EXPECT_EQ(std::count(plugin.begin(), plugin.end(), '\n'), 2) << "a plugin exports only its two entry points:\n" << plugin;
}

TEST(ExternalPlugin, BuildsAgainstTheInstalledPackageAndRuns) {
  const std::string root = cf::test::scratch_dir("external_plugin");
  const std::string prefix = root + "/prefix", build = root + "/build", out = root + "/out";
  const std::string example = cf::test::source_path("examples/external_plugin");
  const std::string cmake = CFSIM_CMAKE_COMMAND;

  // 1. Install this build.
  auto inst = cf::test::run_shell(q(cmake) + " --install " + q(CFSIM_BUILD_DIR) + " --prefix " + q(prefix));
  ASSERT_EQ(inst.exit_code, 0) << inst.output;
  for (const char* f : {"bin/cfsim", "include/cfsim/plugin/plugin_api.hpp", "include/cfsim/testing/conformance.hpp",
                        "include/cfsim/testing/contact_conformance.hpp", "include/cfsim/testing/plugin_loading.hpp",
                        "lib/cmake/cfsim/cfsimConfig.cmake", "lib/cmake/cfsim/cfsimConfigVersion.cmake",
                        "lib/cmake/cfsim/cfsimTargets.cmake", "lib/cmake/cfsim/cfsimPlugin.cmake",
                        "lib/cfsim/plugins/cfplugin_constitutive_bingham.so", "lib/cfsim/plugins/cfplugin_boundary_repulsive.so"})
    EXPECT_TRUE(fs::exists(prefix + "/" + f)) << f << " not installed";
  // The package is the plugin API only: no engine header, no engine library.
  EXPECT_FALSE(fs::exists(prefix + "/include/cfsim/scene")) << "engine headers installed";
  EXPECT_FALSE(fs::exists(prefix + "/lib/libcfcore.a"));

  // 2. Configure and build the example in its own tree, with the kit's conformance test.
  std::string configure = q(cmake) + " -S " + q(example) + " -B " + q(build) + " -DCMAKE_PREFIX_PATH=" + q(prefix) +
                          " -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON -DWITH_CONFORMANCE_TEST=ON";
  if (std::string(CFSIM_CMAKE_GENERATOR).size()) configure += " -G " + q(CFSIM_CMAKE_GENERATOR);
  if (std::string(CFSIM_CXX_COMPILER).size()) configure += " -DCMAKE_CXX_COMPILER=" + q(CFSIM_CXX_COMPILER);
  auto conf = cf::test::run_shell(configure);
  ASSERT_EQ(conf.exit_code, 0) << configure << "\n" << conf.output;
  auto bld = cf::test::run_shell(q(cmake) + " --build " + q(build) + " -j2");
  ASSERT_EQ(bld.exit_code, 0) << bld.output;
  const std::string lib = build + "/cfplugin_constitutive_herschel_bulkley.so";
  ASSERT_TRUE(fs::exists(lib)) << bld.output;
  ASSERT_TRUE(fs::exists(build + "/cfplugin_contact_hertz.so")) << bld.output;

  // 3. Nothing of VTK in that build: not found, not included, not linked. (The same look at this
  // build's own cache, which finds VTK, shows the look can fail.)
  EXPECT_NE(vtk_mentions(std::string(CFSIM_BUILD_DIR) + "/CMakeCache.txt", root), "");
  for (const char* f : {"CMakeCache.txt", "compile_commands.json"}) {
    ASSERT_TRUE(fs::exists(build + "/" + f)) << f;
    EXPECT_EQ(vtk_mentions(build + "/" + f, root), "") << f << " mentions VTK";
  }
  for (const auto& e : fs::directory_iterator(build)) {
    if (e.path().extension() == ".ninja" || e.path().filename() == "Makefile") {
      EXPECT_EQ(vtk_mentions(e.path().string(), root), "") << e.path() << " mentions VTK";
    }
  }
  auto ldd = cf::test::run_shell("ldd " + q(lib));
  EXPECT_EQ(lower(ldd.output).find("vtk"), std::string::npos) << ldd.output;
  const std::string syms = defined_dynamic_symbols(lib);
  EXPECT_NE(syms.find("cf_register_plugins"), std::string::npos) << syms;
  EXPECT_NE(syms.find("cf_plugin_abi_version"), std::string::npos) << syms;

  // 4. The installed cfsim runs the example scene with the new plugin from $CFSIM_PLUGIN_PATH.
  auto run = cf::test::run_shell("CFSIM_PLUGIN_PATH=" + q(build) + " " + q(prefix + "/bin/cfsim") + " run " +
                                 q(example + "/scene.yaml") + " -o " + q(out) + " -q --threads 1");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  auto summary = cf::test::read_json(out + "/summary.json");
  EXPECT_EQ(summary["status"], "completed");
  bool listed = false;
  for (const auto& p : summary["plugins"])
    if (p["name"] == "herschel_bulkley") {
      listed = true;
      EXPECT_EQ(p["kind"], "constitutive");
      EXPECT_EQ(fs::weakly_canonical(p["library"].get<std::string>()), fs::weakly_canonical(lib));
    }
  EXPECT_TRUE(listed) << summary["plugins"].dump();
  EXPECT_GT(summary["steps"].get<long>(), 0);
  // The paste slumps: its front moves out from the 0.1 m column.
  EXPECT_GT(summary["metrics"]["front_distance_mm"].get<double>(), 105.0) << summary["metrics"].dump();
  // The contact plugin in a DEM scene: the spheres fall into the box and come to rest in it.
  auto dem = cf::test::run_shell("CFSIM_PLUGIN_PATH=" + q(build) + " " + q(prefix + "/bin/cfsim") + " run " +
                                 q(example + "/scene_hertz.yaml") + " -o " + q(out + "_hertz") + " -q --threads 1");
  ASSERT_EQ(dem.exit_code, 0) << dem.output;
  auto dem_summary = cf::test::read_json(out + "_hertz/summary.json");
  EXPECT_EQ(dem_summary["status"], "completed");
  EXPECT_LT(dem_summary["metrics"]["max_height_m"].get<double>(), 0.02) << dem_summary["metrics"].dump();
  EXPECT_GT(dem_summary["metrics"]["contacts_per_particle"].get<double>(), 1.0) << dem_summary["metrics"].dump();
  // Without the search path the plugin is unknown, with the list of what exists.
  auto missing = cf::test::run_shell("env -u CFSIM_PLUGIN_PATH " + q(prefix + "/bin/cfsim") + " validate " + q(example + "/scene.yaml"));
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("herschel_bulkley"), std::string::npos) << missing.output;
  // `cfsim plugins NAME` describes it, presets included.
  auto info = cf::test::run_shell("CFSIM_PLUGIN_PATH=" + q(build) + " " + q(prefix + "/bin/cfsim") + " plugins herschel_bulkley");
  EXPECT_EQ(info.exit_code, 0) << info.output;
  EXPECT_NE(info.output.find("flow_index"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("preset demo_paste"), std::string::npos) << info.output;

  // 5. The engine check of the conformance kit, which needs the engine in-process, run here on the
  // out-of-tree library: the SPH engine reproduces the Herschel-Bulkley flow curve in simple shear.
  cf::conformance::LawCase hb;
  hb.plugin = "herschel_bulkley";
  hb.dirs = {build};
  hb.params = {{"yield_stress", 20}, {"consistency", 5}, {"flow_index", 0.6}};
  auto law = cf::conformance::load(hb);
  ASSERT_TRUE(law.ok()) << law.error;
  EXPECT_EQ(law.library, lib);
  for (double g0 : {1e-3, 1.0, 100.0}) {
    EXPECT_TRUE(cf::conformance::check_engine_flow_curve(law, hb, g0, {true, 0.0})) << "simple shear, g0 = " << g0;
    EXPECT_TRUE(cf::conformance::check_engine_flow_curve(law, hb, g0, {false, 0.5})) << "rotated pure shear, g0 = " << g0;
  }
  // ... and its own formula: mu_app = K max(g, g_min)^(n-1) + tau0 (1 - e^(-m g))/g.
  for (double g : {0.0, 1e-4, 1e-2, 1.0, 100.0}) {
    const double ref = 5 * std::pow(std::max(g, 1e-3), -0.4) + (g > 0 ? 20 * -std::expm1(-1000 * g) / g : 20 * 1000.0);
    EXPECT_NEAR(cf::conformance::mu_at(law, g, 0), ref, 1e-12 * ref) << "gamma_dot = " << g;
  }

  // 6. The conformance kit, from the installed header, passes on the plugin (the engine check is
  // reported as skipped there: the installed package has no engine library to run it in-process).
  auto kit = cf::test::run_shell(q(build + "/test_herschel_bulkley") + " --gtest_color=no");
  EXPECT_EQ(kit.exit_code, 0) << kit.output;
  EXPECT_NE(kit.output.find("[  PASSED  ] 18 tests"), std::string::npos) << kit.output;
  EXPECT_EQ(kit.output.find("FAILED"), std::string::npos) << kit.output;
  // The contact kit on the hertz plugin: 6 checks and the exemption check on 2 cases; the bond
  // check is skipped (the law makes no bonds).
  auto contact_kit = cf::test::run_shell(q(build + "/test_hertz") + " --gtest_color=no");
  EXPECT_EQ(contact_kit.exit_code, 0) << contact_kit.output;
  EXPECT_NE(contact_kit.output.find("[  PASSED  ] 12 tests"), std::string::npos) << contact_kit.output;
  EXPECT_NE(contact_kit.output.find("[  SKIPPED ] 2 tests"), std::string::npos) << contact_kit.output;
  EXPECT_EQ(contact_kit.output.find("FAILED"), std::string::npos) << contact_kit.output;
}
