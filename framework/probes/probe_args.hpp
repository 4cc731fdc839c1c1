// What the probe kinds share: reading a probe's keys and values with the scene's error style, and
// the factory of each kind (make_probes() picks one by the probe's type).
#pragma once

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/errors.hpp"
#include "probes/probes.hpp"
#include "scene/yaml_cursor.hpp"

namespace cf {

// Checks a probe's keys and reads its values: numbers are quantities in the unit each read names
// ("0.5 s", "15 mm/s" or plain SI), with the scene's error style.
class ProbeArgs {
 public:
  ProbeArgs(const Scene& scene, const ProbeSpec& spec, std::vector<std::string> numbers, std::vector<std::string> words,
            std::vector<std::string> lists, std::vector<std::string> word_lists = {})
      : spec_(spec) {
    ctx_.file = scene.file;
    ctx_.overridden.insert(scene.overridden.begin(), scene.overridden.end());
    std::vector<std::string> all = numbers;
    all.insert(all.end(), words.begin(), words.end());
    all.insert(all.end(), lists.begin(), lists.end());
    all.insert(all.end(), word_lists.begin(), word_lists.end());
    // A number given with its unit is read as a word; it is checked when it is read.
    std::vector<std::string> scalars = words;
    scalars.insert(scalars.end(), numbers.begin(), numbers.end());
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
    check(spec.numbers, numbers, "a number");
    check(spec.words, scalars, "a word");
    check(spec.lists, lists, "a list of numbers");
    check(spec.word_lists, word_lists, "a list of words");
  }
  bool has(const std::string& k) const { return spec_.node[k].IsDefined(); }
  // A quantity in `unit` (its SI unit, "" for a pure number).
  double number(const std::string& k, const std::string& unit, std::optional<double> fallback = std::nullopt) const {
    if (!has(k)) {
      if (!fallback) throw InputError(where(k), fmt::format("a {} probe with this reference needs '{}'", spec_.type, k));
      return *fallback;
    }
    return cursor().child(k).quantity(unit, Range{});
  }
  std::string word(const std::string& k, const std::vector<std::string>& choices, const std::string& fallback) const {
    auto it = spec_.words.find(k);
    if (it == spec_.words.end()) return fallback;
    if (std::find(choices.begin(), choices.end(), it->second) == choices.end())
      throw InputError(where(k), fmt::format("'{}' is not one of {}", it->second, fmt::join(choices, ", ")));
    return it->second;
  }
  std::vector<double> list(const std::string& k, const std::string& unit) const {
    if (!spec_.lists.count(k)) return {};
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
  const ProbeSpec& spec_;
  YamlContext ctx_;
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
