// Helpers shared by the plugins' own unit tests (plugins/<kind>/<name>/test_*.cpp, all built into
// `plugin_tests`, see plugins/tests.cmake): a plugin loaded the way a scene loads it, from the
// build's plugin folder; the rate sweep of the flow-curve tests; a parameter looked up by name; a
// scene text parsed and resolved as cfsim does it.
//
// A constitutive law is evaluated with the conformance kit's public helpers (evaluate_law(law,
// rates) and mu_at(law, rate), framework/testing/conformance.hpp), which are re-exported here.
#pragma once

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#ifndef CFSIM_CONFORMANCE_NO_SUITE
#define CFSIM_CONFORMANCE_NO_SUITE  // the check functions only: the suite is instantiated in unit_tests
#endif
#include "plugin/registry.hpp"
#include "scene/run_model.hpp"
#include "testing/conformance.hpp"

namespace cf::plugin_testing {

// mu_app and yielded of a law over a batch of shear rates (Sample::mu, Sample::yielded).
using Curve = conformance::Sample;
using conformance::evaluate_law;
using conformance::mu_at;

// The registration of plugin (kind, name), loaded from CFSIM_PLUGIN_DIR on first use. Each plugin
// has a loader of its own that lives as long as the test program, so the reference stays valid
// (a loader's registrations move when it loads a further library) and the library stays open.
inline const RegisteredPlugin& load_plugin(PluginKind kind, const std::string& name) {
  static std::map<std::pair<PluginKind, std::string>, PluginLoader> loaders;
  auto it = loaders.try_emplace({kind, name}, std::vector<std::string>{CFSIM_PLUGIN_DIR}).first;
  return it->second.require(kind, name, {});
}

// 0, then 1e-8 .. 1e8 1/s with 10 points per decade.
inline std::vector<double> rates_with_zero() {
  std::vector<double> r{0.0};
  for (int k = -80; k <= 80; ++k) r.push_back(std::pow(10.0, k / 10.0));
  return r;
}

// find(name): the ParamSpec called `name` among info.params (throws std::runtime_error when there
// is none). `info` must outlive the returned function.
inline auto param_lookup(const PluginInfo& info) {
  return [&info](const std::string& name) -> const ParamSpec& {
    for (const auto& p : info.params)
      if (p.name == name) return p;
    throw std::runtime_error("no parameter " + name);
  };
}

// A 2-D SPH scene of one material `m` of the law `law` (density 1000 kg/m^3, then `params`, which
// start with ", " when not empty) filling one block.
inline std::string one_material_scene(const std::string& law, const std::string& params) {
  return "name: t\nmethod: sph\ndimension: 2\ndomain: {min: [0, 0], max: [1, 1]}\nsph: {spacing: 0.1, sound_speed: 10}\n"
         "materials:\n  m: {law: " +
         law + ", density: 1000" + params +
         "}\nregions:\n  - {material: m, box: {min: [0.2, 0.2], max: [0.5, 0.5]}}\ntime: {end: 0.1}\n";
}

// `text` parsed as the scene file `file`, its plugins resolved from CFSIM_PLUGIN_DIR (as cfsim
// does: errors are located InputErrors).
inline RunModel resolve_scene(const std::string& text, const std::string& file) {
  static PluginLoader loader({CFSIM_PLUGIN_DIR});  // the model points into it: it outlives every model
  return RunModel(parse_scene_text(text, file), loader);
}

}  // namespace cf::plugin_testing
