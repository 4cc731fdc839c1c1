#include "scene/run_model.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "methods/dem/standing_time.hpp"
#include "methods/registry.hpp"
#include "plugin/registry.hpp"
#include "scene/param_reader.hpp"
#include "scene/yaml_cursor.hpp"

namespace cf {

const PluginInfo& ResolvedPlugin::info() const { return plugin->info; }

const ResolvedPlugin& RunModel::law(const PluginUse& use) const {
  auto it = laws_.find(&use);
  if (it == laws_.end()) throw std::out_of_range("plugin use '" + use.key_path + "' is not one of this run model's scene");
  return it->second;
}

RunModel::RunModel(Scene description, PluginLoader& loader) : scene_(std::make_shared<const Scene>(std::move(description))) {
  const Scene& scene = *scene_;
  values_ = scene.values;
  for (const PluginUse* use : scene.plugin_uses()) load(*use, loader);
  // A wall whose law is its tangential traction (murata_slip) is free slip in the viscous sums.
  for (const auto& b : scene.boundaries) {
    no_slip_.push_back(b.no_slip);
    if (!b.law || !law(*b.law).info().replaces_wall_viscosity) continue;
    if (b.no_slip && b.viscous_where)
      throw InputError(*b.viscous_where,
                       fmt::format("boundary '{}': its law '{}' is the wall's tangential traction and replaces the no-slip viscous "
                                   "coupling; write 'viscous: free_slip' or leave 'viscous' out",
                                   b.name, b.law->name));
    no_slip_.back() = false;
  }
  if (find_method(scene.method).contact_pairs) combine_pairs();
}

void RunModel::load(const PluginUse& use_ref, PluginLoader& loader) {
  const Scene& scene = *scene_;
  const PluginUse* use = &use_ref;  // compared with the scene's own uses (the clump law)
  ResolvedPlugin& loaded = laws_[use];
  const YamlContext ctx = scene.yaml_context();
  const RegisteredPlugin& rp = loader.require(use->kind, use->name, use->where);
  const PluginInfo& info = rp.info;
  loaded.plugin = &rp;
  if (use->kind == PluginKind::contact) {
    const bool link = info.contact_role == ContactRole::rigid_link;
    if (use == &scene.dem.clump_law && !link)
      throw InputError(use->where, fmt::format("clumps need a rigid-link law (such as clump); '{}' computes contact forces", use->name));
    if (use != &scene.dem.clump_law && link)
      throw InputError(use->where, fmt::format("'{}' is a rigid-link law: it links the particles of dem.clumps and computes no "
                                               "contact forces",
                                               use->name));
  }
  std::map<std::string, double> values;
  std::map<std::string, std::string> source;
  for (const auto& p : info.params)
    if (!p.required()) values[p.name] = p.default_value, source[p.name] = "default";
  if (!use->preset.empty()) {
    const Preset* preset = nullptr;
    std::vector<std::string> names;
    for (const auto& pr : info.presets) {
      names.push_back(pr.name);
      if (pr.name == use->preset) preset = &pr;
    }
    if (!preset) {
      std::string near = nearest(use->preset, names);
      throw InputError(use->preset_where,
                       fmt::format("{} '{}' has no preset '{}'{}; presets: {}", to_string(use->kind), use->name, use->preset,
                                   near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near),
                                   names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", "))));
    }
    for (const auto& [k, v] : preset->values) values[k] = v, source[k] = "preset " + preset->name;
  }
  YamlCursor c(use->params, use->key_path, &ctx);
  std::vector<std::string> declared;
  for (const auto& p : info.params) declared.push_back(p.name);
  for (const auto& key : c.keys()) {
    if (std::find(use->reserved.begin(), use->reserved.end(), key) != use->reserved.end()) continue;
    const ParamSpec* spec = nullptr;
    for (const auto& p : info.params)
      if (p.name == key) spec = &p;
    if (!spec) {
      std::vector<std::string> valid = declared;
      valid.insert(valid.end(), use->reserved.begin(), use->reserved.end());
      std::string near = nearest(key, valid);
      throw InputError(c.key_loc(key), fmt::format("unknown parameter '{}' of {} '{}'{}; its parameters: {}", key,
                                                   to_string(use->kind), use->name,
                                                   near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near),
                                                   declared.empty() ? std::string("none") : fmt::format("{}", fmt::join(declared, ", "))));
    }
    YamlCursor v = c.child(key);
    values[key] = read_param(v, *spec);
    SourceLocation l = v.loc();
    source[key] = l.line > 0 ? fmt::format("{}:{}:{}", l.file, l.line, l.column) : l.file;
  }
  for (const auto& p : info.params) {
    if (!values.count(p.name))
      throw InputError(use->where, fmt::format("{} '{}' needs parameter '{}' ({}{}, {})", to_string(use->kind), use->name,
                                               p.name, p.description, p.unit.empty() ? "" : ", " + p.unit, range_text(p)));
    // A preset's value is checked like any other.
    if (p.choices.empty() && !in_range(p, values[p.name]))
      throw InputError(use->where, fmt::format("{} must be {} (from {}), got {:g}", p.name, range_text(p), source[p.name],
                                               values[p.name]));
    values_.push_back({use->key_path + "." + p.name, values[p.name], p.unit, source[p.name]});
  }
  loaded.values = ParamValues(values);
  // Laws check relations between their parameters (a cap below η_b, say) when they are built.
  try {
    if (use->kind == PluginKind::constitutive) {
      if (!info.make_constitutive) throw std::invalid_argument("the plugin is not a constitutive law");
      loaded.constitutive = info.make_constitutive(loaded.values);
    } else if (use->kind == PluginKind::boundary) {
      if (!info.make_boundary) throw std::invalid_argument("the plugin is not a boundary law");
      info.make_boundary(loaded.values);  // checks the relations between its parameters
    } else if (use == &scene.dem.clump_law) {
      // A rigid link has nothing to build: the method merges the clumps' particles.
    } else if (!info.make_contact) {
      throw std::invalid_argument("the plugin is not a contact law");
    } else {
      // An entity's values are checked here; its contacts' laws are built by combine_pairs().
      info.make_contact(loaded.values);
    }
  } catch (const std::invalid_argument& e) {
    throw InputError(use->where, fmt::format("{} '{}': {}", to_string(use->kind), use->name, e.what()));
  }
}

