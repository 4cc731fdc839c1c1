#include "scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "plugin/registry.hpp"
#include "scene/yaml_cursor.hpp"

namespace cf {
namespace {

const std::vector<std::string> kTopKeys = {"name",      "description", "method", "dimension", "domain", "gravity",
                                           "plugin_paths", "sph",      "dem",       "materials", "boundaries", "regions", "time",
                                           "output",    "probes",      "run",       "variants", "settle"};
const std::vector<std::string> kShapeKeys = {"box", "cylinder", "cone", "polygon", "plane", "walls"};

// Sets `value` at the dotted key path in the YAML tree (list elements by index, missing map keys
// created); `where` locates the assignment in errors.
void assign_at_path(YAML::Node root, const std::string& path, const YAML::Node& value, const SourceLocation& where) {
  auto fail = [&](const std::string& message) {
    SourceLocation l = where;
    l.key_path = path;
    throw InputError(l, message);
  };
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  if (path.empty() || path.back() == '.' || std::find(parts.begin(), parts.end(), "") != parts.end())
    fail("expected KEY.PATH=VALUE with no empty key between the dots");
  auto index = [&](const YAML::Node& list, const std::string& part) {
    char* end = nullptr;
    unsigned long idx = std::strtoul(part.c_str(), &end, 10);
    if (*end != '\0' || idx >= list.size()) fail(fmt::format("'{}' is not an index of the list", part));
    return idx;
  };
  YAML::Node cur = root;
  for (size_t k = 0; k + 1 < parts.size(); ++k) {
    YAML::Node next;
    if (cur.IsScalar())
      fail(fmt::format("'{}' is a single value, it has no key '{}'", fmt::join(parts.begin(), parts.begin() + k, "."), parts[k]));
    if (cur.IsSequence()) {
      next.reset(cur[index(cur, parts[k])]);
    } else {
      if (!cur[parts[k]].IsDefined()) cur[parts[k]] = YAML::Node(YAML::NodeType::Map);
      next.reset(cur[parts[k]]);
    }
    cur.reset(next);
  }
  if (cur.IsScalar())
    fail(fmt::format("'{}' is a single value, it has no key '{}'", fmt::join(parts.begin(), parts.end() - 1, "."), parts.back()));
  if (cur.IsSequence()) cur[index(cur, parts.back())] = value;
  else cur[parts.back()] = value;
}

// Applies "a.b.c=value" to the YAML tree; "material." is accepted for "materials.".
std::string apply_override(YAML::Node root, const std::string& assignment) {
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(SourceLocation{"--set", 0, 0, assignment}, "expected KEY.PATH=VALUE");
  std::string path = assignment.substr(0, eq);
  if (path.rfind("material.", 0) == 0) path = "materials." + path.substr(9);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw InputError(SourceLocation{"--set", 0, 0, path}, std::string("value is not valid YAML: ") + e.msg);
  }
  assign_at_path(root, path, value, SourceLocation{"--set", 0, 0, path});
  return path;
}

SourceLocation mark_location(const std::string& file, const YAML::Mark& m, const std::string& key_path) {
  SourceLocation l{file, 0, 0, key_path};
  if (m.line >= 0) l.line = m.line + 1, l.column = m.column + 1;
  return l;
}

// `variants:` names sets of KEY.PATH: value that a run selects with --variant NAME; they apply like
// --set (before it), so a coarse quick case lives in the file of the full one. The block is removed
// from the tree: the resolved scene (checkpoints, scene.yaml) is the variant itself. Returns the
// key paths the variant set, with where each was given.
std::map<std::string, SourceLocation> apply_variant(YAML::Node root, const std::string& file, const std::string& variant) {
  std::map<std::string, SourceLocation> set;
  if (!root.IsMap()) return set;
  const YAML::Node variants = root["variants"];
  if (!variants.IsDefined() || variants.IsNull()) {
    if (!variant.empty())
      throw InputError(SourceLocation{"--variant", 0, 0, variant}, fmt::format("{} defines no variants", file));
    return set;
  }
  if (!variants.IsMap())
    throw InputError(mark_location(file, variants.Mark(), "variants"),
                     "expected a mapping of variant names, each a mapping of KEY.PATH: value");
  std::vector<std::string> names;
  for (auto it = variants.begin(); it != variants.end(); ++it) {
    const std::string name = it->first.Scalar();
    if (!it->second.IsMap())
      throw InputError(mark_location(file, it->second.Mark(), "variants." + name),
                       "a variant is a mapping of KEY.PATH: value (e.g. sph.spacing: 0.01)");
    names.push_back(name);
  }
  if (!variant.empty()) {
    if (std::find(names.begin(), names.end(), variant) == names.end())
      throw InputError(SourceLocation{"--variant", 0, 0, variant},
                       fmt::format("{} has no variant '{}'; its variants: {}", file, variant, fmt::join(names, ", ")));
    for (auto it = variants[variant].begin(); it != variants[variant].end(); ++it) {
      std::string path = it->first.Scalar();
      if (path.rfind("material.", 0) == 0) path = "materials." + path.substr(9);
      if (path == "variants" || path.rfind("variants.", 0) == 0)
        throw InputError(mark_location(file, it->first.Mark(), "variants." + variant + "." + path), "a variant cannot change the variants");
      SourceLocation where = mark_location(file, it->first.Mark(), "variants." + variant + "." + path);
      assign_at_path(root, path, it->second, where);
      set[path] = where;
    }
  }
  root.remove("variants");
  return set;
}

std::shared_ptr<Shape> parse_shape(const YamlCursor& region, const std::string& key, int dim, bool wall = false) {
  YamlCursor c = region.child(key);
  if (key == "box") {
    c.allow_keys({"min", "max"});
    Vec3 lo = c.vector("min", "m", dim), hi = c.vector("max", "m", dim);
    for (int a = 0; a < dim; ++a)
      if (!(hi[a] > lo[a])) c.child("max").fail(fmt::format("max must exceed min on every axis (axis {})", a));
    return make_box(dim, lo, hi);
  }
  if (key == "cylinder" || key == "cone") {
    const bool cone = key == "cone";
    std::vector<std::string> keys = {"base", "axis", "height"};
    for (const char* k : cone ? std::vector<const char*>{"base_radius", "top_radius"} : std::vector<const char*>{"radius"}) keys.push_back(k);
    if (wall) keys.push_back("open");
    else if (c.has("open")) c.child("open").fail("an open surface has no inside to fill: 'open' is for walls (dem.walls)");
    c.allow_keys(keys);
    Vec3 base = c.vector("base", "m", dim), axis = c.vector("axis", "", dim);
    double h = c.quantity("height", "m", Range::positive());
    double rb = c.quantity(cone ? "base_radius" : "radius", "m", cone ? Range::non_negative() : Range::positive());
    double rt = cone ? c.quantity("top_radius", "m", Range::non_negative()) : rb;
    if (rb == 0 && rt == 0) c.fail("the two radii cannot both be 0");
    if (axis[0] == 0 && axis[1] == 0 && axis[2] == 0) c.child("axis").fail("the axis must not be zero");
    return make_frustum(dim, base, axis, h, rb, rt, wall && c.boolean("open", false));
  }
  if (key == "plane") {
    c.allow_keys({"point", "normal", "extent"});
    Vec3 p = c.vector("point", "m", dim), n = c.vector("normal", "", dim);
    if (n[0] == 0 && n[1] == 0 && n[2] == 0) c.child("normal").fail("the normal must not be zero");
    return make_plane(dim, p, n, c.quantity("extent", "m", Range::positive(), 1.0));
  }
  if (key == "polygon") {
    if (dim != 2) c.fail("a polygon is a 2D shape; use it with dimension: 2");
    c.allow_keys({"vertices"});
    YamlCursor v = c.child("vertices");
    v.expect_sequence();
    if (v.size() < 3) v.fail("a polygon needs at least 3 vertices");
    std::vector<std::array<double, 2>> pts;
    for (size_t i = 0; i < v.size(); ++i) {
      std::vector<double> xy = v.element(i).list("m", Range{});
      if (xy.size() != 2) v.element(i).fail("expected [x, y]");
      pts.push_back({xy[0], xy[1]});
    }
    return make_polygon(std::move(pts));
  }
  c.fail("unknown shape");
}

VelocityProgram parse_motion(const YamlCursor& c, int dim) {
  VelocityProgram prog;
  c.expect_sequence();
  double last = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    YamlCursor seg = c.element(i);
    seg.allow_keys({"until", "velocity"});
    double until = seg.quantity("until", "s", Range::positive());
    if (until <= last) seg.child("until").fail(fmt::format("segments must end in increasing time (previous ends at {:g} s)", last));
    prog.until.push_back(until);
    prog.velocity.push_back(seg.vector("velocity", "m/s", dim));
    last = until;
  }
  return prog;
}

