// The cfsim command: run, validate and explain scenes; list plugins.
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "app/simulation.hpp"
#include "app/wait_policy.hpp"
#include "core/errors.hpp"
#include "core/log.hpp"
#include "methods/registry.hpp"
#include "plugin/registry.hpp"
#include "scene/param_reader.hpp"
#include "scene/yaml_cursor.hpp"
#include "version.hpp"

namespace {

std::string default_str(const cf::ParamSpec& p) {
  if (!p.choices.empty()) return p.required() ? "required" : p.choices[static_cast<size_t>(p.default_value)];
  return p.required() ? "required" : fmt::format("{:g}", p.default_value);
}

void print_plugin(const cf::RegisteredPlugin& rp, bool full) {
  const auto& i = rp.info;
  std::cout << fmt::format("{} {} (version {}) — {}\n  library: {}\n", cf::to_string(i.kind), i.name, i.version, i.summary, rp.library);
  if (full && !i.formula.empty()) std::cout << "  law: " << i.formula << "\n";
  for (const auto& p : i.params) {
    std::string range = p.choices.empty() ? cf::range_text(p)
                                          : fmt::format("one of {}", fmt::join(p.choices, ", "));
    std::cout << fmt::format("    {:<20} {:<8} default {:<10} {:<18} {}\n", p.name, p.unit.empty() ? "-" : p.unit,
                             default_str(p), range, p.description);
  }
  if (full) {
    for (const auto& f : i.fields)
      std::cout << fmt::format("  state field {}.{} ({} component{}): {}\n", i.name, f.name, f.components, f.components > 1 ? "s" : "",
                               f.description);
    for (const auto& pr : i.presets) {
      std::cout << fmt::format("  preset {}: {}\n", pr.name, pr.description);
      for (const auto& [k, v] : pr.values) std::cout << fmt::format("      {} = {:g}\n", k, v);
    }
    for (const auto& [check, why] : i.conformance_exemptions) std::cout << fmt::format("  exempt from '{}': {}\n", check, why);
  }
}

int plugins_command(const std::string& name) {
  cf::PluginLoader loader(cf::PluginLoader::search_path({}));
  std::vector<std::string> problems;
  loader.load_all(&problems);
  for (const auto& p : problems) std::cerr << "warning: " << p << "\n";
  bool found = false;
  for (const auto& rp : loader.loaded()) {
    if (!name.empty() && rp.info.name != name) continue;
    print_plugin(rp, !name.empty());
    found = true;
  }
  if (!name.empty() && !found) {
    std::vector<std::string> names;
    for (const auto& rp : loader.loaded()) names.push_back(rp.info.name);
    std::string near = cf::nearest(name, names);
    std::cerr << fmt::format("cfsim: no plugin '{}'{}; available: {}\n", name, near.empty() ? "" : " (did you mean '" + near + "'?)",
                             fmt::join(names, ", "));
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cf::choose_openmp_wait_policy(argv);
  std::string description = "cfsim — particle simulation of fresh concrete and mortar. Methods (a scene's `method:`):";
  for (const auto& m : cf::method_registry()) description += fmt::format("\n  {}: {}", m.name, m.summary);
  CLI::App app{description, "cfsim"};
  app.set_version_flag("--version", std::string(cf::kVersion) + " (" + cf::kGitRevision + ")");
  app.require_subcommand(1);

  cf::RunOptions opts;
  std::string scene, resume_dir, plugin_name, log_level;
  bool explain = false, verbose = false;

  auto* run = app.add_subcommand("run", "run a scene");
  run->add_option("scene", scene, "scene YAML file");
  run->add_option("-o,--output", opts.out_dir, "output folder")->capture_default_str();
  run->add_option("--threads", opts.threads, "OpenMP threads (default: all cores; 1 in deterministic mode)");
  run->add_option("--set", opts.overrides, "override a scene value, KEY.PATH=VALUE (repeatable)");
  run->add_option("--variant", opts.variant, "apply one of the scene's variants (e.g. quick) before --set");
  run->add_option("--resume", resume_dir, "continue the run whose checkpoint is in this folder");
  run->add_flag("--explain", explain, "print the plugins, fields, bytes per particle and resolved values, then stop");
  run->add_flag("-q,--quiet", opts.quiet, "no progress line; only warnings and errors on the terminal (--log-level warning)");
  run->add_flag("-v,--verbose", verbose, "debug messages too (--log-level debug)");
  run->add_option("--log-level", log_level, "terminal log level: trace, debug, info (default), warning, error, off; the "
                                            "output folder's cfsim.log records info and above, or more when this asks for more");

  auto* validate = app.add_subcommand("validate", "check a scene without running it");
  validate->add_option("scene", scene, "scene YAML file")->required();
  validate->add_option("--set", opts.overrides, "override a scene value, KEY.PATH=VALUE");
  validate->add_option("--variant", opts.variant, "apply one of the scene's variants before --set");

  auto* plugins = app.add_subcommand("plugins", "list the available plugins, or show one");
  plugins->add_option("name", plugin_name, "plugin name");

  CLI11_PARSE(app, argc, argv);
  try {
    if (!log_level.empty()) {
      try {
        cf::set_log_level(cf::parse_log_level(log_level));
      } catch (const std::invalid_argument& e) {
        throw cf::InputError(std::string("--log-level: ") + e.what());
      }
    }
    else if (verbose) cf::set_log_level(spdlog::level::debug);
    else if (opts.quiet) cf::set_log_level(spdlog::level::warn);
    if (*plugins) return plugins_command(plugin_name);
    if (*validate) {
      cf::validate_scene(scene, opts.overrides, opts.variant);
      std::cout << scene << ": valid\n";
      return 0;
    }
    if (!resume_dir.empty()) {
      if (!scene.empty()) throw cf::InputError("give either a scene or --resume DIR, not both");
      return cf::resume_run(resume_dir, opts);
    }
    if (scene.empty()) throw cf::InputError("run: name a scene file (or --resume DIR)");
    if (explain) {
      cf::explain_scene(scene, opts.overrides, std::cout, opts.variant);
      return 0;
    }
    return cf::run_scene(scene, opts);
  } catch (const cf::InputError& e) {
    std::cerr << "cfsim: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cfsim: internal error: " << e.what() << "\n";
    return 1;
  }
}
