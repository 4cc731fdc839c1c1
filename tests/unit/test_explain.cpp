// `cfsim run --explain`: what a scene loads and allocates. A Bingham-family SPH scene loads its
// one constitutive plugin and no contact plugin, has no DEM field, and its "bytes per particle" is
// both the sum of the fields it lists and what the particle store really holds per particle.
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/particle_store.hpp"
#include "methods/sph/sph.hpp"
#include "plugin/registry.hpp"
#include "scene/run_model.hpp"
#include "support/support.hpp"

namespace {

using cf::test::run_shell;
using cf::test::scratch_dir;
using cf::test::write_text;

std::string scene_text(const std::string& material, const std::string& boundary = "{}") {
  return "name: explain\n"
         "method: sph\n"
         "dimension: 2\n"
         "domain: {min: [-0.1, -0.1], max: [0.6, 0.5]}\n"
         "gravity: [0, -9.81]\n"
         "sph: {spacing: 0.02, sound_speed: 20}\n"
         "materials:\n"
         "  paste: " + material + "\n"
         "boundaries:\n"
         "  tank: " + boundary + "\n"
         "regions:\n"
         "  - {name: column, material: paste, box: {min: [0.02, 0.02], max: [0.2, 0.2]}}\n"
         "  - {name: tank, boundary: tank, walls: {min: [0, 0], max: [0.5, 0.4], sides: [x-, x+, y-]}}\n"
         "time: {end: 0.01}\n";
}

struct Field {
  std::string name;
  int components = 0;
  std::string type;
  long bytes = 0;
  std::string owner;
};

struct Explained {
  std::vector<std::string> plugins;  // "kind name"
  std::vector<Field> fields;
  long particles = -1;
  long bytes_per_particle = -1;
  std::string text;
};

// Parses the plugin and field sections of the --explain output.
Explained explain(const std::string& file) {
  Explained e;
  auto r = run_shell("env -u CFSIM_PLUGIN_PATH " CFSIM_BINARY " run --explain " + file);
  e.text = r.output;
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::regex plugin_line(R"(^  (constitutive|contact|boundary) (\S+) \S+ from (\S+)$)");
  const std::regex fields_head(R"(^fields \((\d+) particles\):$)");
  const std::regex field_line(R"(^  (\S+) +(\d+) x (\S+) +(\d+) B  .*\[(\S+)\]$)");
  const std::regex bytes_line(R"(^bytes per particle: (\d+)$)");
  enum { none, plugins, fields } section = none;
  std::istringstream in(r.output);
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (line == "plugins loaded:") {
      section = plugins;
    } else if (std::regex_match(line, m, fields_head)) {
      section = fields, e.particles = std::stol(m[1]);
    } else if (std::regex_match(line, m, bytes_line)) {
      section = none, e.bytes_per_particle = std::stol(m[1]);
    } else if (line.empty() || line[0] != ' ') {
      section = none;
    } else if (section == plugins) {
      EXPECT_TRUE(std::regex_match(line, m, plugin_line)) << "plugin line: " << line;
      if (!m.empty()) e.plugins.push_back(m[1].str() + " " + m[2].str());
    } else if (section == fields) {
      EXPECT_TRUE(std::regex_match(line, m, field_line)) << "field line: " << line;
      if (!m.empty()) e.fields.push_back({m[1], std::stoi(m[2]), m[3], std::stol(m[4]), m[5]});
    }
  }
  return e;
}

// The store built in-process the way cfsim builds it.
struct Built {
  std::unique_ptr<cf::PluginLoader> loader;
  std::unique_ptr<const cf::RunModel> model;
  std::unique_ptr<cf::Method> method;
  cf::ParticleStore store;
};

std::unique_ptr<Built> build(const std::string& file) {
  auto b = std::make_unique<Built>();
  b->loader = std::make_unique<cf::PluginLoader>(std::vector<std::string>{CFSIM_PLUGIN_DIR});
  b->model = std::make_unique<const cf::RunModel>(cf::parse_scene_file(file), *b->loader);
  b->method = cf::make_sph(*b->model);
  b->method->setup(b->store);
  return b;
}

std::set<std::string> names(const std::vector<Field>& fields) {
  std::set<std::string> s;
  for (const auto& f : fields) s.insert(f.name);
  return s;
}

// Names a DEM method or a contact law would add; none belongs in an SPH scene.
const char* const kDemFields[] = {"angular_velocity", "omega", "torque", "orientation", "quaternion", "radius",
                                  "inertia", "moment_of_inertia", "contact_force", "body"};