PluginUse plugin_use(const YamlCursor& c, PluginKind kind, const std::vector<std::string>& reserved) {
  PluginUse use;
  use.kind = kind;
  use.key_path = c.path();
  if (!c.has("law"))
    throw InputError(c.key_loc("law"), fmt::format("missing key: the name of the {} law (a plugin; `cfsim plugins` lists them)",
                                                   to_string(kind)));
  use.name = c.text("law");
  use.where = c.key_loc("law");
  use.where.key_path = c.path() + ".law";
  use.params = c.node();
  use.reserved = reserved;
  if (c.has("preset")) {
    use.preset = c.text("preset");
    use.preset_where = c.child("preset").loc();
  }
  return use;
}

ProbeSpec parse_probe(const YamlCursor& c) {
  ProbeSpec p;
  p.where = c.loc();
  p.type = c.word("type", {"front", "hydrostatic", "velocity_profile", "field_means", "motion", "balance", "spread",
                               "impact", "separation", "acceleration", "conservation", "bed"});
  p.name = c.text("name", p.type);
  for (const auto& k : c.keys()) {
    if (k == "type" || k == "name") continue;
    p.key_where[k] = c.key_loc(k);
    YamlCursor v = c.child(k);
    if (v.is_sequence()) {
      // A list of words where any element is not a number (field names); numbers otherwise.
      bool words = false;
      for (const auto& e : v.node()) {
        char* end = nullptr;
        const std::string s = e.IsScalar() ? e.Scalar() : std::string();
        std::strtod(s.c_str(), &end);
        words |= e.IsScalar() && (end == s.c_str() || *end != '\0');
      }
      if (words) {
        for (const auto& e : v.node()) {
          if (!e.IsScalar()) v.fail("expected a list of words or a list of numbers");
          p.word_lists[k].push_back(e.Scalar());
        }
      } else {
        p.lists[k] = v.list("", Range{});
      }
    } else if (!v.node().IsScalar()) {
      v.fail("expected a number, a word or a list");
    } else {
      char* end = nullptr;
      const std::string s = v.node().Scalar();
      double d = std::strtod(s.c_str(), &end);
      if (end != s.c_str() && *end == '\0') p.numbers[k] = d;
      else p.words[k] = s;
    }
  }
  return p;
}

void parse_dem_points(const YamlCursor& r, RegionSpec& spec, int dim, const std::string& file);

// The particles of a DEM region: radius, and a lattice or given centres.
void parse_dem_region(const YamlCursor& r, RegionSpec& spec, int dim, const std::string& file) {
  parse_dem_points(r, spec, dim, file);
  if (spec.point_radii_given) {
    if (r.has("radius")) r.child("radius").fail("the points file gives each particle's radius: drop radius");
    spec.radius_min = *std::min_element(spec.point_radii.begin(), spec.point_radii.end());
    spec.radius_max = *std::max_element(spec.point_radii.begin(), spec.point_radii.end());
  } else if (YamlCursor rad = r.child("radius"); rad.is_map()) {
    rad.allow_keys({"min", "max"});
    spec.radius_min = rad.quantity("min", "m", Range::positive());
    spec.radius_max = rad.quantity("max", "m", Range::positive());
    if (spec.radius_max < spec.radius_min) rad.child("max").fail("max must be at least min");
  } else {
    spec.radius_min = spec.radius_max = r.quantity("radius", "m", Range::positive());
  }
  spec.spacing = r.quantity("spacing", "m", Range::non_negative(), 0.0);
  if (spec.spacing > 0 && spec.spacing < 2 * spec.radius_max)
    r.child("spacing").fail(fmt::format("spacing must be at least the largest diameter, {:g} m, or the particles start overlapping",
                                        2 * spec.radius_max));
  spec.jitter = r.quantity("jitter", "m", Range::non_negative(), 0.0);
  if (r.has("angular_velocity")) spec.angular_velocity = r.vector("angular_velocity", "1/s", dim == 3 ? 3 : 1);
}

