// Unit tests of the `vgm` plugin (dissertation 5-23..5-26, 2-14, 3-7), loaded the way a scene loads it.
// Particles are driven step by step as the engine drives them: each step one evaluation with
// commit = true and dt; the law evaluates with the state the step starts with, then advances it.
//     tau_f = sn tan(theta_f + phi) + C_w1;  pre: mu = tau_f / gdf;
//     failed: mu = tau_f* / max(g, gdf) + eta_t,  tau_f* = sn tan(theta + phi) + C_w1,
//             eta_t = eta / cos theta,  theta = theta_f exp(-kappa Gamma)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "testing/law_testing.hpp"

namespace {

using namespace cf::plugin_testing;
namespace conf = cf::conformance;

const cf::RegisteredPlugin& plugin() { return load_plugin(cf::PluginKind::constitutive, "vgm"); }

struct Mortar {
  const char* preset;
  double tau_f_table, sigma_n_table, gdf, eta, c_w1, phi, theta_f, kappa;
};
// Table 5.1 of the dissertation, typed in here independently of the plugin's presets.
const Mortar kNo5{"mortar_no5", 1538, 2412, 0.20, 772, 400, 0.157, 0.284, 2.2};
const Mortar kNo6{"mortar_no6", 569, 2372, 0.18, 558, 150, 0.054, 0.121, 1.5};
const Mortar kNo7{"mortar_no7", 302, 2300, 0.16, 455, 90, 0.030, 0.062, 0.7};

double tau_f(const Mortar& m, double sn) { return sn * std::tan(m.theta_f + m.phi) + m.c_w1; }
double theta_of(const Mortar& m, double strain) { return m.theta_f * std::exp(-m.kappa * strain); }
double tau_f_star(const Mortar& m, double sn, double theta) { return sn * std::tan(theta + m.phi) + m.c_w1; }
double eta_t(const Mortar& m, double theta) { return m.eta / std::cos(theta); }
// (2-14) / (5-23): the post-failure stress at rate g after a shearing time t - t_f.
double eq_2_14(const Mortar& m, double sn, double g, double t_since_failure) {
  const double th = m.theta_f * std::exp(-m.kappa * g * t_since_failure);
  return sn * std::tan(th + m.phi) + m.c_w1 + m.eta / std::cos(th) * g;
}

// Parameter values: the mortar's, the declared defaults, then `extra` (choices by word).
cf::ParamValues params(const Mortar& m, std::map<std::string, std::string> extra = {}) {
  std::map<std::string, double> v{{"gamma_dot_f", m.gdf}, {"eta", m.eta},         {"c_w1", m.c_w1},
                                  {"phi", m.phi},         {"theta_f", m.theta_f}, {"kappa", m.kappa}};
  for (const auto& p : plugin().info.params) {
    if (!v.count(p.name)) v[p.name] = p.default_value;
    if (auto it = extra.find(p.name); it != extra.end()) {
      if (p.choices.empty()) v[p.name] = std::stod(it->second);
      else v[p.name] = static_cast<double>(std::find(p.choices.begin(), p.choices.end(), it->second) - p.choices.begin());
    }
  }
  return cf::ParamValues(v);
}

// n particles of one material with their state, stepped like the engine steps them.
class Particles {
 public:
  Particles(const cf::ParamValues& p, std::size_t n) : law_(plugin().info.make_constitutive(p)), n_(n) {
    for (std::size_t f = 0; f < plugin().info.fields.size(); ++f) state_.emplace_back(n, -1.0);
    for (auto& s : state_) ptr_.push_back(s.data());
    law_->init_state(n, ptr_.data());
  }
  // One evaluation; every particle at rate g[i] (or g[0] for all) and normal stress sn.
  std::vector<double> eval(std::vector<double> g, double sn, bool commit, double dt) {
    if (g.size() == 1) g.assign(n_, g[0]);
    std::vector<double> sigma(n_, sn), mu(n_, std::nan(""));
    yielded_.assign(n_, 0xAB);
    cf::ConstitutiveBatch b;
    b.n = n_, b.dt = dt, b.commit = commit, b.shear_rate = g.data(), b.normal_stress = sigma.data();
    b.mu_app = mu.data(), b.yielded = yielded_.data(), b.state = ptr_.data();
    law_->evaluate(b);
    return mu;
  }
  double step(double g, double sn, double dt) { return eval({g}, sn, true, dt)[0]; }
  double peek(double g, double sn) { return eval({g}, sn, false, 0)[0]; }
  double field(const std::string& name, std::size_t i = 0) const {
    const auto& f = plugin().info.fields;
    for (std::size_t k = 0; k < f.size(); ++k)
      if (f[k].name == name) return state_[k][i];
    throw std::runtime_error("no field " + name);
  }
  std::uint8_t yielded(std::size_t i = 0) const { return yielded_[i]; }
  const std::vector<std::vector<double>>& state() const { return state_; }
  const cf::ConstitutiveLaw& law() const { return *law_; }