// The contact law of every pair type: a material with each material (itself included) and each
// wall. Given per pair under dem.contacts, or combined from the two entities' values by each
// parameter's rule (stiffnesses in series, friction the minimum, ...).
void RunModel::combine_pairs() {
  const Scene& s = *scene_;
  const std::size_t nm = s.materials.size();
  auto entity = [&](std::size_t k) -> const PluginUse& { return k < nm ? s.materials[k].law : s.dem.walls[k - nm].law; };
  auto entity_name = [&](std::size_t k) { return k < nm ? s.materials[k].name : s.dem.walls[k - nm].name; };
  auto entity_path = [&](std::size_t k) { return k < nm ? "materials." + s.materials[k].name : "dem.walls." + s.dem.walls[k - nm].name; };
  auto index_of = [&](const std::string& n) {
    for (std::size_t k = 0; k < nm + s.dem.walls.size(); ++k)
      if (entity_name(k) == n) return k;
    return std::size_t(-1);
  };
  // A pair given several times with different laws gets them all, acting in parallel (forces
  // summed): the td-DEM's linear contact and parallel bond between two paste particles. An entry
  // with add: true acts beside the pair's combined per-entity law instead of replacing it.
  std::map<std::pair<std::size_t, std::size_t>, std::vector<const ContactPairSpec*>> given, added;
  for (const auto& c : s.dem.contacts) {
    std::size_t a = index_of(c.a), b = index_of(c.b);
    if (a >= nm && b >= nm) throw InputError(c.where, "a contact pair needs at least one material: walls do not touch walls");
    if (a > b) std::swap(a, b);
    auto& laws = (c.add ? added : given)[{a, b}];
    for (const ContactPairSpec* o : laws)
      if (o->law.name == c.law.name)
        throw InputError(c.where, fmt::format("the pair [{}, {}] is given twice with the law {} under dem.contacts", c.a, c.b, c.law.name));
    laws.push_back(&c);
  }
  pairs_.clear();
  bool bonded_by_standing_time = false;
  for (std::size_t a = 0; a < nm; ++a)
    for (std::size_t b = a; b < nm + s.dem.walls.size(); ++b) {
      DemPair pair;
      pair.material = static_cast<int>(a);
      pair.wall = b >= nm;
      pair.other = static_cast<int>(pair.wall ? b - nm : b);
      pair.label = entity_name(a) + "-" + entity_name(b);
      const std::string path = "contacts." + pair.label;
      std::vector<DemPair> laws;
      if (auto it = given.find({a, b}); it != given.end()) {
        for (const ContactPairSpec* c : it->second) {
          pair.plugin = law(c->law).plugin;
          pair.values = law(c->law).values;
          laws.push_back(pair);
        }
      } else {
        const PluginUse &ua = entity(a), &ub = entity(b);
        const SourceLocation where{s.file, 0, 0, "dem.contacts"};
        if (s.dem.per_pair)
          throw InputError(where, fmt::format("dem.combine is per_pair but the pair [{}, {}] is not under dem.contacts",
                                              entity_name(a), entity_name(b)));
        if (ua.name.empty() || ub.name.empty())
          throw InputError(ua.name.empty() ? where : ub.where,
                           fmt::format("no contact law for the pair [{}, {}]: {} names none; give it a law or the pair under "
                                       "dem.contacts",
                                       entity_name(a), entity_name(b), entity_name(ua.name.empty() ? a : b)));
        if (ua.name != ub.name)
          throw InputError(ub.where, fmt::format("{} and {} name different contact laws ({}, {}): give the pair under dem.contacts",
                                                 entity_name(a), entity_name(b), ua.name, ub.name));
        const ResolvedPlugin &la = law(ua), &lb = law(ub);
        pair.plugin = la.plugin;
        std::map<std::string, double> v;
        for (const auto& p : la.info().params) {
          const double x = la.values[p.name], y = lb.values[p.name];
          using C = ParamSpec::Combine;
          double c = x;
          std::string rule = "equal";
          switch (p.combine) {
            case C::series: c = (x + y) > 0 ? x * y / (x + y) : 0, rule = "series"; break;
            case C::min: c = std::min(x, y), rule = "min"; break;
            case C::max: c = std::max(x, y), rule = "max"; break;
            case C::mean: c = 0.5 * (x + y), rule = "mean"; break;
            case C::equal:
              if (x != y)
                throw InputError(ub.where, fmt::format("{} and {} give different {} ({:g}, {:g}); this parameter is not combined: "
                                                       "give the pair under dem.contacts",
                                                       entity_name(a), entity_name(b), p.name, x, y));
              break;
          }
          v[p.name] = c;
          values_.push_back({path + "." + p.name, c, p.unit,
                              a == b ? entity_path(a) : fmt::format("{} of {}, {}", rule, entity_path(a), entity_path(b))});
        }
        pair.values = ParamValues(v);
        laws.push_back(pair);
      }
      // Laws added beside the pair's own (add: true), e.g. a parallel bond beside the combined linear contact.
      if (auto it = added.find({a, b}); it != added.end())
        for (const ContactPairSpec* c : it->second) {
          for (const DemPair& l : laws)
            if (l.plugin == law(c->law).plugin)
              throw InputError(c->law.where, fmt::format("the pair [{}, {}] has the law {} already: add a law it does not have", c->a,
                                                         c->b, c->law.name));
          pair.plugin = law(c->law).plugin;
          pair.values = law(c->law).values;
          laws.push_back(pair);
        }
      for (DemPair& pair : laws) {
        const StandingTimeSpec& st = s.dem.standing_time;
        auto make = [&] {
          try {
            pair.law = pair.plugin->info.make_contact(pair.values);
          } catch (const std::invalid_argument& e) {
            throw InputError(SourceLocation{s.file, 0, 0, path},
                             fmt::format("contact '{}' of {}: {}", pair.plugin->info.name, pair.label, e.what()));
          }
        };
        make();
        // The standing-time model sets the stiffnesses of the bonding laws (those that make bonds).
        if (st.given && pair.law->bond_gap() >= 0) {
          // (4-27, 4-28): the law's stiffnesses are k_n0, k_s0; the bonds get k(t) = (N_f/N) Δk + k_0.
          dem::StandingTimeInputs in = st.inputs;
          for (const char* k : {"normal_stiffness", "shear_stiffness"})
            if (!pair.values.all().count(k))
              throw InputError(st.where, fmt::format("the standing-time model sets a bonding law's normal_stiffness and "
                                                     "shear_stiffness (k_n0, k_s0 of (4-27, 4-28)); '{}' has no '{}'",
                                                     pair.plugin->info.name, k));
          in.kn0 = pair.values["normal_stiffness"], in.ks0 = pair.values["shear_stiffness"];
          const dem::StandingTimeState state = dem::evaluate(in, st.time);
          std::map<std::string, double> v = pair.values.all();
          v["normal_stiffness"] = state.kn, v["shear_stiffness"] = state.ks;
          pair.values = ParamValues(v);
          for (const auto& [key, value] : {std::pair{"normal_stiffness", state.kn}, std::pair{"shear_stiffness", state.ks}}) {
            const std::string kp = (laws.size() > 1 ? path + "." + pair.plugin->info.name : path) + "." + key;
            // A combined pair has its k_0 under this path already: k(t) replaces it there.
            auto it = std::find_if(values_.begin(), values_.end(), [&](const ResolvedValue& r) { return r.path == kp; });
            if (it != values_.end()) it->value = value, it->source = "standing_time";
            else values_.push_back({kp, value, "N/m^3", "standing_time"});
          }
          pair.standing_time = true;
          bonded_by_standing_time = true;
          make();
        }
        pairs_.push_back(std::move(pair));
      }
    }
  if (s.dem.standing_time.given && !bonded_by_standing_time)
    throw InputError(s.dem.standing_time.where, "the standing-time model sets the stiffnesses of parallel bonds, but no contact "
                                                "pair uses a bonding law (such as parallel_bond): give one (its stiffnesses are "
                                                "k_n0, k_s0)");
}

}  // namespace cf