// Given centres: a list, or a file of "x y [z] [r]" lines.
void parse_dem_points(const YamlCursor& r, RegionSpec& spec, int dim, const std::string& file) {
  if (!r.has("points")) return;
  spec.has_points = true;
  YamlCursor pts = r.child("points");
  if (pts.is_sequence()) {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      std::vector<double> v = pts.element(i).list("m", Range{});
      if (static_cast<int>(v.size()) != dim) pts.element(i).fail(fmt::format("expected a list of {} coordinates", dim));
      spec.points.push_back({v[0], v[1], dim == 3 ? v[2] : 0});
    }
  } else {
    // A file of centres, one "x y [z]" per line, relative to the scene file.
    std::string name = r.text("points");
    const std::string base = file.find('/') == std::string::npos ? "." : file.substr(0, file.rfind('/'));
    if (name.empty() || name[0] != '/') name = base + "/" + name;
    std::ifstream in(name);
    if (!in) pts.fail(fmt::format("cannot read the points file {}", name));
    std::string line;
    for (int ln = 1; std::getline(in, line); ++ln) {
      std::istringstream ls(line);
      Vec3 x{0, 0, 0};
      int got = 0;
      while (got < dim && ls >> x[got]) ++got;
      if (got == 0 && line.find_first_not_of(" \t\r") == std::string::npos) continue;
      if (got != dim) throw InputError(SourceLocation{name, ln, 1, pts.path()}, fmt::format("expected {} coordinates (m)", dim));
      // An optional radius after the coordinates (a bed written by output.points): on every line or none.
      double radius = 0;
      const bool has_radius = static_cast<bool>(ls >> radius);
      if (spec.points.empty()) spec.point_radii_given = has_radius;
      if (has_radius != spec.point_radii_given)
        throw InputError(SourceLocation{name, ln, 1, pts.path()},
                         fmt::format("expected {} coordinates{} (m), as on the first line", dim, spec.point_radii_given ? " and a radius" : ""));
      if (has_radius && !(radius > 0)) throw InputError(SourceLocation{name, ln, 1, pts.path()}, fmt::format("radius must be > 0 m, got {:g}", radius));
      if (has_radius) spec.point_radii.push_back(radius);
      spec.points.push_back(x);
    }
  }
  if (spec.points.empty()) pts.fail("the region has no points");
}

// dem.standing_time: a named mortar (Table 4.3) with key-by-key overrides; without a preset every
// input is given. Temperatures are read in kelvin (SI, "22 degC" converts) and kept in °C, as the
// formulas take them.
void parse_standing_time(const YamlCursor& st, Scene& s) {
  StandingTimeSpec& spec = s.dem.standing_time;
  st.expect_map();
  st.allow_keys({"preset", "time", "temperature", "activation_energy", "setting_time", "water_binder", "number_concentration",
                 "water_viscosity", "clock_origin", "bond_stiffness_growth", "bond_stiffness_growth_scale", "clump_size",
                 "clump_gap", "bond_placement", "floc_size"});
  spec.given = true;
  spec.where = st.loc();
  const dem::MortarPreset* preset = nullptr;
  if (st.has("preset")) {
    spec.preset = st.text("preset");
    try {
      preset = &dem::mortar_preset(spec.preset);
    } catch (const InputError& e) {
      st.child("preset").fail(e.what());
    }
    spec.inputs = preset->inputs;
  }
  // A key given wins; else the preset's value (recorded with the preset as its source); else, for
  // the mortar's inputs, the key is required.
  auto input = [&](const YamlCursor& c, const std::string& key, const std::string& unit, const Range& range, double from_preset) {
    if (c.has(key) || !preset) return c.quantity(key, unit, range);
    s.values.push_back({c.path() + "." + key, from_preset, unit, "preset " + preset->name});
    return from_preset;
  };
  dem::StandingTimeInputs& in = spec.inputs;
  spec.time = st.quantity("time", "s", Range::non_negative());
  in.temperature_c = input(st, "temperature", "K", Range::positive(), in.temperature_c + 273.15) - 273.15;
  if (st.has("activation_energy") && st.child("activation_energy").is_map()) {
    // E from the binder by (4-15) with the corrected admixture factor (4-16).
    YamlCursor ae = st.child("activation_energy");
    ae.allow_keys({"c3a", "c4af", "blaine", "fly_ash", "fly_ash_cao", "slag"});
    const Range fraction = Range::closed(0, 1);
    const double f_e = dem::admixture_factor(ae.quantity("fly_ash", "", fraction, 0.0), ae.quantity("fly_ash_cao", "", fraction, 0.0),
                                             ae.quantity("slag", "", fraction, 0.0));
    if (f_e <= 0) ae.fail(fmt::format("the admixture factor f_e of (4-16) is {:g}; it must be > 0", f_e));
    in.activation_energy = dem::activation_energy(f_e, ae.quantity("c3a", "", {0, 1, false, true}),
                                                  ae.quantity("c4af", "", {0, 1, false, true}),
                                                  ae.quantity("blaine", "m^2/kg", Range::positive()));
    s.values.push_back({ae.path(), in.activation_energy, "J/mol", "derived (4-15, 4-16)"});
  } else {
    in.activation_energy = input(st, "activation_energy", "J/mol", Range::non_negative(), in.activation_energy);
  }
  in.setting_time = input(st, "setting_time", "s", Range::positive(), in.setting_time);
  in.water_binder = input(st, "water_binder", "", Range::positive(), in.water_binder);
  in.number_concentration = input(st, "number_concentration", "1/m^3", Range::positive(), in.number_concentration);
  in.water_viscosity = input(st, "water_viscosity", "Pa.s", Range::positive(), in.water_viscosity);
  in.clock_origin = st.quantity("clock_origin", "s", Range::non_negative(), preset ? in.clock_origin : 0.0);
  // The scale carries a calibrated unit factor of the bond tables (docs/calibration_dem.md) onto
  // the preset's growth, so that a case switching the preset keeps the calibration.
  // A growth given outright is the growth used (and explained); only the preset's is scaled.
  if (st.has("bond_stiffness_growth_scale") && (st.has("bond_stiffness_growth") || !preset))
    st.child("bond_stiffness_growth_scale")
        .fail("scales a preset's bond_stiffness_growth; where the growth is written out, write the scaled values instead");
  const double growth_scale = st.quantity("bond_stiffness_growth_scale", "", Range::positive(), 1.0);
  if (st.has("bond_stiffness_growth") || !preset) {
    YamlCursor g = st.child("bond_stiffness_growth");
    g.expect_map();
    g.allow_keys({"normal", "shear"});
    in.dkn = g.quantity("normal", "N/m^3", Range::non_negative(), preset ? std::optional<double>(in.dkn) : std::nullopt);
    in.dks = g.quantity("shear", "N/m^3", Range::non_negative(), preset ? std::optional<double>(in.dks) : std::nullopt);
  } else {
    in.dkn *= growth_scale;
    in.dks *= growth_scale;
    const std::string source = "preset " + preset->name + (growth_scale != 1.0 ? fmt::format(" x {:g}", growth_scale) : "");
    s.values.push_back({st.path() + ".bond_stiffness_growth.normal", in.dkn, "N/m^3", source});
    s.values.push_back({st.path() + ".bond_stiffness_growth.shear", in.dks, "N/m^3", source});
  }
  auto group_size = [&](const std::string& key, const std::string& what, const std::string& single) {
    YamlCursor cs = st.child(key);
    double v = 0;
    if (!cs.node().IsScalar() || !(std::istringstream(cs.node().Scalar()) >> v) || v != std::floor(v))
      cs.fail(fmt::format("expected a whole number of particles per {}", what));
    if (v < 2) cs.fail(fmt::format("a {} links at least two particles, got {} {}; {}", what, key, cs.node().Scalar(), single));
    return static_cast<std::size_t>(v);
  };
  if (st.has("clump_size")) spec.clump_size = group_size("clump_size", "clump", "a clump of one particle is a plain particle");
  spec.clump_gap = st.quantity("clump_gap", "m", Range::non_negative(), 0.0);
  const std::string placement = st.word("bond_placement", {"free_pairs", "across_clumps", "flocculated"}, "free_pairs");
  using Placement = StandingTimeSpec::BondPlacement;
  spec.bond_placement = placement == "flocculated" ? Placement::flocculated
                        : placement == "across_clumps" ? Placement::across_clumps
                                                       : Placement::free_pairs;
  if (st.has("floc_size")) {
    if (spec.bond_placement != Placement::flocculated)
      st.child("floc_size").fail(fmt::format("floc_size sizes the flocs of bond_placement: flocculated; with {} there are none", placement));
    spec.floc_size = group_size("floc_size", "floc", "a flocculated particle is bonded to flocculated neighbours");
  } else {
    spec.floc_size = spec.clump_size;  // the source gives no floc size; the clumps' is the one size it states
  }
}