 private:
  std::unique_ptr<cf::ConstitutiveLaw> law_;
  std::size_t n_;
  std::vector<std::vector<double>> state_;
  std::vector<double*> ptr_;
  std::vector<std::uint8_t> yielded_;
};

}  // namespace

TEST(VgmPlugin, ConstantRateReproducesEq2_14AgainstShearingTime) {
  // At constant gamma_dot and sigma_n, step k evaluates with t - t_f = k dt, both theta forms.
  const double sn = kNo5.sigma_n_table, g = 2.0, dt = 1e-3;
  for (const char* form : {"accumulated", "literal"}) {
    Particles p(params(kNo5, {{"theta_update", form}}), 1);
    double previous_tau_fs = std::numeric_limits<double>::infinity(), previous_eta_t = previous_tau_fs;
    for (int k = 0; k < 2000; ++k) {
      const double tau = p.step(g, sn, dt) * g, ref = eq_2_14(kNo5, sn, g, k * dt);
      ASSERT_NEAR(tau, ref, 1e-12 * ref) << form << ", step " << k;
      ASSERT_EQ(p.yielded(), 1);
      const double th = kNo5.theta_f * std::exp(-kNo5.kappa * g * k * dt);
      ASSERT_NEAR(p.field("tau_f_star"), tau_f_star(kNo5, sn, th), 1e-12 * ref) << form << ", step " << k;
      ASSERT_NEAR(p.field("eta_t"), eta_t(kNo5, th), 1e-12 * kNo5.eta) << form << ", step " << k;
      // Figs. 5.6-5.8: both fall with flowing time.
      ASSERT_LT(p.field("tau_f_star"), previous_tau_fs);
      ASSERT_LT(p.field("eta_t"), previous_eta_t);
      previous_tau_fs = p.field("tau_f_star"), previous_eta_t = p.field("eta_t");
    }
    EXPECT_NEAR(p.field("shear_strain"), g * 2000 * dt, 1e-12);
    EXPECT_NEAR(p.field("shearing_time"), 2000 * dt, 1e-12);
    // Over these 2 s (Gamma = 4) tau_f* falls from 1538 Pa to about 780 Pa for mortar No.5.
    EXPECT_NEAR(p.field("tau_f_star"), tau_f_star(kNo5, sn, theta_of(kNo5, g * 1999 * dt)), 1e-9);
    EXPECT_LT(p.field("tau_f_star"), 0.6 * kNo5.tau_f_table);
  }
}

