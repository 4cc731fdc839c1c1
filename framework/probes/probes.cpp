#include "probes/probes.hpp"

#include <map>
#include <set>

#include <fmt/format.h>

#include "probes/probe_args.hpp"

namespace cf {

std::string Probe::csv() const {
  std::string s = fmt::format("{}\n", fmt::join(columns(), ","));
  for (const auto& r : rows_) s += fmt::format("{:.10g}\n", fmt::join(r, ","));
  return s;
}

std::vector<std::unique_ptr<Probe>> make_probes(const RunModel& model) {
  const Scene& scene = model.scene();
  std::vector<std::unique_ptr<Probe>> probes;
  // The scene parser has checked each type against these names.
  using Factory = std::unique_ptr<Probe> (*)(const RunModel&, const ProbeSpec&);
  static const std::map<std::string, Factory> kinds = {
      {"front", make_front_probe},           {"hydrostatic", make_hydrostatic_probe},
      {"velocity_profile", make_velocity_profile_probe}, {"motion", make_motion_probe},
      {"field_means", make_field_means_probe}, {"balance", make_balance_probe},
      {"spread", make_spread_probe},         {"impact", make_impact_probe},
      {"separation", make_separation_probe}, {"acceleration", make_acceleration_probe},
      {"conservation", make_conservation_probe}, {"bed", make_bed_probe}};
  std::set<std::string> names;
  int balances = 0;
  for (const auto& spec : scene.probes) {
    if (!names.insert(spec.name).second) throw InputError(spec.where, fmt::format("two probes are named '{}'", spec.name));
    if (spec.type == "balance") {
      // Its metrics have fixed names (outflow_mass_kg, ...): one balance per scene.
      if (balances++ > 0) throw InputError(spec.where, "a scene has at most one balance probe");
    }
    probes.push_back(kinds.at(spec.type)(model, spec));
  }
  return probes;
}

}  // namespace cf