void parse_dem(const YamlCursor& d, Scene& s, int dim) {
  d.allow_keys({"safety_factor", "skin", "damping", "combine", "max_contacts", "walls", "contacts", "clumps", "standing_time"});
  s.dem.safety_factor = d.quantity("safety_factor", "", {0, 1, false, true}, 0.2);
  s.dem.skin = d.quantity("skin", "m", Range::non_negative(), 0.0);
  s.dem.damping = d.quantity("damping", "", {0, 1, true, false}, 0.0);
  s.dem.per_pair = d.word("combine", {"series_min", "per_pair"}, "series_min") == "per_pair";
  s.dem.max_contacts = static_cast<int>(d.integer("max_contacts", Range::closed(1, 32), 0));
  std::vector<std::string> names;
  for (const auto& m : s.materials) names.push_back(m.name);
  if (d.has("walls")) {
    YamlCursor ws = d.child("walls");
    ws.expect_map();
    for (const auto& name : ws.keys()) {
      YamlCursor w = ws.child(name);
      w.expect_map();
      if (std::find(names.begin(), names.end(), name) != names.end())
        w.fail(fmt::format("'{}' names a material already; walls and materials need distinct names", name));
      WallSpec spec;
      spec.name = name;
      spec.where = w.loc();
      std::vector<std::string> shapes;
      for (const auto& k : kShapeKeys)
        if (k != "walls" && w.has(k)) shapes.push_back(k);
      if (shapes.size() != 1) w.fail("a wall has exactly one shape: box, cylinder, cone, polygon or plane");
      spec.shape = parse_shape(w, shapes[0], dim, true);
      spec.inside = w.word("side", {"outside", "inside"}, "outside") == "inside";
      if (spec.inside && w.child(shapes[0]).has("open") && w.child(shapes[0]).boolean("open"))
        w.child("side").fail("an open surface holds particles on both sides: drop 'side' (or close the shape for side: inside)");
      if (w.has("motion")) spec.motion = parse_motion(w.child("motion"), dim);
      // A wall that is removed at a given time (a plug pulled out of an outlet, a gate that vanishes).
      if (w.has("active_until")) spec.active_until = w.quantity("active_until", "s", Range{});
      const std::string stage = w.word("stage", {"both", "settle", "flow"}, "both");
      spec.stage = stage == "settle" ? WallSpec::Stage::settle : stage == "flow" ? WallSpec::Stage::flow : WallSpec::Stage::both;
      if (spec.stage != WallSpec::Stage::both && !s.settle.given)
        w.child("stage").fail("a wall of one stage needs a settle: stage in the scene (the top-level settle key)");
      std::vector<std::string> reserved = {"law", "preset", "side", "motion", "active_until", "stage", shapes[0]};
      if (w.has("law")) spec.law = plugin_use(w, PluginKind::contact, reserved);
      else w.allow_keys(reserved);
      s.dem.walls.push_back(std::move(spec));
      names.push_back(name);
    }
  }
  if (d.has("contacts")) {
    YamlCursor cs = d.child("contacts");
    cs.expect_sequence();
    for (std::size_t i = 0; i < cs.size(); ++i) {
      YamlCursor c = cs.element(i);
      c.expect_map();
      ContactPairSpec spec;
      spec.where = c.loc();
      YamlCursor between = c.child("between");
      if (!between.is_sequence() || between.size() != 2) between.fail("expected two names: [material, material or wall]");
      for (std::size_t k = 0; k < 2; ++k) {
        std::string n = between.element(k).node().Scalar();
        if (std::find(names.begin(), names.end(), n) == names.end()) {
          std::string near = nearest(n, names);
          between.element(k).fail(fmt::format("no material or wall '{}'{}; defined: {}", n,
                                              near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near), fmt::join(names, ", ")));
        }
        (k == 0 ? spec.a : spec.b) = n;
      }
      spec.law = plugin_use(c, PluginKind::contact, {"between", "law", "preset", "add"});
      spec.add = c.has("add") && c.boolean("add");
      s.dem.contacts.push_back(std::move(spec));
    }
  }
  if (d.has("clumps")) {
    YamlCursor cl = d.child("clumps");
    cl.expect_map();
    cl.allow_keys({"law", "members"});
    s.dem.clump_law = plugin_use(cl, PluginKind::contact, {"law", "members"});
    YamlCursor ms = cl.child("members");
    ms.expect_sequence();
    for (std::size_t i = 0; i < ms.size(); ++i) {
      YamlCursor c = ms.element(i);
      ClumpSpec spec;
      spec.where = c.loc();
      for (double v : c.list("", Range::non_negative())) {
        if (v != std::floor(v)) c.fail("particle ids are whole numbers");
        spec.members.push_back(static_cast<std::int64_t>(v));
      }
      if (spec.members.size() < 2) c.fail("a clump links at least two particles; a clump of one particle is a plain particle");
      s.dem.clumps.push_back(std::move(spec));
    }
  }
  if (d.has("standing_time")) parse_standing_time(d.child("standing_time"), s);
}