TEST(Explain, RegularizedBinghamLoadsOnlyItsPluginAndNoDemFields) {
  const std::string file = scratch_dir("explain_bingham") + "/scene.yaml";
  write_text(file, scene_text("{law: regularized_bingham, density: 2100, yield_stress: 379, plastic_viscosity: 56}"));
  Explained e = explain(file);

  EXPECT_EQ(e.plugins, std::vector<std::string>{"constitutive regularized_bingham"}) << e.text;
  for (const auto& p : e.plugins) EXPECT_EQ(p.rfind("contact ", 0), std::string::npos) << p;

  const auto listed = names(e.fields);
  for (const char* f : {"shear_rate", "mu_app", "yielded"}) EXPECT_TRUE(listed.count(f)) << f << "\n" << e.text;
  for (const char* f : kDemFields) EXPECT_FALSE(listed.count(f)) << f << "\n" << e.text;
  // Every field belongs to the store, the SPH method or the one plugin: none to a contact law.
  for (const auto& f : e.fields) {
    EXPECT_TRUE(f.owner == "store" || f.owner == "sph" || f.owner == "regularized_bingham") << f.name << " [" << f.owner << "]";
    EXPECT_EQ(f.name.find("contact"), std::string::npos) << f.name;
  }

  // Bytes per particle: the sum of the listed fields...
  long sum = 0;
  for (const auto& f : e.fields) {
    const long element = f.type == "u8" ? 1 : f.type == "i32" ? 4 : 8;
    EXPECT_EQ(f.bytes, f.components * element) << f.name;
    sum += f.bytes;
  }
  EXPECT_EQ(e.bytes_per_particle, sum) << e.text;

  // ...and what a store built the same way actually holds.
  auto b = build(file);
  ASSERT_GT(b->store.size(), 0u);
  EXPECT_EQ(static_cast<long>(b->store.size()), e.particles);
  EXPECT_EQ(b->store.allocated_bytes() % b->store.size(), 0u);
  EXPECT_EQ(static_cast<long>(b->store.allocated_bytes() / b->store.size()), e.bytes_per_particle);
  EXPECT_EQ(static_cast<long>(b->store.bytes_per_particle()), e.bytes_per_particle);
  std::set<std::string> in_store;
  for (const auto& d : b->store.fields()) in_store.insert(d.name);
  EXPECT_EQ(in_store, listed);
  std::set<std::string> loaded;
  for (const auto& rp : b->loader->loaded()) loaded.insert(std::string(cf::to_string(rp.info.kind)) + " " + rp.info.name);
  EXPECT_EQ(loaded, std::set<std::string>{"constitutive regularized_bingham"});
}

TEST(Explain, InviscidNewtonianAllocatesNoViscousFields) {
  const std::string dir = scratch_dir("explain_newtonian");
  const std::string inviscid = dir + "/inviscid.yaml", viscous = dir + "/viscous.yaml";
  write_text(inviscid, scene_text("{law: newtonian, density: 1000, viscosity: 0}"));
  write_text(viscous, scene_text("{law: newtonian, density: 1000, viscosity: 0.001}"));

  Explained e = explain(inviscid);
  EXPECT_EQ(e.plugins, std::vector<std::string>{"constitutive newtonian"}) << e.text;
  const auto listed = names(e.fields);
  for (const char* f : {"shear_rate", "mu_app", "yielded", "normal_stress"})
    EXPECT_FALSE(listed.count(f)) << f << "\n" << e.text;
  for (const char* f : kDemFields) EXPECT_FALSE(listed.count(f)) << f;
  EXPECT_NE(e.text.find("viscous pass: no (inviscid)"), std::string::npos) << e.text;
  auto b = build(inviscid);
  EXPECT_FALSE(b->store.has("shear_rate"));
  EXPECT_FALSE(b->store.has("mu_app"));
  EXPECT_EQ(static_cast<long>(b->store.allocated_bytes() / b->store.size()), e.bytes_per_particle);

  // With a viscosity the viscous fields are there, and the count grows by exactly the size of the
  // fields the viscous scene adds.
  Explained v = explain(viscous);
  const auto with = names(v.fields);
  for (const char* f : {"shear_rate", "mu_app", "yielded"}) EXPECT_TRUE(with.count(f)) << f << "\n" << v.text;
  long added = 0;
  for (const auto& f : v.fields)
    if (!listed.count(f.name)) added += f.bytes;
  for (const auto& f : listed) EXPECT_TRUE(with.count(f)) << f;
  EXPECT_GE(added, 8 + 8 + 1);
  EXPECT_EQ(v.bytes_per_particle, e.bytes_per_particle + added);
  auto bv = build(viscous);
  EXPECT_EQ(static_cast<long>(bv->store.allocated_bytes() / bv->store.size()), v.bytes_per_particle);
}

TEST(Explain, WallLawAddsOnlyItsPluginAndWallNormals) {
  const std::string file = scratch_dir("explain_repulsive") + "/scene.yaml";
  write_text(file, scene_text("{law: newtonian, density: 1000, viscosity: 0}", "{law: repulsive}"));
  Explained e = explain(file);
  EXPECT_EQ(e.plugins, (std::vector<std::string>{"constitutive newtonian", "boundary repulsive"})) << e.text;
  EXPECT_TRUE(names(e.fields).count("wall_normal")) << e.text;
  auto b = build(file);
  EXPECT_EQ(static_cast<long>(b->store.allocated_bytes() / b->store.size()), e.bytes_per_particle);
}

}  // namespace