TEST(VgmPlugin, SteppedRateFollowsTheAccumulatedStrainAndReturnKeepsIt) {
  const Mortar& m = kNo6;
  const double sn = 2000, dt = 1e-3;
  Particles p(params(m), 1);
  // 1 s at 1 1/s, then 0.5 s at 3 1/s: Gamma = 1 + 1.5.
  for (int k = 0; k < 1000; ++k) p.step(1.0, sn, dt);
  for (int k = 0; k < 500; ++k) {
    const double strain = 1.0 + 3.0 * k * dt;
    const double th = theta_of(m, strain);
    const double ref = tau_f_star(m, sn, th) / 3.0 + eta_t(m, th);
    ASSERT_NEAR(p.step(3.0, sn, dt), ref, 1e-11 * ref) << "step " << k << " at 3 1/s";
  }
  const double strain = 2.5;
  EXPECT_NEAR(p.field("shear_strain"), strain, 1e-11);
  // Slowing to 0.01 1/s (< gamma_dot_f = 0.18): the stress of the failed branch,
  // (tau_f*/gdf + eta_t) 0.01, is far below tau_f: back on the pre-failure line, Gamma kept.
  const double mu_pre = tau_f(m, sn) / m.gdf;
  for (int k = 0; k < 200; ++k) {
    ASSERT_NEAR(p.step(0.01, sn, dt), mu_pre, 1e-12 * mu_pre) << k;
    ASSERT_EQ(p.yielded(), 0);
  }
  EXPECT_EQ(p.field("failed"), 0);
  EXPECT_NEAR(p.field("shear_strain"), strain, 1e-11);
  EXPECT_NEAR(p.field("theta"), theta_of(m, strain), 1e-14);
  // Sheared again: failed at once, with the kept Gamma (theta is not reset to theta_f).
  const double th = theta_of(m, strain);
  const double ref = tau_f_star(m, sn, th) / 1.0 + eta_t(m, th);
  EXPECT_NEAR(p.step(1.0, sn, dt), ref, 1e-11 * ref);
  EXPECT_EQ(p.yielded(), 1);
  EXPECT_LT(ref, tau_f(m, sn) / 1.0 + eta_t(m, m.theta_f) - 50);  // memory matters: > 50 Pa below a fresh start
  EXPECT_NEAR(p.field("shear_strain"), strain + 1.0 * dt, 1e-11);
}

TEST(VgmPlugin, SteppedRateWithTheLiteralFormUsesTheCurrentRateTimesTheShearingTime) {
  const Mortar& m = kNo6;
  const double sn = 2000, dt = 1e-3;
  Particles p(params(m, {{"theta_update", "literal"}}), 1);
  for (int k = 0; k < 1000; ++k) p.step(1.0, sn, dt);
  // theta = theta_f exp(-kappa 3 (t - t_f)) with t - t_f = 1 s: the first second counts at 3 1/s.
  const double th = m.theta_f * std::exp(-m.kappa * 3.0 * 1.0);
  const double ref = tau_f_star(m, sn, th) / 3.0 + eta_t(m, th);
  EXPECT_NEAR(p.step(3.0, sn, dt), ref, 1e-11 * ref);
  // ... which differs from the accumulated form (Gamma = 1 there).
  const double acc = tau_f_star(m, sn, theta_of(m, 1.0)) / 3.0 + eta_t(m, theta_of(m, 1.0));
  EXPECT_GT(std::abs(ref - acc), 10.0);
  EXPECT_NEAR(p.field("shearing_time"), 1.001, 1e-12);
  EXPECT_NEAR(p.field("shear_strain"), 1.003, 1e-12);
}

TEST(VgmPlugin, StressRuleKeepsAFreshlyFailedParticleFailedBelowTheFailureRate) {
  // Failed with Gamma ~ 0 (one step of 1e-9 s), then slowed below gamma_dot_f: the stress rule keeps
  // it failed while (tau_f*/gdf + eta_t) g >= tau_f, i.e. down to g_r = tau_f gdf / (tau_f* + eta_t
  // gdf) (0.905 gdf for No.5); the rate rule returns it at gdf.
  const Mortar& m = kNo5;
  const double sn = m.sigma_n_table;
  const double g_r = tau_f(m, sn) * m.gdf / (tau_f(m, sn) + eta_t(m, m.theta_f) * m.gdf);
  EXPECT_NEAR(g_r / m.gdf, 0.905, 0.001);
  for (const char* rule : {"stress", "rate"}) {
    for (double g : {0.95 * m.gdf, g_r * (1 + 1e-6), g_r * (1 - 1e-6)}) {
      Particles p(params(m, {{"branch_rule", rule}}), 1);
      p.step(1.5 * m.gdf, sn, 1e-9);
      ASSERT_EQ(p.field("failed"), 1);
      const double mu = p.step(g, sn, 1e-9);
      const bool expect_failed = std::string(rule) == "stress" && g > g_r;
      EXPECT_EQ(p.yielded(), expect_failed ? 1 : 0) << rule << " at " << g / m.gdf << " gdf";
      const double ref = expect_failed ? tau_f(m, sn) / m.gdf + eta_t(m, m.theta_f) : tau_f(m, sn) / m.gdf;
      EXPECT_NEAR(mu, ref, 1e-6 * ref) << rule << " at " << g / m.gdf << " gdf";
    }
  }
}

