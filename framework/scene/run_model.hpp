// The run model: what a validated scene description becomes once its plugins are loaded. The
// description (Scene) is immutable from here on: the model holds it as const and keeps beside it
// what resolving it produced: each plugin use's checked values and law object, the walls' viscous
// coupling as the laws decide it, the DEM's law of every pair type, and every resolved value with
// its source. Methods and probes are built from a const RunModel.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "plugin/plugin_api.hpp"
#include "scene/scene.hpp"

namespace cf {

class PluginLoader;
struct RegisteredPlugin;

// One plugin use of the scene, loaded: its plugin, its values (SI, defaults and preset applied,
// ranges checked) and, for a constitutive law, the law object (stateless: its state is in particle
// fields, so one object serves every batch). A boundary law keeps what prepare() tells it: each
// method builds its own from the values (info().make_boundary).
struct ResolvedPlugin {
  const RegisteredPlugin* plugin = nullptr;
  ParamValues values;
  std::shared_ptr<const ConstitutiveLaw> constitutive;
  const PluginInfo& info() const;
};

// DEM: the contact law of one pair type, combined from its entities or given per pair.
struct DemPair {
  int material = -1;
  int other = -1;  // a material or a wall
  bool wall = false;
  std::string label;  // "grains-grains", "grains-floor"
  const RegisteredPlugin* plugin = nullptr;
  ParamValues values;
  std::shared_ptr<ContactLaw> law;
  // A bonding law whose stiffnesses the standing-time model set (k(t) of (4-27, 4-28)).
  bool standing_time = false;
};

class RunModel {
 public:
  // Loads the plugins the scene names (only those), checks their parameters, builds their laws
  // and, for a DEM scene, the law of every pair type. Errors are InputErrors located in the scene.
  RunModel(Scene description, PluginLoader& loader);

  const Scene& scene() const { return *scene_; }
  // The loaded form of one of this scene's plugin uses.
  const ResolvedPlugin& law(const PluginUse& use) const;
  const ResolvedPlugin& material_law(std::size_t material) const { return law(scene_->materials[material].law); }
  // nullptr for a boundary that names no law.
  const ResolvedPlugin* boundary_law(std::size_t boundary) const {
    const auto& use = scene_->boundaries[boundary].law;
    return use ? &law(*use) : nullptr;
  }
  // Whether boundary b couples its wall's velocity into the viscous sums: the scene's `viscous:`,
  // unless the boundary's law is itself the wall's tangential traction (then free slip).
  bool no_slip(std::size_t boundary) const { return no_slip_[boundary]; }
  const std::vector<DemPair>& dem_pairs() const { return pairs_; }
  // Every resolved number with its source: the scene's and the plugins' parameters.
  const std::vector<ResolvedValue>& values() const { return values_; }

 private:
  void load(const PluginUse& use, PluginLoader& loader);
  void combine_pairs();

  std::shared_ptr<const Scene> scene_;  // shared, so that copies of the model keep the laws' keys valid
  std::map<const PluginUse*, ResolvedPlugin> laws_;
  std::vector<bool> no_slip_;
  std::vector<DemPair> pairs_;
  std::vector<ResolvedValue> values_;
};

}  // namespace cf
