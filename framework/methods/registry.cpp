#include "methods/registry.hpp"

#include <stdexcept>

#include "methods/dem/dem.hpp"
#include "methods/dem/dem_section.hpp"
#include "methods/sph/sph.hpp"
#include "methods/sph/sph_section.hpp"

namespace cf {

const std::vector<MethodEntry>& method_registry() {
  static const std::vector<MethodEntry> entries = {
      {"sph", "smoothed particle hydrodynamics: the paste or mortar as a free-surface viscoplastic fluid", false,
       parse_sph_section, nullptr, make_sph},
      {"dem", "discrete elements: spheres or discs with contacts, bonds and rigid clumps", true, parse_dem_section,
       parse_dem_region, make_dem},
  };
  return entries;
}

std::vector<std::string> method_names() {
  std::vector<std::string> names;
  for (const auto& e : method_registry()) names.push_back(e.name);
  return names;
}

const MethodEntry& find_method(const std::string& name) {
  for (const auto& e : method_registry())
    if (e.name == name) return e;
  throw std::out_of_range("no method '" + name + "'");
}

}  // namespace cf