TEST(VgmPlugin, StressRuleDoesNotChatterWhenTheDecayedBranchLiesBelowTauF) {
  // After Gamma = 2, tau_f* + eta_t g < tau_f just above gdf: compared literally the particle would
  // return (post-failure stress < tau_f) and fail again (pre-failure stress >= tau_f) step after
  // step. The hysteresis keeps it failed above gdf and returned below.
  const Mortar& m = kNo5;
  const double sn = m.sigma_n_table, dt = 1e-3;
  Particles p(params(m), 1);
  for (int k = 0; k < 200; ++k) p.step(10.0, sn, dt);  // Gamma = 2
  const double th = theta_of(m, 2.0), up = 1.05 * m.gdf, down = 0.95 * m.gdf;
  ASSERT_LT(tau_f_star(m, sn, th) + eta_t(m, th) * up, tau_f(m, sn));  // the literal rule would return it ...
  ASSERT_GE(tau_f(m, sn) / m.gdf * up, tau_f(m, sn));                  // ... and fail it again
  for (int k = 0; k < 100; ++k) {
    const double mu = p.step(up, sn, 1e-6);
    ASSERT_EQ(p.yielded(), 1) << k;
    const double th_k = theta_of(m, 2.0 + up * 1e-6 * k);
    ASSERT_NEAR(mu, tau_f_star(m, sn, th_k) / up + eta_t(m, th_k), 1e-9 * mu) << k;
  }
  for (int k = 0; k < 100; ++k) {
    ASSERT_NEAR(p.step(down, sn, 1e-6), tau_f(m, sn) / m.gdf, 1e-9 * tau_f(m, sn) / m.gdf) << k;
    ASSERT_EQ(p.yielded(), 0) << k;
  }
  // Stress against rate across gdf with this state: it drops at failure (why `monotone` is exempt).
  EXPECT_LT(p.peek(m.gdf, sn) * m.gdf, p.peek(m.gdf * (1 - 1e-9), sn) * m.gdf * (1 - 1e-9) - 100);
}

TEST(VgmPlugin, RateRuleFailsExactlyAtTheFailureRateWhateverTheHistory) {
  const Mortar& m = kNo7;
  const double sn = 1000;
  Particles p(params(m, {{"branch_rule", "rate"}}), 1);
  for (double g : {0.0, 0.5 * m.gdf, m.gdf * (1 - 1e-12), m.gdf, 2 * m.gdf, m.gdf * (1 - 1e-12), 0.0, m.gdf}) {
    p.step(g, sn, 1e-3);
    EXPECT_EQ(p.yielded(), g >= m.gdf ? 1 : 0) << g;
  }
  // Gamma grew only while failed: gdf 1e-3 + 2 gdf 1e-3 + gdf 1e-3.
  EXPECT_NEAR(p.field("shear_strain"), 4 * m.gdf * 1e-3, 1e-15);
}

