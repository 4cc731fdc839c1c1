#include "plugin/registry.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <set>

#include <fmt/format.h>

namespace cf {
namespace fs = std::filesystem;
namespace {

const std::string kPrefix = "cfplugin_";

std::string file_name(PluginKind kind, const std::string& name) {
  return kPrefix + to_string(kind) + "_" + name + ".so";
}

// The plugin a library's file name promises (cfplugin_<kind>_<name>.so); nullopt for other files.
std::optional<std::pair<PluginKind, std::string>> plugin_of(const std::string& file) {
  for (PluginKind kind : {PluginKind::constitutive, PluginKind::contact, PluginKind::boundary}) {
    const std::string prefix = kPrefix + to_string(kind) + "_";
    if (file.rfind(prefix, 0) == 0 && file.size() > prefix.size() + 3 && file.ends_with(".so"))
      return std::pair{kind, file.substr(prefix.size(), file.size() - prefix.size() - 3)};
  }
  return std::nullopt;
}

class RecordingRegistrar final : public Registrar {
 public:
  RecordingRegistrar(const std::deque<RegisteredPlugin>& all, std::string library) : all_(all), library_(std::move(library)) {}
  void add(PluginInfo info) override {
    for (const auto& p : all_)
      if (p.info.kind == info.kind && p.info.name == info.name)
        fail(fmt::format("two plugins register {} '{}': {} and {}", to_string(info.kind), info.name, p.library, library_));
    for (const auto& p : added_)
      if (p.info.kind == info.kind && p.info.name == info.name)
        fail(fmt::format("{} registers {} '{}' twice", library_, to_string(info.kind), info.name));
    added_.push_back({std::move(info), library_});
  }
  std::vector<RegisteredPlugin> added_;
  std::string error_;  // kept in case the library catches the exception and goes on

 private:
  [[noreturn]] void fail(const std::string& message) {
    if (error_.empty()) error_ = message;
    throw InputError(message);
  }
  const std::deque<RegisteredPlugin>& all_;
  std::string library_;
};

}  // namespace

PluginLoader::PluginLoader(std::vector<std::string> search_dirs) : dirs_(std::move(search_dirs)) {}

std::string PluginLoader::builtin_dir() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  return (exe.parent_path().parent_path() / "lib" / "cfsim" / "plugins").lexically_normal().string();
}

std::vector<std::string> PluginLoader::search_path(const std::vector<std::string>& scene_paths) {
  std::vector<std::string> dirs{builtin_dir()};
  dirs.insert(dirs.end(), scene_paths.begin(), scene_paths.end());
  if (const char* env = std::getenv("CFSIM_PLUGIN_PATH")) {
    std::string s(env);
    size_t start = 0;
    while (start <= s.size()) {
      size_t end = s.find(':', start);
      if (end == std::string::npos) end = s.size();
      if (end > start) dirs.push_back(s.substr(start, end - start));
      start = end + 1;
    }
  }
  return dirs;
}

const RegisteredPlugin* PluginLoader::find(PluginKind kind, const std::string& name) const {
  for (const auto& p : plugins_)
    if (p.info.kind == kind && p.info.name == name) return &p;
  return nullptr;
}

void PluginLoader::load_library(const std::string& path) {
  if (std::find(opened_.begin(), opened_.end(), path) != opened_.end()) return;
  // RTLD_LOCAL: a plugin's symbols stay its own, so two plugins cannot collide.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw InputError(fmt::format("cannot load plugin library {}: {}", path, dlerror()));
  auto abi = reinterpret_cast<int (*)()>(dlsym(handle, "cf_plugin_abi_version"));
  auto reg = reinterpret_cast<void (*)(Registrar&)>(dlsym(handle, "cf_register_plugins"));
  if (!abi || !reg) {
    dlclose(handle);
    throw InputError(fmt::format("{} is not a cfsim plugin: it lacks cf_plugin_abi_version() or cf_register_plugins()", path));
  }
  if (int v = abi(); v != kPluginAbiVersion) {
    dlclose(handle);
    throw InputError(fmt::format("plugin library {} was built for plugin ABI version {}, this cfsim has version {}: "
                                 "rebuild the plugin against this cfsim", path, v, kPluginAbiVersion));
  }
  RecordingRegistrar r(plugins_, path);
  reg(r);
  if (!r.error_.empty()) throw InputError(r.error_);
  // A library is taken whole or not at all: one without the plugin its file name promises adds
  // nothing, so it cannot stand in for a plugin of another library.
  const auto promised = *plugin_of(fs::path(path).filename().string());
  if (std::none_of(r.added_.begin(), r.added_.end(), [&](const RegisteredPlugin& p) {
        return p.info.kind == promised.first && p.info.name == promised.second;
      }))
    throw InputError(fmt::format("{} does not register {} plugin '{}'", path, to_string(promised.first), promised.second));
  // The handle stays open for the process: the registered factories live in the library.
  opened_.push_back(path);
  for (auto& p : r.added_) plugins_.push_back(std::move(p));
}

const RegisteredPlugin& PluginLoader::require(PluginKind kind, const std::string& name, const SourceLocation& where) {
  if (const auto* p = find(kind, name)) return *p;
  for (const auto& dir : dirs_) {
    fs::path candidate = fs::path(dir) / file_name(kind, name);
    std::error_code ec;
    if (!fs::exists(candidate, ec)) continue;
    try {
      load_library(candidate.string());
    } catch (const InputError& e) {
      throw InputError(where, e.what());
    }
    return *find(kind, name);
  }
  auto names = available(kind);
  std::string list = names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", "));
  std::string near = nearest(name, names);
  throw InputError(where, fmt::format("unknown {} plugin '{}'{}; available: {} (searched {})", to_string(kind), name,
                                      near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near), list,
                                      fmt::join(dirs_, ", ")));
}

std::vector<std::string> PluginLoader::available(PluginKind kind) const {
  std::vector<std::string> names;
  for (const auto& dir : dirs_) {
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      auto plugin = plugin_of(it->path().filename().string());
      if (plugin && plugin->first == kind && std::find(names.begin(), names.end(), plugin->second) == names.end())
        names.push_back(plugin->second);
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

void PluginLoader::load_all(std::vector<std::string>* problems) {
  // Folder by folder in search-path order, as require() looks, so that a library registering a name
  // already taken earlier on the path is the one refused. A file name found in an earlier folder
  // shadows the later file, which require() would never open either.
  std::set<std::string> seen;
  for (const auto& dir : dirs_) {
    std::vector<std::pair<PluginKind, std::string>> files;  // (kind, file name), to list by kind, then name
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      std::string f = it->path().filename().string();
      if (auto plugin = plugin_of(f)) files.emplace_back(plugin->first, f);
    }
    std::sort(files.begin(), files.end());
    for (const auto& [kind, f] : files) {
      if (!seen.insert(f).second) continue;
      try {
        load_library((fs::path(dir) / f).string());
      } catch (const InputError& e) {
        if (problems) problems->push_back(e.what());
      }
    }
  }
}

}  // namespace cf