Scene parse(YAML::Node root, const std::string& file, const Overrides& overrides, const std::string& variant) {
  Scene s;
  s.file = file;
  s.variant = variant;
  YamlContext ctx;
  ctx.file = file;
  ctx.values = &s.values;
  ctx.from_variant = apply_variant(root, file, variant);
  for (const auto& o : overrides) ctx.overridden.insert(apply_override(root, o));
  s.overridden.assign(ctx.overridden.begin(), ctx.overridden.end());
  YamlCursor top(root, "", &ctx);
  if (!root.IsMap()) throw InputError(SourceLocation{file, 1, 1, ""}, "a scene file is a YAML mapping (key: value pairs)");
  top.allow_keys(kTopKeys);
  {
    YAML::Emitter out;
    out << root;
    s.text = out.c_str();
  }

  s.name = top.text("name");
  s.description = top.text("description", "");
  s.method = top.word("method", {"sph", "dem"});
  const bool dem = s.method == "dem";
  const int dim = static_cast<int>(top.integer("dimension", Range::closed(2, 3)));
  s.domain.dim = dim;

  YamlCursor dom = top.child("domain");
  dom.allow_keys({"min", "max", "periodic"});
  Vec3 lo = dom.vector("min", "m", dim), hi = dom.vector("max", "m", dim);
  for (int a = 0; a < dim; ++a) {
    if (!(hi[a] > lo[a])) dom.child("max").fail(fmt::format("max must exceed min on every axis (axis {})", "xyz"[a]));
    s.domain.lo[a] = lo[a], s.domain.hi[a] = hi[a];
  }
  if (dom.has("periodic")) {
    YamlCursor per = dom.child("periodic");
    per.expect_sequence();
    for (size_t i = 0; i < per.size(); ++i) {
      YamlCursor e = per.element(i);
      std::string axis = e.node().IsScalar() ? e.node().Scalar() : "";
      if (axis.size() != 1 || axis[0] < 'x' || axis[0] >= 'x' + dim)
        e.fail(fmt::format("expected an axis name: x, y{}", dim == 3 ? " or z" : ""));
      s.domain.periodic[axis[0] - 'x'] = true;
    }
  }
  s.gravity = top.has("gravity") ? top.vector("gravity", "m/s^2", dim) : Vec3{0, 0, 0};

  if (top.has("plugin_paths")) {
    YamlCursor pp = top.child("plugin_paths");
    pp.expect_sequence();
    const std::string base = file.find('/') == std::string::npos ? "." : file.substr(0, file.rfind('/'));
    for (size_t i = 0; i < pp.size(); ++i) {
      std::string d = pp.element(i).node().Scalar();
      s.plugin_paths.push_back(!d.empty() && d[0] == '/' ? d : base + "/" + d);
    }
  }

  if (top.has("settle")) {
    YamlCursor st = top.child("settle");
    st.expect_map();
    st.allow_keys({"until_kinetic_energy", "max_time", "damping", "strike_off"});
    if (!dem) st.fail("the settle stage is implemented for method: dem only in this version");
    SettleSpec& se = s.settle;
    se.given = true;
    se.where = st.loc();
    se.kinetic_energy = st.quantity("until_kinetic_energy", "J", Range::positive());
    se.max_time = st.quantity("max_time", "s", Range::positive());
    se.damping = st.quantity("damping", "", {0, 1, true, false}, 0.0);
    if (st.has("strike_off")) {
      if (s.gravity[0] == 0 && s.gravity[1] == 0 && s.gravity[2] == 0)
        st.child("strike_off").fail("strike_off is a height along -gravity: the scene needs gravity");
      se.strike = true;
      se.strike_height = st.quantity("strike_off", "m", Range{});
    }
  }

  if (dem) {
    if (top.has("sph")) top.child("sph").fail("an sph section belongs to method: sph; this scene is method: dem");
    if (top.has("boundaries"))
      top.child("boundaries").fail("DEM walls are surfaces of shapes, not particles: give them under dem.walls");
  } else if (top.has("dem")) {
    top.child("dem").fail("a dem section belongs to method: dem; this scene is method: sph");
  }
  if (!dem) {
    YamlCursor sph = top.child("sph");
    sph.allow_keys({"spacing", "smoothing_ratio", "sound_speed", "artificial_viscosity", "cfl", "max_density_error",
                    "skin", "viscosity", "implicit"});
    s.sph.spacing = sph.quantity("spacing", "m", Range::positive());
    s.sph.smoothing_ratio = sph.quantity("smoothing_ratio", "", Range::closed(0.5, 3), 1.3);
    s.sph.sound_speed = sph.quantity("sound_speed", "m/s", Range::positive());
    s.sph.artificial_viscosity = sph.quantity("artificial_viscosity", "", Range::closed(0, 1), 0.1);
    s.sph.cfl = sph.quantity("cfl", "", {0, 1, false, true}, 0.3);
    s.sph.max_density_error = sph.quantity("max_density_error", "", {0, 1, false, true}, 0.2);
    s.sph.skin = sph.quantity("skin", "", Range::closed(0, 1), 0.25);
    s.sph.implicit_viscosity = sph.word("viscosity", {"explicit", "implicit"}, "explicit") == "implicit";
    if (sph.has("implicit")) {
      YamlCursor im = sph.child("implicit");
      if (!s.sph.implicit_viscosity) im.fail("the implicit solver's settings need 'viscosity: implicit'");
      im.expect_map();
      im.allow_keys({"tolerance", "max_iterations", "picard_iterations", "picard_tolerance", "preconditioner",
                     "max_unconverged_steps"});
      ImplicitViscositySpec& iv = s.sph.implicit;
      iv.tolerance = im.quantity("tolerance", "", {0, 1, false, false}, iv.tolerance);
      iv.max_iterations = static_cast<int>(im.integer("max_iterations", Range::closed(1, 100000), iv.max_iterations));
      iv.picard_iterations = static_cast<int>(im.integer("picard_iterations", Range::closed(1, 100), iv.picard_iterations));
      iv.picard_tolerance = im.quantity("picard_tolerance", "", {0, 1, false, false}, iv.picard_tolerance);
      preconditioner_from_string(im.word("preconditioner", preconditioner_names(), to_string(iv.preconditioner)),
                                 iv.preconditioner);
      iv.max_unconverged_steps =
          static_cast<int>(im.integer("max_unconverged_steps", Range::closed(1, 1000000), iv.max_unconverged_steps));
    }
  }

  YamlCursor mats = top.child("materials");
  mats.expect_map();
  if (mats.size() == 0) mats.fail("define at least one material");
  for (const auto& name : mats.keys()) {
    YamlCursor m = mats.child(name);
    m.expect_map();
    MaterialSpec spec;
    spec.name = name;
    spec.density = m.quantity("density", "kg/m^3", Range::positive());
    if (!dem) {
      spec.law = plugin_use(m, PluginKind::constitutive, {"law", "density", "preset", "normal_stress"});
      spec.hydrostatic_normal_stress = m.word("normal_stress", {"pressure", "hydrostatic"}, "pressure") == "hydrostatic";
      spec.normal_stress_where = m.key_loc("normal_stress");
    } else if (m.has("law")) {
      spec.law = plugin_use(m, PluginKind::contact, {"law", "density", "preset"});
    } else {
      m.allow_keys({"density"});
    }
    s.materials.push_back(std::move(spec));
  }

  if (top.has("boundaries")) {
    YamlCursor bs = top.child("boundaries");
    bs.expect_map();
    for (const auto& name : bs.keys()) {
      YamlCursor b = bs.child(name);
      BoundarySpec spec;
      spec.name = name;
      if (b.node().IsMap()) {
        if (!b.has("law")) b.allow_keys({"law", "viscous", "adhesion", "motion"});
        spec.no_slip = b.word("viscous", {"no_slip", "free_slip"}, "no_slip") == "no_slip";
        if (b.has("viscous")) spec.viscous_where = b.child("viscous").loc();
        spec.adhesion = b.boolean("adhesion", true);
        if (b.has("motion")) spec.motion = parse_motion(b.child("motion"), dim);
        if (b.has("law")) spec.law = plugin_use(b, PluginKind::boundary, {"law", "viscous", "adhesion", "motion", "preset"});
      } else if (!b.node().IsNull()) {
        b.fail("expected a mapping (law, viscous, adhesion, motion) or nothing");
      }
      s.boundaries.push_back(std::move(spec));
    }
  }

  YamlCursor regs = top.child("regions");
  regs.expect_sequence();
  if (regs.size() == 0) regs.fail("define at least one region of particles");
  for (size_t i = 0; i < regs.size(); ++i) {
    YamlCursor r = regs.element(i);
    std::vector<std::string> allowed = {"name", "material", "boundary", "minus", "offset", "velocity", "pressure"};
    if (dem) allowed = {"name", "material", "minus", "offset", "velocity", "angular_velocity", "radius", "spacing", "jitter", "points"};
    allowed.insert(allowed.end(), kShapeKeys.begin(), kShapeKeys.end());
    if (dem) allowed.erase(std::find(allowed.begin(), allowed.end(), "walls"));
    r.allow_keys(allowed);
    RegionSpec spec;
    spec.where = r.loc();
    spec.name = r.text("name", fmt::format("region{}", i));
    if (dem && !r.has("material")) r.fail("a DEM region needs a material (its particles' density and contact properties)");
    if (r.has("material") == r.has("boundary"))
      r.fail(r.has("material") ? "a region names a material (fluid) or a boundary, not both"
                               : "a region needs a material (fluid) or a boundary (wall particles)");
    if (r.has("material")) {
      std::string m = r.text("material");
      for (size_t k = 0; k < s.materials.size(); ++k)
        if (s.materials[k].name == m) spec.material = static_cast<int>(k);
      if (spec.material < 0) {
        std::vector<std::string> names;
        for (const auto& mm : s.materials) names.push_back(mm.name);
        std::string near = nearest(m, names);
        r.child("material").fail(fmt::format("no material '{}' under materials{}; defined: {}", m,
                                             near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near), fmt::join(names, ", ")));
      }
    } else {
      std::string b = r.text("boundary");
      for (size_t k = 0; k < s.boundaries.size(); ++k)
        if (s.boundaries[k].name == b) spec.boundary = static_cast<int>(k);
      if (spec.boundary < 0) {
        std::vector<std::string> names;
        for (const auto& bb : s.boundaries) names.push_back(bb.name);
        std::string near = nearest(b, names);
        r.child("boundary").fail(fmt::format("no boundary '{}' under boundaries{}; defined: {}", b,
                                             near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near),
                                             names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", "))));
      }
    }
    std::vector<std::string> shapes;
    for (const auto& k : kShapeKeys)
      if (r.has(k)) shapes.push_back(k);
    if (dem) parse_dem_region(r, spec, dim, file);
    if (spec.has_points) {
      if (!shapes.empty()) r.fail("a region with points has no shape");
    } else if (shapes.size() != 1)
      r.fail(fmt::format("a region has exactly one shape, one of {}; this one has {}", fmt::join(kShapeKeys, ", "),
                         shapes.empty() ? std::string("none") : fmt::format("{}: {}", shapes.size(), fmt::join(shapes, ", "))));
    if (spec.has_points) {
    } else if (shapes[0] == "walls") {
      YamlCursor w = r.child("walls");
      w.allow_keys({"min", "max", "sides", "layers"});
      spec.walls = true;
      spec.walls_lo = w.vector("min", "m", dim);
      spec.walls_hi = w.vector("max", "m", dim);
      YamlCursor sides = w.child("sides");
      sides.expect_sequence();
      for (size_t k = 0; k < sides.size(); ++k) {
        std::string side = sides.element(k).node().Scalar();
        bool ok = side.size() == 2 && side[0] >= 'x' && side[0] < 'x' + dim && (side[1] == '-' || side[1] == '+');
        if (!ok) sides.element(k).fail(fmt::format("'{}' is not a side; use x-, x+, y-, y+{}", side, dim == 3 ? ", z-, z+" : ""));
        spec.walls_sides.push_back(side);
      }
      if (w.has("layers") && w.text("layers") != "auto")
        spec.walls_layers = static_cast<int>(w.integer("layers", Range::closed(1, 20)));
    } else {
      spec.shape = parse_shape(r, shapes[0], dim);
    }
    if (r.has("minus")) {
      YamlCursor mi = r.child("minus");
      mi.expect_sequence();
      for (size_t k = 0; k < mi.size(); ++k) {
        YamlCursor e = mi.element(k);
        e.expect_map();
        auto keys = e.keys();
        if (keys.size() != 1 || keys[0] == "walls" || std::find(kShapeKeys.begin(), kShapeKeys.end(), keys[0]) == kShapeKeys.end())
          e.fail("each entry of minus is one shape: box, cylinder, cone, polygon or plane");
        spec.minus.push_back(parse_shape(e, keys[0], dim));
      }
    }
    if (r.has("offset")) spec.offset = r.vector("offset", "", dim);
    if (r.has("velocity")) spec.velocity = r.vector("velocity", "m/s", dim);
    spec.hydrostatic = r.word("pressure", {"zero", "hydrostatic"}, "zero") == "hydrostatic";
    if (spec.hydrostatic && spec.material < 0) r.child("pressure").fail("only fluid regions take an initial pressure");
    s.regions.push_back(std::move(spec));
  }

  if (dem) parse_dem(top.child("dem"), s, dim);

  YamlCursor t = top.child("time");
  t.allow_keys({"end", "dt_max", "max_steps"});
  s.time.end = t.quantity("end", "s", Range::positive());
  s.time.dt_max = t.quantity("dt_max", "s", Range::non_negative(), 0.0);
  s.time.max_steps = t.integer("max_steps", Range::non_negative(), 0);

  if (top.has("output")) {
    YamlCursor o = top.child("output");
    o.allow_keys({"vtk", "vtk_interval", "probe_interval", "checkpoint_interval", "points"});
    s.output.vtk = o.boolean("vtk", true);
    s.output.points = o.boolean("points", false);
    if (s.output.points && !dem) o.child("points").fail("output.points writes DEM particles (centres and radii); this scene is method: sph");
    s.output.vtk_interval = o.quantity("vtk_interval", "s", Range::non_negative(), 0.0);
    s.output.probe_interval = o.quantity("probe_interval", "s", Range::non_negative(), 0.0);
    s.output.checkpoint_interval = o.quantity("checkpoint_interval", "s", Range::non_negative(), 0.0);
  }
  if (top.has("probes")) {
    YamlCursor ps = top.child("probes");
    ps.expect_sequence();
    for (size_t i = 0; i < ps.size(); ++i) s.probes.push_back(parse_probe(ps.element(i)));
  }
  if (top.has("run")) {
    YamlCursor r = top.child("run");
    r.allow_keys({"seed", "deterministic"});
    s.seed = static_cast<std::uint64_t>(r.integer("seed", Range::non_negative(), 1));
    s.deterministic = r.boolean("deterministic", false);
  }
  return s;
}

