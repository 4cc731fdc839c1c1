// The contact conformance kit (framework/testing/contact_conformance.hpp) over every contact plugin
// the build ships, and tests of the kit itself: each check fails on a law built to break it.
#include "testing/contact_conformance.hpp"

#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>

#include "plugin/registry.hpp"

namespace {

namespace conf = cf::conformance;
namespace fs = std::filesystem;

conf::ContactCase make_case(std::string plugin, std::map<std::string, double> params, std::string label = "") {
  conf::ContactCase c;
  c.plugin = std::move(plugin);
  c.params = std::move(params);
  c.label = label.empty() ? c.plugin : label;
  c.dirs = {CFSIM_PLUGIN_DIR};
  return c;
}

// e of a linear dashpot of critical-damping ratio C: exp(−C π / sqrt(1 − C²)).
double restitution_of_ratio(double c) { return std::exp(-c * std::numbers::pi / std::sqrt(1 - c * c)); }

// Table 4.1 scale values (k_n = 500 N/m, C_n = 0.3, friction 0.2) on 1 mm spheres of 2500 kg/m³.
std::vector<conf::ContactCase> known_cases() {
  const std::map<std::string, double> table41 = {
      {"normal_stiffness", 500}, {"shear_stiffness", 200}, {"friction", 0.2}, {"normal_damping", 0.3}, {"shear_damping", 0.1}};
  auto with = [](std::map<std::string, double> m, std::map<std::string, double> more) {
    for (const auto& [k, v] : more) m[k] = v;
    return m;
  };
  std::vector<conf::ContactCase> cases;
  auto add = [&](conf::ContactCase c, double e) {
    c.restitution = e;
    cases.push_back(std::move(c));
  };
  add(make_case("linear", table41), restitution_of_ratio(0.3));
  add(make_case("linear", {{"normal_stiffness", 2000}, {"shear_stiffness", 571.43}, {"friction", 0.4},
                           {"damping", 1}, {"restitution", 0.3}}, "linear_restitution"), 0.3);
  add(make_case("linear", {{"normal_stiffness", 2000}, {"shear_stiffness", 571.43}, {"friction", 0.5}}, "linear_elastic"), 1.0);
  add(make_case("linear_rolling", with(table41, {{"rolling_friction", 0.1}})), restitution_of_ratio(0.3));
  // A parallel bond of radius 0.5 mm (λ = 0.5 on 1 mm spheres) breaks in pure tension at σ_c A.
  auto bond = make_case("parallel_bond", {{"radius_multiplier", 0.5}, {"normal_stiffness", 1e9}, {"shear_stiffness", 1e9},
                                          {"tensile_strength", 1e4}, {"shear_strength", 1e9}, {"stiffness_radius", 1e-3}});
  bond.bond_breaking_force = 1e4 * std::numbers::pi * 0.5e-3 * 0.5e-3;
  cases.push_back(bond);
  return cases;
}

// Every force law in the build's plugin folder: the known ones with the sets above, any other with
// each of its presets (or its defaults). Rigid links (clump) are never evaluated and have nothing to
// check. A new law with required parameters and no preset fails here until it gets a case.
std::vector<conf::ContactCase> shipped_cases() {
  std::vector<conf::ContactCase> cases = known_cases();
  std::set<std::string> known;
  for (const auto& c : cases) known.insert(c.plugin);
  const std::string prefix = "cfplugin_contact_";
  std::error_code ec;
  std::vector<std::string> files;
  for (fs::directory_iterator it(CFSIM_PLUGIN_DIR, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string f = it->path().filename().string();
    if (f.rfind(prefix, 0) == 0 && f.size() > 3 && f.substr(f.size() - 3) == ".so") files.push_back(it->path().string());
  }
  std::sort(files.begin(), files.end());
  for (const auto& path : files) {
    std::vector<cf::PluginInfo> infos;
    if (!conf::detail::load_library(path, infos).empty()) continue;
    for (const auto& info : infos) {
      if (info.kind != cf::PluginKind::contact || known.count(info.name) || info.contact_role != cf::ContactRole::force) continue;
      if (info.presets.empty()) cases.push_back(make_case(info.name, {}));
      for (const auto& p : info.presets) cases.push_back(make_case(info.name, p.values, info.name + "_" + p.name));
    }
  }
  return cases;
}

// ---- laws built to break the checks ----------------------------------------------------------------

// A normal spring that pushes i the same way whatever the side it is seen from (no action-reaction),
// and forgets to put its force's moment on j.
class OneSided final : public cf::ContactLaw {
 public:
  void evaluate(const cf::ContactBatch& b) const override {
    for (std::size_t k = 0; k < b.n; ++k) {
      if (b.overlap[k] < 0) continue;
      b.force[k] -= 500 * b.overlap[k];  // along x, not the normal
    }
  }
  cf::ContactStiffness stiffness() const override { return {500, 0}; }
};

// A linear spring that pulls when apart, and keeps the overlap of its last contact in a member.
class Sticky final : public cf::ContactLaw {
 public:
  void evaluate(const cf::ContactBatch& b) const override {
    for (std::size_t k = 0; k < b.n; ++k) {
      const double fn = 500 * b.overlap[k] + (b.fresh[k] ? 1e3 * remembered_ : 0.0);
      for (int a = 0; a < 3; ++a) b.force[a * b.stride + k] -= fn * b.normal[a * b.stride + k];
      remembered_ = b.overlap[k];
    }
  }
  cf::ContactStiffness stiffness() const override { return {500, 0}; }

 private:
  mutable double remembered_ = 0;
};

// A bond that breaks at twice what it should, as a pull of 2 F_b.
class LateBond final : public cf::ContactLaw {
 public:
  void evaluate(const cf::ContactBatch& b) const override {
    for (std::size_t k = 0; k < b.n; ++k) {
      if (!b.bonded[k]) continue;
      const double pull = -500 * b.overlap[k];  // > 0 when open
      if (pull >= 2e-3) {
        b.bonded[k] = 0;
        continue;
      }
      for (int a = 0; a < 3; ++a) b.force[a * b.stride + k] += pull * b.normal[a * b.stride + k];
    }
  }
  cf::ContactStiffness stiffness() const override { return {500, 0}; }
  double bond_gap() const override { return 0; }
};

template <class Law>
conf::ContactCase synthetic(const std::string& name) {
  conf::ContactCase c;
  c.plugin = c.label = name;
  c.in_process = [=] {
    cf::PluginInfo info;
    info.kind = cf::PluginKind::contact;
    info.name = name;
    info.version = "test";
    info.make_contact = [](const cf::ParamValues&) { return std::make_unique<Law>(); };
    return info;
  };
  return c;
}

conf::LoadedContactLaw loaded(const conf::ContactCase& c) {
  conf::LoadedContactLaw L = conf::load_contact(c);
  EXPECT_TRUE(L.ok()) << L.error;
  return L;
}

}  // namespace

INSTANTIATE_TEST_SUITE_P(Shipped, ContactLawConformance, ::testing::ValuesIn(shipped_cases()), conf::contact_case_name);

TEST(ContactConformanceKit, CoversEveryShippedContactForceLaw) {
  std::set<std::string> covered;
  for (const auto& c : shipped_cases()) covered.insert(c.plugin);
  for (const char* name : {"linear", "linear_rolling", "parallel_bond"}) EXPECT_TRUE(covered.count(name)) << name;
  cf::PluginLoader loader({CFSIM_PLUGIN_DIR});
  for (const auto& name : loader.available(cf::PluginKind::contact))
    if (name != "clump") {
      EXPECT_TRUE(covered.count(name)) << name;
    }
}

TEST(ContactConformanceKit, EachCheckFailsOnALawThatBreaksIt) {
  auto one_sided = loaded(synthetic<OneSided>("one_sided"));
  const auto c1 = synthetic<OneSided>("one_sided");
  EXPECT_FALSE(conf::check_action_reaction(one_sided, c1));
  EXPECT_FALSE(conf::check_moment_balance(one_sided, c1));

  auto sticky = loaded(synthetic<Sticky>("sticky"));
  const auto c2 = synthetic<Sticky>("sticky");
  EXPECT_FALSE(conf::check_apart_inert(sticky, c2));
  EXPECT_FALSE(conf::check_history_cleared(sticky, c2));

  auto late = loaded(synthetic<LateBond>("late_bond"));
  auto c3 = synthetic<LateBond>("late_bond");
  c3.bond_breaking_force = 1e-3;
  auto r = conf::check_bond_strength(late, c3);
  EXPECT_FALSE(r);
  EXPECT_NE(std::string(r.message()).find("broke at a pull of"), std::string::npos) << r.message();
  c3.bond_breaking_force = 2e-3;
  EXPECT_TRUE(conf::check_bond_strength(late, c3)) << "the same law, asked for what it does";

  // The restitution check against a shipped elastic law asked for the wrong coefficient.
  auto elastic_case = make_case("linear", {{"normal_stiffness", 2000}, {"shear_stiffness", 571.43}, {"friction", 0.5}});
  auto elastic = loaded(elastic_case);
  elastic_case.restitution = 0.9;
  EXPECT_FALSE(conf::check_restitution(elastic, elastic_case));
}
