// Loading plugin libraries for the conformance kits (testing/conformance.hpp for constitutive
// laws, testing/contact_conformance.hpp for contact laws): dlopen, the ABI check, the registrations,
// parameter ranges and declared exemptions. Header-only; needs -ldl.
#pragma once

#include <dlfcn.h>

#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "plugin/plugin_api.hpp"

namespace cf::conformance {

namespace detail {

class CollectingRegistrar final : public Registrar {
 public:
  void add(PluginInfo info) override { infos.push_back(std::move(info)); }
  std::vector<PluginInfo> infos;
};

inline std::vector<std::string> search_dirs(std::vector<std::string> dirs) {
  if (const char* env = std::getenv("CFSIM_PLUGIN_PATH")) {
    std::stringstream ss(env);
    for (std::string d; std::getline(ss, d, ':');)
      if (!d.empty()) dirs.push_back(d);
  }
#ifdef CFSIM_PLUGIN_DIR
  dirs.push_back(CFSIM_PLUGIN_DIR);
#endif
  return dirs;
}

// Loads the library once per process (the handle stays open: the factories live in it).
inline std::string load_library(const std::string& path, std::vector<PluginInfo>& out) {
  static std::map<std::string, std::vector<PluginInfo>> cache;
  if (auto it = cache.find(path); it != cache.end()) {
    out = it->second;
    return {};
  }
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) return "cannot load " + path + ": " + dlerror();
  auto abi = reinterpret_cast<int (*)()>(dlsym(h, "cf_plugin_abi_version"));
  auto reg = reinterpret_cast<void (*)(Registrar&)>(dlsym(h, "cf_register_plugins"));
  if (!abi || !reg) return path + " lacks cf_plugin_abi_version() or cf_register_plugins(): not a cfsim plugin";
  if (abi() != kPluginAbiVersion)
    return path + " was built for plugin ABI " + std::to_string(abi()) + ", this kit has " + std::to_string(kPluginAbiVersion);
  CollectingRegistrar r;
  reg(r);
  cache[path] = r.infos;
  out = std::move(r.infos);
  return {};
}

inline bool in_range(const ParamSpec& p, double v) {
  if (p.min_inclusive ? v < p.min : v <= p.min) return false;
  if (p.max_inclusive ? v > p.max : v >= p.max) return false;
  return !std::isnan(v);
}

// The values a scene would give the plugin: the case's, then the declared defaults, each checked
// against its declared range. Returns the reason it cannot, or "".
inline std::string resolve_params(const PluginInfo& info, const std::map<std::string, double>& given, ParamValues& out) {
  std::map<std::string, double> v;
  for (const auto& [k, x] : given) {
    bool declared = false;
    for (const auto& p : info.params) declared |= p.name == k;
    if (!declared) return "the case sets '" + k + "', which '" + info.name + "' does not declare";
    v[k] = x;
  }
  for (const auto& p : info.params) {
    if (!v.count(p.name)) {
      if (p.required()) return "the case must set the required parameter '" + p.name + "' (" + p.unit + ")";
      v[p.name] = p.default_value;
    }
    if (p.choices.empty() && !in_range(p, v[p.name]))
      return "'" + p.name + "' = " + std::to_string(v[p.name]) + " is outside its declared range";
  }
  out = ParamValues(v);
  return "";
}

// Finds cfplugin_<kind>_<name>.so in `dirs`, then $CFSIM_PLUGIN_PATH, then
// CFSIM_PLUGIN_DIR, loads it and puts the registration of `name` into info and the path into
// library. Returns why it cannot, or "".
inline std::string find_plugin(PluginKind kind, const std::string& name, const std::vector<std::string>& dirs, PluginInfo& info,
                               std::string& library) {
  const std::string file = std::string("cfplugin_") + to_string(kind) + "_" + name + ".so";
  std::string searched;
  for (const auto& dir : search_dirs(dirs)) {
    const std::string path = dir + "/" + file;
    searched += " " + dir;
    if (::access(path.c_str(), F_OK) != 0) continue;
    std::vector<PluginInfo> infos;
    if (std::string e = load_library(path, infos); !e.empty()) return e;
    for (auto& i : infos)
      if (i.kind == kind && i.name == name) info = i, library = path;
    if (library.empty()) return path + " does not register " + to_string(kind) + " plugin '" + name + "'";
    return "";
  }
  return "no " + file + " in:" + (searched.empty() ? std::string(" (no folder given)") : searched);
}

// A test-name suffix: the label (or the plugin's name) with every other character than a letter
// or a digit as '_'.
inline std::string test_name(const std::string& label, const std::string& plugin) {
  std::string s = label.empty() ? plugin : label;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

}  // namespace detail

// A law ready to evaluate: its registration, resolved parameters, and the built law.
template <class Law>
struct Loaded {
  std::string error;    // empty when loading worked
  std::string library;  // path of the library ("" for in-process)
  PluginInfo info;
  ParamValues values;
  std::shared_ptr<Law> law;
  bool ok() const { return error.empty(); }
};

namespace detail {

// Loads and builds the law of a case (plugin, params, dirs, in_process) of `kind`, resolving its
// parameters the way a scene does. `factory` picks the kind's factory of a registration;
// `refuse` may name why a registration cannot be tested ("" when it can).
template <class Law, class Case, class Factory, class Refuse>
Loaded<Law> load_law(PluginKind kind, const Case& c, Factory factory, Refuse refuse) {
  Loaded<Law> L;
  auto fail = [&L](std::string why) {
    L.error = std::move(why);
    return L;
  };
  if (c.in_process) {
    L.info = c.in_process();
  } else if (std::string e = find_plugin(kind, c.plugin, c.dirs, L.info, L.library); !e.empty()) {
    return fail(e);
  }
  if (std::string why = refuse(L.info); !why.empty()) return fail(why);
  const auto& make = factory(L.info);
  if (!make) return fail("'" + c.plugin + "' has no " + to_string(kind) + " factory");
  if (std::string e = resolve_params(L.info, c.params, L.values); !e.empty()) return fail(e);
  try {
    L.law = make(L.values);
  } catch (const std::exception& e) {
    return fail(std::string("the factory refused the parameters: ") + e.what());
  }
  if (!L.law) return fail("the factory returned no law");
  return L;
}

}  // namespace detail

// The reason a law gives for being exempt from `check`, if it is.
inline std::optional<std::string> exemption(const PluginInfo& info, const std::string& check) {
  auto it = info.conformance_exemptions.find(check);
  if (it == info.conformance_exemptions.end()) return std::nullopt;
  return it->second;
}

}  // namespace cf::conformance