std::string quote_range(const ParamSpec& p) {
  return Range{p.min, p.max, p.min_inclusive, p.max_inclusive}.str();
}

// The contact law of every pair type: a material with each material (itself included) and each
// wall. Given per pair under dem.contacts, or combined from the two entities' values by each
// parameter's rule (stiffnesses in series, friction the minimum, ...).
void combine_pairs(Scene& s) {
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
  s.dem.pairs.clear();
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
          pair.plugin = c->law.plugin;
          pair.values = c->law.values;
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
        pair.plugin = ua.plugin;
        std::map<std::string, double> v;
        for (const auto& p : ua.plugin->info.params) {
          const double x = ua.values[p.name], y = ub.values[p.name];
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
          s.values.push_back({path + "." + p.name, c, p.unit,
                              a == b ? entity_path(a) : fmt::format("{} of {}, {}", rule, entity_path(a), entity_path(b))});
        }
        pair.values = ParamValues(v);
        laws.push_back(pair);
      }
      // Laws added beside the pair's own (add: true), e.g. a parallel bond beside the combined linear contact.
      if (auto it = added.find({a, b}); it != added.end())
        for (const ContactPairSpec* c : it->second) {
          for (const DemPair& l : laws)
            if (l.plugin == c->law.plugin)
              throw InputError(c->law.where, fmt::format("the pair [{}, {}] has the law {} already: add a law it does not have", c->a,
                                                         c->b, c->law.name));
          pair.plugin = c->law.plugin;
          pair.values = c->law.values;
          laws.push_back(pair);
        }
      for (DemPair& pair : laws) {
        const StandingTimeSpec& st = s.dem.standing_time;
        if (st.given && pair.plugin->info.name == "parallel_bond") {
          // (4-27, 4-28): the law's stiffnesses are k_n0, k_s0; the bonds get k(t) = (N_f/N) Δk + k_0.
          dem::StandingTimeInputs in = st.inputs;
          in.kn0 = pair.values["normal_stiffness"], in.ks0 = pair.values["shear_stiffness"];
          const dem::StandingTimeState state = dem::evaluate(in, st.time);
          std::map<std::string, double> v = pair.values.all();
          v["normal_stiffness"] = state.kn, v["shear_stiffness"] = state.ks;
          pair.values = ParamValues(v);
          for (const auto& [key, value] : {std::pair{"normal_stiffness", state.kn}, std::pair{"shear_stiffness", state.ks}}) {
            const std::string kp = (laws.size() > 1 ? path + "." + pair.plugin->info.name : path) + "." + key;
            // A combined pair has its k_0 under this path already: k(t) replaces it there.
            auto it = std::find_if(s.values.begin(), s.values.end(), [&](const ResolvedValue& r) { return r.path == kp; });
            if (it != s.values.end()) it->value = value, it->source = "standing_time";
            else s.values.push_back({kp, value, "N/m^3", "standing_time"});
          }
          bonded_by_standing_time = true;
        }
        try {
          pair.law = pair.plugin->info.make_contact(pair.values);
        } catch (const std::invalid_argument& e) {
          throw InputError(SourceLocation{s.file, 0, 0, path}, fmt::format("contact '{}' of {}: {}", pair.plugin->info.name, pair.label, e.what()));
        }
        s.dem.pairs.push_back(std::move(pair));
      }
    }
  if (s.dem.standing_time.given && !bonded_by_standing_time)
    throw InputError(s.dem.standing_time.where, "the standing-time model sets the stiffnesses of parallel bonds, but no contact "
                                                "pair uses the parallel_bond law: give one (its stiffnesses are k_n0, k_s0)");
}

}  // namespace

