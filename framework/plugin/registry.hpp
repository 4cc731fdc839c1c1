// Plugin registry (by kind and name) and the loader that fills it from shared libraries.
//
// A plugin library is named cfplugin_<kind>_<name>.so and exports cf_plugin_abi_version() and
// cf_register_plugins() (plugin_api.hpp). The loader opens only the libraries of the plugins a
// scene names, searching in order: the build's (or installation's) plugin folder, the scene's
// plugin_paths, then the folders in $CFSIM_PLUGIN_PATH (':'-separated).
#pragma once

#include <deque>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "plugin/plugin_api.hpp"

namespace cf {

struct RegisteredPlugin {
  PluginInfo info;
  std::string library;  // path of the library it came from
};

class PluginLoader {
 public:
  explicit PluginLoader(std::vector<std::string> search_dirs);

  // The engine's own plugin folder: <dir of the cfsim executable>/../lib/cfsim/plugins.
  static std::string builtin_dir();
  // builtin_dir(), then `scene_paths`, then $CFSIM_PLUGIN_PATH.
  static std::vector<std::string> search_path(const std::vector<std::string>& scene_paths);

  // Loads the library of (kind, name) if needed and returns its registration. Throws InputError
  // (located at `where`) for an unknown name (listing what exists and the nearest), a library
  // that fails to load (with the loader's message), an ABI mismatch (both versions), or a library
  // that registers a name another library already registered.
  const RegisteredPlugin& require(PluginKind kind, const std::string& name, const SourceLocation& where);

  // Loads every plugin library found (for `cfsim plugins`); a failing library is reported in
  // `problems` and skipped.
  void load_all(std::vector<std::string>* problems);
  const std::deque<RegisteredPlugin>& loaded() const { return plugins_; }
  // Plugin names of a kind found on the search path (from file names; nothing is loaded).
  std::vector<std::string> available(PluginKind kind) const;
  const std::vector<std::string>& dirs() const { return dirs_; }

 private:
  void load_library(const std::string& path);
  const RegisteredPlugin* find(PluginKind kind, const std::string& name) const;

  std::vector<std::string> dirs_;
  std::vector<std::string> opened_;  // library paths already loaded
  // A deque: loading a further library must not move the registrations that require() handed out
  // (a scene keeps a pointer to each of its plugins' registration).
  std::deque<RegisteredPlugin> plugins_;
};

}  // namespace cf
