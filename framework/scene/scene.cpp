#include "scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "plugin/registry.hpp"
#include "scene/yaml_cursor.hpp"

namespace cf {
namespace {

const std::vector<std::string> kTopKeys = {"name",      "description", "method", "dimension", "domain", "gravity",
                                           "plugin_paths", "sph",      "materials", "boundaries", "regions", "time",
                                           "output",    "probes",      "run"};
const std::vector<std::string> kShapeKeys = {"box", "cylinder", "cone", "polygon", "plane", "walls"};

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
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  if (path.back() == '.' || std::find(parts.begin(), parts.end(), "") != parts.end())
    throw InputError(SourceLocation{"--set", 0, 0, path}, "expected KEY.PATH=VALUE with no empty key between the dots");
  YAML::Node cur = root;
  for (size_t k = 0; k + 1 < parts.size(); ++k) {
    YAML::Node next;
    if (cur.IsScalar())
      throw InputError(SourceLocation{"--set", 0, 0, path},
                       fmt::format("'{}' is a single value, it has no key '{}'", fmt::join(parts.begin(), parts.begin() + k, "."), parts[k]));
    if (cur.IsSequence()) {
      char* end = nullptr;
      unsigned long idx = std::strtoul(parts[k].c_str(), &end, 10);
      if (*end != '\0' || idx >= cur.size())
        throw InputError(SourceLocation{"--set", 0, 0, path}, fmt::format("'{}' is not an index of the list", parts[k]));
      next.reset(cur[idx]);
    } else {
      if (!cur[parts[k]].IsDefined()) cur[parts[k]] = YAML::Node(YAML::NodeType::Map);
      next.reset(cur[parts[k]]);
    }
    cur.reset(next);
  }
  if (cur.IsScalar())
    throw InputError(SourceLocation{"--set", 0, 0, path},
                     fmt::format("'{}' is a single value, it has no key '{}'", fmt::join(parts.begin(), parts.end() - 1, "."), parts.back()));
  if (cur.IsSequence()) {
    char* end = nullptr;
    unsigned long idx = std::strtoul(parts.back().c_str(), &end, 10);
    if (*end != '\0' || idx >= cur.size())
      throw InputError(SourceLocation{"--set", 0, 0, path}, fmt::format("'{}' is not an index of the list", parts.back()));
    cur[idx] = value;
  } else {
    cur[parts.back()] = value;
  }
  return path;
}

std::shared_ptr<Shape> parse_shape(const YamlCursor& region, const std::string& key, int dim) {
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
    if (cone) c.allow_keys({"base", "axis", "height", "base_radius", "top_radius"});
    else c.allow_keys({"base", "axis", "height", "radius"});
    Vec3 base = c.vector("base", "m", dim), axis = c.vector("axis", "", dim);
    double h = c.quantity("height", "m", Range::positive());
    double rb = c.quantity(cone ? "base_radius" : "radius", "m", cone ? Range::non_negative() : Range::positive());
    double rt = cone ? c.quantity("top_radius", "m", Range::non_negative()) : rb;
    if (rb == 0 && rt == 0) c.fail("the two radii cannot both be 0");
    if (axis[0] == 0 && axis[1] == 0 && axis[2] == 0) c.child("axis").fail("the axis must not be zero");
    return make_frustum(dim, base, axis, h, rb, rt);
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
  p.type = c.word("type", {"front", "hydrostatic", "velocity_profile", "field_means", "motion"});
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

Scene parse(YAML::Node root, const std::string& file, const Overrides& overrides) {
  Scene s;
  s.file = file;
  YamlContext ctx;
  ctx.file = file;
  ctx.values = &s.values;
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
  s.method = top.word("method", {"sph"});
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
    im.allow_keys({"tolerance", "max_iterations", "picard_iterations", "picard_tolerance"});
    ImplicitViscositySpec& iv = s.sph.implicit;
    iv.tolerance = im.quantity("tolerance", "", {0, 1, false, false}, iv.tolerance);
    iv.max_iterations = static_cast<int>(im.integer("max_iterations", Range::closed(1, 100000), iv.max_iterations));
    iv.picard_iterations = static_cast<int>(im.integer("picard_iterations", Range::closed(1, 100), iv.picard_iterations));
    iv.picard_tolerance = im.quantity("picard_tolerance", "", {0, 1, false, false}, iv.picard_tolerance);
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
    spec.law = plugin_use(m, PluginKind::constitutive, {"law", "density", "preset", "normal_stress"});
    spec.hydrostatic_normal_stress = m.word("normal_stress", {"pressure", "hydrostatic"}, "pressure") == "hydrostatic";
    spec.normal_stress_where = m.key_loc("normal_stress");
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
        if (!b.has("law")) b.allow_keys({"law", "viscous", "motion"});
        spec.no_slip = b.word("viscous", {"no_slip", "free_slip"}, "no_slip") == "no_slip";
        if (b.has("viscous")) spec.viscous_where = b.child("viscous").loc();
        if (b.has("motion")) spec.motion = parse_motion(b.child("motion"), dim);
        if (b.has("law")) spec.law = plugin_use(b, PluginKind::boundary, {"law", "viscous", "motion", "preset"});
      } else if (!b.node().IsNull()) {
        b.fail("expected a mapping (law, viscous, motion) or nothing");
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
    allowed.insert(allowed.end(), kShapeKeys.begin(), kShapeKeys.end());
    r.allow_keys(allowed);
    RegionSpec spec;
    spec.where = r.loc();
    spec.name = r.text("name", fmt::format("region{}", i));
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
    if (shapes.size() != 1)
      r.fail(fmt::format("a region has exactly one shape, one of {}; this one has {}", fmt::join(kShapeKeys, ", "),
                         shapes.empty() ? std::string("none") : fmt::format("{}: {}", shapes.size(), fmt::join(shapes, ", "))));
    if (shapes[0] == "walls") {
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

  YamlCursor t = top.child("time");
  t.allow_keys({"end", "dt_max", "max_steps"});
  s.time.end = t.quantity("end", "s", Range::positive());
  s.time.dt_max = t.quantity("dt_max", "s", Range::non_negative(), 0.0);
  s.time.max_steps = t.integer("max_steps", Range::non_negative(), 0);

  if (top.has("output")) {
    YamlCursor o = top.child("output");
    o.allow_keys({"vtk", "vtk_interval", "probe_interval", "checkpoint_interval"});
    s.output.vtk = o.boolean("vtk", true);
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

}  // namespace

std::vector<PluginUse*> Scene::plugin_uses() {
  std::vector<PluginUse*> uses;
  for (auto& m : materials) uses.push_back(&m.law);
  for (auto& b : boundaries)
    if (b.law) uses.push_back(&*b.law);
  return uses;
}

Scene parse_scene_text(const std::string& text, const std::string& file_name, const Overrides& overrides) {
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
  return parse(root, file_name, overrides);
}

Scene parse_scene_file(const std::string& path, const Overrides& overrides) {
  std::ifstream in(path);
  if (!in) throw InputError(SourceLocation{path, 0, 0, ""}, "cannot read the scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scene_text(ss.str(), path, overrides);
}

void resolve_plugins(Scene& scene, PluginLoader& loader) {
  YamlContext ctx;
  ctx.file = scene.file;
  ctx.overridden.insert(scene.overridden.begin(), scene.overridden.end());
  for (PluginUse* use : scene.plugin_uses()) {
    const RegisteredPlugin& rp = loader.require(use->kind, use->name, use->where);
    const PluginInfo& info = rp.info;
    use->plugin = &rp;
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
}

}  // namespace cf
