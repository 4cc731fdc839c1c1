#include "methods/dem/dem_section.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "methods/dem/standing_time.hpp"
#include "scene/param_reader.hpp"
#include "scene/scene_parsing.hpp"

namespace cf {
namespace {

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

}  // namespace

// The particles of a DEM region: radius, and a lattice or given centres.
void parse_dem_region(const YamlCursor& r, RegionSpec& spec, const Scene& s) {
  const int dim = s.domain.dim;
  parse_dem_points(r, spec, dim, s.file);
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

namespace {

// The numbers of dem.standing_time, declared as plugins declare their parameters and read by the
// same reader. The mortar's inputs (temperature ... water_viscosity) are required unless a preset
// gives them.
const std::vector<ParamSpec>& standing_time_params() {
  using P = ParamSpec;
  static const std::vector<ParamSpec> params = {
      P::number("time", "s", "standing time t after mixing").at_least(0),
      P::number("temperature", "K", "curing temperature (\"22 degC\" converts)").above(0),
      P::number("activation_energy", "J/mol", "apparent activation energy E of (4-14), or the binder's composition (4-15, 4-16)")
          .at_least(0),
      P::number("setting_time", "s", "initial setting time").above(0),
      P::number("water_binder", "", "water-binder ratio W/B").above(0),
      P::number("number_concentration", "1/m^3", "number concentration of the binder particles").above(0),
      P::number("water_viscosity", "Pa.s", "viscosity of the mixing water").above(0),
      P::number("clock_origin", "s", "the mixing clock's origin (a preset's, else 0)").defaults_to(0).at_least(0),
      P::number("bond_stiffness_growth_scale", "", "factor on a preset's bond_stiffness_growth (a calibration)")
          .defaults_to(1)
          .above(0),
      P::number("clump_gap", "m", "particles this close count as touching when clumps and flocs grow").defaults_to(0).at_least(0),
  };
  return params;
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
  // A key given wins; else the preset's value (recorded with the preset as its source); else the
  // declared default; else the key is required.
  auto number = [&](const std::string& key, std::optional<double> from_preset = std::nullopt) {
    const ParamSpec& p = *std::find_if(standing_time_params().begin(), standing_time_params().end(),
                                       [&](const ParamSpec& q) { return q.name == key; });
    const std::string path = st.path() + "." + key;
    if (st.has(key)) {
      const YamlCursor v = st.child(key);
      const double value = read_param(v, p);
      const SourceLocation l = v.loc();
      s.values.push_back({path, value, p.unit, l.line > 0 ? fmt::format("{}:{}:{}", l.file, l.line, l.column) : l.file});
      return value;
    }
    if (preset && from_preset) {
      s.values.push_back({path, *from_preset, p.unit, "preset " + preset->name});
      return *from_preset;
    }
    if (p.required())
      throw InputError(st.key_loc(key), fmt::format("missing key {} ({}, {}{})", key, p.description, range_text(p),
                                                    p.unit.empty() ? "" : " " + p.unit));
    s.values.push_back({path, p.default_value, p.unit, "default"});
    return p.default_value;
  };
  dem::StandingTimeInputs& in = spec.inputs;
  spec.time = number("time");
  in.temperature_c = number("temperature", in.temperature_c + 273.15) - 273.15;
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
    in.activation_energy = number("activation_energy", in.activation_energy);
  }
  in.setting_time = number("setting_time", in.setting_time);
  in.water_binder = number("water_binder", in.water_binder);
  in.number_concentration = number("number_concentration", in.number_concentration);
  in.water_viscosity = number("water_viscosity", in.water_viscosity);
  in.clock_origin = number("clock_origin", in.clock_origin);
  // The scale carries a calibrated unit factor of the bond tables (docs/calibration_dem.md) onto
  // the preset's growth, so that a case switching the preset keeps the calibration.
  // A growth given outright is the growth used (and explained); only the preset's is scaled.
  if (st.has("bond_stiffness_growth_scale") && (st.has("bond_stiffness_growth") || !preset))
    st.child("bond_stiffness_growth_scale")
        .fail("scales a preset's bond_stiffness_growth; where the growth is written out, write the scaled values instead");
  const double growth_scale = number("bond_stiffness_growth_scale");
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
  spec.clump_gap = number("clump_gap");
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

}  // namespace

void parse_dem_section(const YamlCursor& top, Scene& s) {
  const int dim = s.domain.dim;
  const YamlCursor d = top.child("dem");
  if (d.has("max_contacts"))
    throw InputError(d.key_loc("max_contacts"), "dem.max_contacts is no longer a setting: contacts are kept beside the neighbour "
                                                "list, with no limit per particle; remove the key");
  d.allow_keys({"safety_factor", "skin", "damping", "combine", "walls", "contacts", "clumps", "standing_time"});
  s.dem.safety_factor = d.quantity("safety_factor", "", {0, 1, false, true}, 0.2);
  s.dem.skin = d.quantity("skin", "m", Range::non_negative(), 0.0);
  s.dem.damping = d.quantity("damping", "", {0, 1, true, false}, 0.0);
  s.dem.per_pair = d.word("combine", {"series_min", "per_pair"}, "series_min") == "per_pair";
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

}  // namespace cf