TEST(VgmPlugin, FreshFlowCurveJumpsUpByEtaTGammaDotFAtFailure) {
  // (5-23) against (5-25): at gdf the branches differ by eta_t gdf = 161, 101, 73 Pa for No.5-7 (fresh state).
  const double spec_jump[] = {161, 101, 73};
  int k = 0;
  for (const Mortar* m : {&kNo5, &kNo6, &kNo7}) {
    Particles p(params(*m), 1);
    const double sn = m->sigma_n_table;
    const double below = p.peek(m->gdf * (1 - 1e-12), sn) * m->gdf * (1 - 1e-12), at = p.peek(m->gdf, sn) * m->gdf;
    EXPECT_NEAR(below, tau_f(*m, sn), 1e-9 * below);
    EXPECT_NEAR(at - below, eta_t(*m, m->theta_f) * m->gdf, 1e-9 * at);
    EXPECT_NEAR(at - below, spec_jump[k++], 0.5) << m->preset;  // the values above are rounded to 1 Pa
  }
}

TEST(VgmPlugin, ZeroNormalStressLeavesTheCohesionAlone) {
  // sigma_n = 0: tau_f = tau_f* = C_w1 whatever theta; only eta_t decays.
  const Mortar& m = kNo6;
  Particles p(params(m), 1);
  EXPECT_NEAR(p.peek(0.0, 0), m.c_w1 / m.gdf, 1e-12 * m.c_w1 / m.gdf);
  EXPECT_NEAR(p.peek(0.5 * m.gdf, 0), m.c_w1 / m.gdf, 1e-12 * m.c_w1 / m.gdf);
  const double g = 1.0, dt = 1e-2;
  for (int k = 0; k < 300; ++k) {
    const double tau = p.step(g, 0, dt) * g, th = theta_of(m, g * k * dt);
    ASSERT_NEAR(tau, m.c_w1 + m.eta / std::cos(th) * g, 1e-12 * tau) << k;
    ASSERT_EQ(p.field("tau_f_star"), m.c_w1);
  }
  EXPECT_LT(p.field("eta_t"), eta_t(m, m.theta_f) - 3);  // 562.1 -> 558.0 Pa.s
}

TEST(VgmPlugin, LongShearingTendsToEq3_7) {
  // theta -> 0: tau = sigma_n tan(phi) + C_w1 + eta gamma_dot (3-7).
  for (const Mortar* m : {&kNo5, &kNo6, &kNo7}) {
    Particles p(params(*m), 1);
    const double sn = m->sigma_n_table;
    for (int k = 0; k < 100; ++k) p.step(10.0, sn, 0.1);  // Gamma = 100: theta_f e^-70 at the least
    EXPECT_LT(p.field("theta"), 1e-30);
    for (double g : {m->gdf, 1.0, 10.0, 100.0}) {
      const double ref = sn * std::tan(m->phi) + m->c_w1 + m->eta * g;
      EXPECT_NEAR(p.peek(g, sn) * g, ref, 1e-12 * ref) << m->preset << " at " << g;
    }
  }
}

TEST(VgmPlugin, PredictorLeavesTheStateUntouched) {
  const Mortar& m = kNo5;
  const double sn = 2000;
  Particles p(params(m), 4);
  for (int k = 0; k < 50; ++k) p.eval({0.1, 0.3, 2.0, 5.0}, sn, true, 1e-2);
  const auto before = p.state();
  const double strain_before = p.field("shear_strain", 3);
  const auto mu1 = p.eval({0.0, 0.19, 0.25, 7.0}, sn, false, 1.0);
  const auto mu2 = p.eval({0.0, 0.19, 0.25, 7.0}, sn, false, 1.0);
  for (std::size_t f = 0; f < before.size(); ++f)
    for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(std::memcmp(&before[f][i], &p.state()[f][i], sizeof(double)), 0) << f << " " << i;
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(std::memcmp(&mu1[i], &mu2[i], sizeof(double)), 0) << i;
  // The same rates committed do move Gamma of the failed particles.
  p.eval({0.0, 0.19, 0.25, 7.0}, sn, true, 1.0);
  EXPECT_NEAR(p.field("shear_strain", 3), strain_before + 7.0, 1e-12);
  // The kit's own predictor check, on each preset's fresh state.
  for (const Mortar* mm : {&kNo5, &kNo6, &kNo7}) {
    conf::LawCase c;
    c.plugin = "vgm";
    c.dirs = {CFSIM_PLUGIN_DIR};
    c.params = params(*mm).all();
    const conf::LoadedLaw L = conf::load(c);
    ASSERT_TRUE(L.ok()) << L.error;
    EXPECT_TRUE(conf::check_predictor_pure(L, mm->sigma_n_table));
    EXPECT_TRUE(conf::check_monotone(L, mm->sigma_n_table)) << "fresh state: the stress rises at failure";
    EXPECT_FALSE(conf::check_continuous(L, mm->sigma_n_table)) << "the jump at gamma_dot_f is the reason for the exemption";
  }
}

