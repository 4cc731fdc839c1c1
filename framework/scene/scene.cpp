#include "scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "methods/registry.hpp"
#include "scene/scene_parsing.hpp"
#include "scene/yaml_cursor.hpp"

namespace cf {

const std::vector<std::string> kShapeKeys = {"box", "cylinder", "cone", "polygon", "plane", "walls"};

namespace {

// The top-level keys: the scene's own, and each registered method's section.
const std::vector<std::string>& top_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k = {"name", "description", "method", "dimension", "domain", "gravity", "plugin_paths"};
    for (const auto& m : method_names()) k.push_back(m);
    for (const char* own : {"materials", "boundaries", "regions", "time", "output", "probes", "run", "variants", "settle"}) k.push_back(own);
    return k;
  }();
  return keys;
}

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

// The first key of an override or variant path must be a top-level key of the schema.
void check_top_key(const std::string& path, const SourceLocation& where) {
  const std::string top = path.substr(0, path.find('.'));
  const auto& keys = top_keys();
  if (std::find(keys.begin(), keys.end(), top) != keys.end()) return;
  const std::string near = nearest(top, keys);
  SourceLocation l = where;
  l.key_path = path;
  throw InputError(l, fmt::format("unknown key '{}'{}; valid keys: {}", top, near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near),
                                  fmt::join(keys, ", ")));
}

// Applies "a.b.c=value" to the YAML tree.
std::string apply_override(YAML::Node root, const std::string& assignment) {
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(SourceLocation{"--set", 0, 0, assignment}, "expected KEY.PATH=VALUE");
  std::string path = assignment.substr(0, eq);
  check_top_key(path, SourceLocation{"--set", 0, 0, path});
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
      if (path == "variants" || path.rfind("variants.", 0) == 0)
        throw InputError(mark_location(file, it->first.Mark(), "variants." + variant + "." + path), "a variant cannot change the variants");
      SourceLocation where = mark_location(file, it->first.Mark(), "variants." + variant + "." + path);
      check_top_key(path, where);
      assign_at_path(root, path, it->second, where);
      set[path] = where;
    }
  }
  root.remove("variants");
  return set;
}

}  // namespace

std::shared_ptr<Shape> parse_shape(const YamlCursor& region, const std::string& key, int dim, bool wall) {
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

namespace {

ProbeSpec parse_probe(const YamlCursor& c) {
  ProbeSpec p;
  p.where = c.loc();
  p.node = c.node();
  p.key_path = c.path();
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
  s.from_variant = ctx.from_variant;
  YamlCursor top(root, "", &ctx);
  if (!root.IsMap()) throw InputError(SourceLocation{file, 1, 1, ""}, "a scene file is a YAML mapping (key: value pairs)");
  top.allow_keys(top_keys());
  {
    YAML::Emitter out;
    out << root;
    s.text = out.c_str();
  }

  s.name = top.text("name");
  s.description = top.text("description", "");
  s.method = top.word("method", method_names());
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

  // Each method reads its own section (sph:, dem:); another method's section is an error.
  const MethodEntry& method = find_method(s.method);
  for (const auto& other : method_registry())
    if (other.name != s.method && top.has(other.name))
      top.child(other.name).fail(fmt::format("the {0} section belongs to method: {0}; this scene is method: {1}", other.name, s.method));
  if (dem && top.has("boundaries"))
    top.child("boundaries").fail("DEM walls are surfaces of shapes, not particles: give them under dem.walls");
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
    if (method.parse_region) method.parse_region(r, spec, s);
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

  method.parse_section(top, s);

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

}  // namespace

YamlContext Scene::yaml_context() const {
  YamlContext ctx;
  ctx.file = file;
  ctx.overridden.insert(overridden.begin(), overridden.end());
  ctx.from_variant = from_variant;
  return ctx;
}

std::vector<const PluginUse*> Scene::plugin_uses() const {
  std::vector<const PluginUse*> uses;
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

}  // namespace cf
