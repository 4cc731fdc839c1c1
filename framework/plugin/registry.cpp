#include "plugin/registry.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include <fmt/format.h>

namespace cf {
namespace fs = std::filesystem;
namespace {

const std::string kPrefix = "cfplugin_";

std::string file_name(PluginKind kind, const std::string& name) {
  return kPrefix + to_string(kind) + "_" + name + ".so";
}

class RecordingRegistrar final : public Registrar {
 public:
  RecordingRegistrar(std::vector<RegisteredPlugin>& all, std::string library) : all_(all), library_(std::move(library)) {}
  void add(PluginInfo info) override {
    for (const auto& p : all_)
      if (p.info.kind == info.kind && p.info.name == info.name)
        throw InputError(fmt::format("two plugins register {} '{}': {} and {}", to_string(info.kind), info.name,
                                     p.library, library_));
    for (const auto& p : added_)
      if (p.info.kind == info.kind && p.info.name == info.name)
        throw InputError(fmt::format("{} registers {} '{}' twice", library_, to_string(info.kind), info.name));
    added_.push_back({std::move(info), library_});
  }
  std::vector<RegisteredPlugin> added_;

 private:
  std::vector<RegisteredPlugin>& all_;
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
    if (const auto* p = find(kind, name)) return *p;
    throw InputError(where, fmt::format("{} does not register {} plugin '{}'", candidate.string(), to_string(kind), name));
  }
  auto names = available(kind);
  std::string list = names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", "));
  std::string near = nearest(name, names);
  throw InputError(where, fmt::format("unknown {} plugin '{}'{}; available: {} (searched {})", to_string(kind), name,
                                      near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near), list,
                                      fmt::join(dirs_, ", ")));
}

std::vector<std::string> PluginLoader::available(PluginKind kind) const {
  const std::string prefix = kPrefix + to_string(kind) + "_";
  std::vector<std::string> names;
  for (const auto& dir : dirs_) {
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      std::string f = it->path().filename().string();
      if (f.rfind(prefix, 0) == 0 && f.size() > prefix.size() + 3 && f.substr(f.size() - 3) == ".so") {
        std::string n = f.substr(prefix.size(), f.size() - prefix.size() - 3);
        if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
      }
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

void PluginLoader::load_all(std::vector<std::string>* problems) {
  for (PluginKind kind : {PluginKind::constitutive, PluginKind::contact, PluginKind::boundary})
    for (const auto& name : available(kind)) {
      try {
        require(kind, name, {});
      } catch (const InputError& e) {
        if (problems) problems->push_back(e.what());
      }
    }
}

}  // namespace cf
