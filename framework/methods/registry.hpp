// The particle methods a scene can name with `method:`, looked up by name.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "methods/method.hpp"
#include "scene/run_model.hpp"
#include "scene/yaml_cursor.hpp"

namespace cf {

struct MethodEntry {
  std::string name;     // the scene's `method:` (also the name of its own section, `sph:`, `dem:`)
  std::string summary;  // for --help
  // Whether its materials and walls take contact laws, combined into the law of every pair type
  // (RunModel::dem_pairs()).
  bool contact_pairs = false;
  // Reads the method's own section (`sph:`, `dem:`) of the file's top level into the scene; called
  // once the materials, boundaries and regions are read.
  void (*parse_section)(const YamlCursor& top, Scene& scene) = nullptr;
  // The method's keys of one region (nullptr: none beyond the common ones).
  void (*parse_region)(const YamlCursor& region, RegionSpec& spec, const Scene& scene) = nullptr;
  std::unique_ptr<Method> (*make)(const RunModel& model) = nullptr;
};

const std::vector<MethodEntry>& method_registry();
std::vector<std::string> method_names();
// The entry of `name`; throws std::out_of_range for a name the registry lacks (the scene parser has
// refused it already, with the names it knows).
const MethodEntry& find_method(const std::string& name);

}  // namespace cf