TEST(VgmPlugin, PresetsReproduceTheFailureStressOfTable5_1) {
  // tau_f = mu_pre gdf at the sigma_n of the test; the table rounds tau_f to 1 Pa: within 0.5 Pa.
  for (const Mortar* m : {&kNo5, &kNo6, &kNo7}) {
    const cf::RunModel s = resolve_scene(one_material_scene("vgm", std::string(", preset: ") + m->preset), "vgm_preset.yaml");
    const auto& v = s.material_law(0).values;
    const cf::ParamValues expected = params(*m);
    for (const auto& [k, x] : expected.all()) EXPECT_EQ(v[k], x) << m->preset << " " << k;
    const auto& law = *s.material_law(0).constitutive;
    double g = 0.5 * m->gdf, sn = m->sigma_n_table, mu = 0;
    std::uint8_t y = 0;
    std::vector<double> st(plugin().info.fields.size());
    std::vector<double*> ptr;
    for (auto& x : st) ptr.push_back(&x);
    law.init_state(1, ptr.data());
    cf::ConstitutiveBatch b;
    b.n = 1, b.dt = 1e-3, b.commit = true, b.shear_rate = &g, b.normal_stress = &sn, b.mu_app = &mu, b.yielded = &y;
    b.state = ptr.data();
    law.evaluate(b);
    EXPECT_NEAR(mu * m->gdf, m->tau_f_table, 0.5) << m->preset;
    const auto& f = plugin().info.fields;
    const auto at = std::find_if(f.begin(), f.end(), [](const cf::FieldSpec& fs) { return fs.name == "tau_f_star"; }) - f.begin();
    EXPECT_NEAR(st[at], m->tau_f_table, 0.5) << m->preset << ": tau_f* of a fresh particle is tau_f";
    EXPECT_EQ(y, 0);
  }
}

TEST(VgmPlugin, SceneOverridesAPresetKeyByKey) {
  const cf::RunModel s = resolve_scene(one_material_scene("vgm", ", preset: mortar_no5, kappa: 1.8, branch_rule: rate, theta_update: literal"),
                    "vgm_override.yaml");
  const auto& v = s.material_law(0).values;
  EXPECT_EQ(v["kappa"], 1.8);
  EXPECT_EQ(v["eta"], 772);
  EXPECT_EQ(v["branch_rule"], 1);
  EXPECT_EQ(v["theta_update"], 1);
  EXPECT_EQ(v["rebuild_rate"], 0);
  EXPECT_THROW(resolve_scene(one_material_scene("vgm", ", preset: mortar_no5, branch_rule: strain"), "b.yaml"), cf::InputError);
  // Without a preset every material parameter is required.
  EXPECT_THROW(resolve_scene(one_material_scene("vgm", ", c_w1: 100"), "c.yaml"), cf::InputError);
  // tan(theta_f + phi) must be finite: refused by the factory, located.
  try {
    resolve_scene(one_material_scene("vgm", ", preset: mortar_no5, theta_f: 1.0, phi: 0.6"), "d.yaml");
    ADD_FAILURE() << "accepted theta_f + phi > pi/2";
  } catch (const cf::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("theta_f + phi must be below pi/2"), std::string::npos) << e.what();
  }
}