std::vector<PluginUse*> Scene::plugin_uses() {
  std::vector<PluginUse*> uses;
  for (auto& m : materials)
    if (!m.law.name.empty()) uses.push_back(&m.law);
  for (auto& b : boundaries)
    if (b.law) uses.push_back(&*b.law);
  for (auto& w : dem.walls)
    if (!w.law.name.empty()) uses.push_back(&w.law);
  for (auto& c : dem.contacts) uses.push_back(&c.law);
  if (!dem.clump_law.name.empty()) uses.push_back(&dem.clump_law);
  return uses;
}

Scene parse_scene_text(const std::string& text, const std::string& file_name, const Overrides& overrides,
                       const std::string& variant) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    // yaml-cpp reports an unclosed flow collection where it gave up looking: say what to look for.
    std::string hint;
    if (e.msg == "end of map flow not found") hint = " (a '{' before this point is never closed with '}')";
    if (e.msg == "end of sequence flow not found") hint = " (a '[' before this point is never closed with ']')";
    throw InputError(SourceLocation{file_name, e.mark.line + 1, e.mark.column + 1, ""}, "YAML syntax error: " + e.msg + hint);
  }
  return parse(root, file_name, overrides, variant);
}

Scene parse_scene_file(const std::string& path, const Overrides& overrides, const std::string& variant) {
  std::ifstream in(path);
  if (!in) throw InputError(SourceLocation{path, 0, 0, ""}, "cannot read the scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scene_text(ss.str(), path, overrides, variant);
}

void resolve_plugins(Scene& scene, PluginLoader& loader) {
  YamlContext ctx;
  ctx.file = scene.file;
  ctx.overridden.insert(scene.overridden.begin(), scene.overridden.end());
  for (PluginUse* use : scene.plugin_uses()) {
    const RegisteredPlugin& rp = loader.require(use->kind, use->name, use->where);
    const PluginInfo& info = rp.info;
    use->plugin = &rp;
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
      double value = 0;
      if (!spec->choices.empty()) {
        std::string w = v.node().IsScalar() ? v.node().Scalar() : "";
        auto it = std::find(spec->choices.begin(), spec->choices.end(), w);
        if (it == spec->choices.end()) v.fail(fmt::format("'{}' is not one of {}", w, fmt::join(spec->choices, ", ")));
        value = static_cast<double>(it - spec->choices.begin());
      } else {
        value = v.quantity(spec->unit, Range{});
        if (!Range{spec->min, spec->max, spec->min_inclusive, spec->max_inclusive}.contains(value))
          v.fail(fmt::format("{} must be {}{}, got {} ({})", key, quote_range(*spec),
                             spec->unit.empty() ? "" : " " + spec->unit, v.node().Scalar(), spec->description));
      }
      values[key] = value;
      SourceLocation l = v.loc();
      source[key] = l.line > 0 ? fmt::format("{}:{}:{}", l.file, l.line, l.column) : l.file;
    }
    for (const auto& p : info.params) {
      if (!values.count(p.name))
        throw InputError(use->where, fmt::format("{} '{}' needs parameter '{}' ({}{}, {})", to_string(use->kind), use->name,
                                                 p.name, p.description, p.unit.empty() ? "" : ", " + p.unit, quote_range(p)));
      // A preset's value is checked like any other.
      if (p.choices.empty() && !Range{p.min, p.max, p.min_inclusive, p.max_inclusive}.contains(values[p.name]))
        throw InputError(use->where, fmt::format("{} must be {} (from {}), got {:g}", p.name, quote_range(p), source[p.name],
                                                 values[p.name]));
      scene.values.push_back({use->key_path + "." + p.name, values[p.name], p.unit, source[p.name]});
    }
    use->values = ParamValues(values);
    // Laws check relations between their parameters (a cap below η_b, say) when they are built.
    try {
      if (use->kind == PluginKind::constitutive) {
        if (!info.make_constitutive) throw std::invalid_argument("the plugin is not a constitutive law");
        use->constitutive = info.make_constitutive(use->values);
      } else if (use->kind == PluginKind::boundary) {
        if (!info.make_boundary) throw std::invalid_argument("the plugin is not a boundary law");
        use->boundary = info.make_boundary(use->values);
      } else if (use == &scene.dem.clump_law) {
        // A rigid link has nothing to build: the method merges the clumps' particles.
      } else if (!info.make_contact) {
        throw std::invalid_argument("the plugin is not a contact law");
      } else {
        // An entity's values are checked here; its contacts' laws are built by combine_pairs().
        info.make_contact(use->values);
      }
    } catch (const std::invalid_argument& e) {
      throw InputError(use->where, fmt::format("{} '{}': {}", to_string(use->kind), use->name, e.what()));
    }
  }
  // A wall whose law is its tangential traction (murata_slip) is free slip in the viscous sums.
  for (auto& b : scene.boundaries) {
    if (!b.law || !b.law->plugin->info.replaces_wall_viscosity) continue;
    if (b.no_slip && b.viscous_where)
      throw InputError(*b.viscous_where,
                       fmt::format("boundary '{}': its law '{}' is the wall's tangential traction and replaces the no-slip viscous "
                                   "coupling; write 'viscous: free_slip' or leave 'viscous' out",
                                   b.name, b.law->name));
    b.no_slip = false;
  }
  if (scene.method == "dem") combine_pairs(scene);
}

}  // namespace cf
