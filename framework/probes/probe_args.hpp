// What the probe kinds share: reading a probe's keys and values with the scene's error style, and
// the factory of each kind (make_probes() picks one by the probe's type).
#pragma once

#include <algorithm>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/errors.hpp"
#include "probes/probes.hpp"
#include "scene/param_reader.hpp"
#include "scene/yaml_cursor.hpp"

namespace cf {

// Checks a probe's keys and reads its values. A probe kind declares its numbers as plugins declare
// their parameters (ParamSpec: unit, description, default, range) and they are read by the same
// reader (read_param: "0.5 s", "15 mm/s" or plain SI, ranges checked with the plugins' message);
// words and lists are declared by name.
class ProbeArgs {
 public:
  ProbeArgs(const Scene& scene, const ProbeSpec& spec, std::vector<ParamSpec> numbers, std::vector<std::string> words,
            std::vector<std::string> lists, std::vector<std::string> word_lists = {})
      : spec_(spec), ctx_(scene.yaml_context()), numbers_(std::move(numbers)) {
    std::vector<std::string> names;
    for (const auto& p : numbers_) names.push_back(p.name);
    std::vector<std::string> all = names;
    all.insert(all.end(), words.begin(), words.end());
    all.insert(all.end(), lists.begin(), lists.end());
    all.insert(all.end(), word_lists.begin(), word_lists.end());
    // A number given with its unit is read as a word, a list of them as a list of words; they are
    // checked when they are read.
    std::vector<std::string> scalars = words, listed = word_lists;
    scalars.insert(scalars.end(), names.begin(), names.end());
    listed.insert(listed.end(), lists.begin(), lists.end());
    auto check = [&](const auto& given, const std::vector<std::string>& allowed, const char* what) {
      for (const auto& [k, v] : given) {
        if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
        bool elsewhere = std::find(all.begin(), all.end(), k) != all.end();
        std::string near = nearest(k, all);
        throw InputError(where(k), elsewhere ? fmt::format("expected {} for '{}'", what, k)
                                             : fmt::format("unknown key '{}' of a {} probe{}; valid keys: type, name, {}", k,
                                                           spec.type, near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near),
                                                           fmt::join(all, ", ")));
      }
    };
    check(spec.numbers, names, "a number");
    check(spec.words, scalars, "a word");
    check(spec.lists, lists, "a list of numbers");
    check(spec.word_lists, listed, "a list of words");
  }
  bool has(const std::string& k) const { return spec_.node[k].IsDefined(); }
  // The declared number k: as given, else its declared default (a required one is an error).
  double number(const std::string& k) const {
    const ParamSpec& p = declared(k);
    if (has(k)) return read_param(cursor().child(k), p);
    if (p.required())
      throw InputError(where(k), fmt::format("a {} probe with this reference needs '{}' ({}{})", spec_.type, k, p.description,
                                             p.unit.empty() ? "" : ", " + p.unit));
    return p.default_value;
  }
  // The same with a default that depends on the scene (the run's end, its dimension).
  double number(const std::string& k, double fallback) const { return has(k) ? read_param(cursor().child(k), declared(k)) : fallback; }
  std::string word(const std::string& k, const std::vector<std::string>& choices, const std::string& fallback) const {
    auto it = spec_.words.find(k);
    if (it == spec_.words.end()) return fallback;
    if (std::find(choices.begin(), choices.end(), it->second) == choices.end())
      throw InputError(where(k), fmt::format("'{}' is not one of {}", it->second, fmt::join(choices, ", ")));
    return it->second;
  }
  // A list of quantities in `unit`; empty when not given.
  std::vector<double> list(const std::string& k, const std::string& unit) const {
    if (!has(k)) return {};
    return cursor().child(k).list(unit, Range{});
  }
  const std::vector<std::string>& words(const std::string& k) const {
    auto it = spec_.word_lists.find(k);
    if (it == spec_.word_lists.end()) throw InputError(where(k), fmt::format("a {} probe needs '{}' (a list of names)", spec_.type, k));
    return it->second;
  }
  int axis(const std::string& k, int fallback, int dim) const {
    std::string w = word(k, dim == 3 ? std::vector<std::string>{"x", "y", "z"} : std::vector<std::string>{"x", "y"},
                         std::string(1, static_cast<char>('x' + fallback)));
    return w[0] - 'x';
  }

  // Where key `k` is written; for a key the probe lacks, the probe itself.
  SourceLocation where(const std::string& k) const {
    if (auto it = spec_.key_where.find(k); it != spec_.key_where.end()) return it->second;
    SourceLocation l = spec_.where;
    l.key_path += "." + k;
    return l;
  }

 private:
  YamlCursor cursor() const { return YamlCursor(spec_.node, spec_.key_path, &ctx_); }
  const ParamSpec& declared(const std::string& k) const {
    for (const auto& p : numbers_)
      if (p.name == k) return p;
    throw std::logic_error("probe number '" + k + "' is not declared");
  }
  const ProbeSpec& spec_;
  YamlContext ctx_;
  std::vector<ParamSpec> numbers_;
};

// SPH flows (probes/flow_probes.cpp).
std::unique_ptr<Probe> make_front_probe(const RunModel& model, const ProbeSpec& spec);
std::unique_ptr<Probe> make_hydrostatic_probe(const RunModel& model, const ProbeSpec& spec);
std::unique_ptr<Probe> make_velocity_profile_probe(const RunModel& model, const ProbeSpec& spec);
std::unique_ptr<Probe> make_motion_probe(const RunModel& model, const ProbeSpec& spec);
std::unique_ptr<Probe> make_field_means_probe(const RunModel& model, const ProbeSpec& spec);
// Workability tests (probes/workability_probes.cpp).
std::unique_ptr<Probe> make_balance_probe(const RunModel& model, const ProbeSpec& spec);
std::unique_ptr<Probe> make_spread_probe(const RunModel& model, const ProbeSpec& spec);
// DEM verification (probes/dem_probes.cpp).
std::unique_ptr<Probe> make_impact_probe(const RunModel& model, const ProbeSpec& spec);
std::unique_ptr<Probe> make_separation_probe(const RunModel& model, const ProbeSpec& spec);
std::unique_ptr<Probe> make_acceleration_probe(const RunModel& model, const ProbeSpec& spec);
std::unique_ptr<Probe> make_conservation_probe(const RunModel& model, const ProbeSpec& spec);
std::unique_ptr<Probe> make_bed_probe(const RunModel& model, const ProbeSpec& spec);

}  // namespace cf