TEST(VgmPlugin, RebuildRateRelaxesTheStrainOffTheFailedBranch) {
  const Mortar& m = kNo6;
  const double sn = 1000;
  for (double r : {0.0, 0.5}) {
    Particles p(params(m, {{"rebuild_rate", std::to_string(r)}}), 1);
    for (int k = 0; k < 100; ++k) p.step(2.0, sn, 1e-2);  // Gamma = 2
    for (int k = 0; k < 300; ++k) p.step(0.0, sn, 1e-2);  // 3 s at rest
    EXPECT_NEAR(p.field("shear_strain"), 2.0 * std::exp(-r * 3.0), 1e-12) << r;
    EXPECT_NEAR(p.field("shearing_time"), 1.0 * std::exp(-r * 3.0), 1e-12) << r;
  }
}

TEST(VgmPlugin, MaxViscosityIsTheBoundAt100kPa) {
  const Mortar& m = kNo5;
  Particles p(params(m), 1);
  const double bound = p.law().max_viscosity();
  EXPECT_NEAR(bound, (1e5 * std::tan(m.theta_f + m.phi) + m.c_w1) / m.gdf + eta_t(m, m.theta_f), 1e-9 * bound);
  // The largest mu_app at sigma_n = 1e5 Pa: a fresh particle at failure. Nothing above it below 1e5 Pa,
  // fresh or sheared, on either branch.
  EXPECT_NEAR(p.peek(m.gdf, 1e5), bound, 1e-12 * bound);
  for (double sn : {0.0, 2412.0, 1e5})
    for (double g : rates_with_zero()) ASSERT_LE(p.peek(g, sn), bound * (1 + 1e-15)) << sn << " " << g;
  for (int k = 0; k < 10; ++k) p.step(1.0, 1e5, 0.1);
  for (double g : rates_with_zero()) ASSERT_LE(p.peek(g, 1e5), bound) << g;
}

TEST(VgmPlugin, SchemaHasUnitsRangesChoicesAndOutputFields) {
  const auto& info = plugin().info;
  const auto find = param_lookup(info);
  const std::map<std::string, std::string> units{{"c_w1", "Pa"}, {"phi", "rad"},      {"theta_f", "rad"},      {"kappa", ""},
                                                 {"eta", "Pa.s"}, {"gamma_dot_f", "1/s"}, {"rebuild_rate", "1/s"}};
  for (const auto& [name, unit] : units) EXPECT_EQ(find(name).unit, unit) << name;
  for (const char* req : {"c_w1", "phi", "theta_f", "kappa", "eta", "gamma_dot_f"}) EXPECT_TRUE(find(req).required()) << req;
  EXPECT_EQ(find("rebuild_rate").default_value, 0);
  EXPECT_EQ(find("branch_rule").choices, (std::vector<std::string>{"stress", "rate"}));
  EXPECT_EQ(find("theta_update").choices, (std::vector<std::string>{"accumulated", "literal"}));
  EXPECT_EQ(find("branch_rule").default_value, 0);
  EXPECT_EQ(find("theta_update").default_value, 0);
  EXPECT_FALSE(find("gamma_dot_f").min_inclusive);
  EXPECT_EQ(find("phi").max, 0.5 * std::numbers::pi);
  EXPECT_FALSE(find("phi").max_inclusive);
  EXPECT_TRUE(info.needs_normal_stress);
  std::vector<std::string> out;
  for (const auto& f : info.fields)
    if (f.output) out.push_back(f.name);
  for (const char* f : {"tau_f_star", "eta_t", "theta", "failed", "shear_strain"})
    EXPECT_NE(std::find(out.begin(), out.end(), f), out.end()) << f;
  EXPECT_EQ(info.conformance_exemptions.size(), 2u);
  EXPECT_TRUE(info.conformance_exemptions.count("monotone"));
  EXPECT_TRUE(info.conformance_exemptions.count("continuous"));
  ASSERT_EQ(info.presets.size(), 3u);
}
