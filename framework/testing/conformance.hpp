// cfsim conformance kit: the checks every constitutive-law plugin must pass (GoogleTest,
// header-only). Installed as <prefix>/include/cfsim/testing/conformance.hpp.
//
// Use it from ONE .cpp file of a test program linked with GTest::gtest_main (and -ldl; other files
// may include it after #define CFSIM_CONFORMANCE_NO_SUITE, for the check functions alone):
//
//   #include "testing/conformance.hpp"
//   INSTANTIATE_TEST_SUITE_P(MyLaws, ConstitutiveLawConformance,
//       ::testing::Values(cf::conformance::LawCase{"herschel_bulkley",
//                                                  {{"yield_stress", 20}, {"consistency", 5}, {"flow_index", 0.6}}}),
//       cf::conformance::case_name);
//
// A case names a plugin (loaded with dlopen from LawCase::dirs, then $CFSIM_PLUGIN_PATH, then the
// CFSIM_PLUGIN_DIR macro if the test program defines it) and the parameter values to test it with
// (SI; the others take their declared defaults; every value is checked against the declared
// range, as a scene would).
//
// The checks (the names are what PluginInfo::conformance_exemptions may list):
//   finite_at_rest     mu_app(0) is finite and > 0
//   finite_positive    mu_app finite and > 0 over gamma_dot = 1e-6 .. 1e6 1/s; every `yielded` is 0 or 1
//   continuous         tau = mu_app gamma_dot has no jump on [0, 1e6] (bisection down to 1e-13 relative width)
//   monotone           tau never decreases with gamma_dot
//   predictor_pure     evaluate(commit = false) changes no state field and no input, and repeats bit for bit
//   engine_flow_curve  the SPH engine, given v_x = g0 y (and a rotated pure shear), computes gamma_dot = g0
//                      to 1e-6 relative at every particle and fills mu_app with the law's own mu_app(g0)
// A law exempt from a check declares {"check", "why"}; the kit skips exactly that check and prints
// why. An exemption naming no check of this list fails the DeclaredExemptionsAreKnown test.
//
// For a law's own unit tests the kit also evaluates a law the plugin's factory built, directly:
// evaluate_law(law, rates) (mu_app and yielded over a batch of shear rates) and mu_at(law, rate).
//
// The engine check runs the engine in-process and therefore needs the engine's headers and library
// (cfsim's own tree: link cfcore). Built against the installed package alone, which ships only the
// plugin API, the kit cannot run it and reports the test as skipped, saying so; define
// CFSIM_CONFORMANCE_ENGINE to 0 or 1 to force the choice.
#pragma once

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "plugin/plugin_api.hpp"
#include "testing/plugin_loading.hpp"

#ifndef CFSIM_CONFORMANCE_ENGINE
#if __has_include("scene/scene.hpp") && __has_include("methods/sph/sph.hpp") && __has_include("plugin/registry.hpp")
#define CFSIM_CONFORMANCE_ENGINE 1
#else
#define CFSIM_CONFORMANCE_ENGINE 0
#endif
#endif

#if CFSIM_CONFORMANCE_ENGINE
#include "core/particle_store.hpp"
#include "methods/sph/sph.hpp"
#include "plugin/registry.hpp"
#include "scene/scene.hpp"
#endif

namespace cf::conformance {

inline const std::vector<std::string>& check_names() {
  static const std::vector<std::string> names = {"finite_at_rest", "finite_positive", "continuous",
                                                 "monotone",       "predictor_pure",  "engine_flow_curve"};
  return names;
}

// One law under test.
struct LawCase {
  std::string plugin;                    // constitutive plugin name
  std::map<std::string, double> params;  // SI values; undeclared names are an error
  std::string label;                     // test-name suffix (default: the plugin name)
  std::vector<std::string> dirs;         // searched first for cfplugin_constitutive_<plugin>.so
  double normal_stress = 1000;           // sigma_n handed to laws that ask for it, Pa
  std::vector<double> engine_rates = {1e-3, 1.0, 100.0};  // g0 of the simple-shear scenes, 1/s
  double density = 2000;                 // of the simple-shear material, kg/m^3
  // Instead of a library: a registration built in-process (for testing the kit itself). The
  // engine check needs a library and is skipped for such a case.
  std::function<PluginInfo()> in_process;
};

inline std::string case_name(const ::testing::TestParamInfo<LawCase>& info) {
  return detail::test_name(info.param.label, info.param.plugin);
}

inline void PrintTo(const LawCase& c, std::ostream* os) {
  *os << c.plugin;
  for (const auto& [k, v] : c.params) *os << " " << k << "=" << v;
}

using LoadedLaw = Loaded<ConstitutiveLaw>;

// Loads and builds the law of a case, resolving its parameters the way a scene does.
inline LoadedLaw load(const LawCase& c) {
  return detail::load_law<ConstitutiveLaw>(
      PluginKind::constitutive, c, [](const PluginInfo& i) -> const auto& { return i.make_constitutive; },
      [](const PluginInfo&) { return std::string(); });
}

// Result of one evaluation of a batch.
struct Sample {
  std::vector<double> mu;
  std::vector<std::uint8_t> yielded;
  std::vector<std::vector<double>> state;  // per declared field, after the call
  std::vector<std::vector<double>> state_before;
};

namespace detail {

// A batch over `rates` whose outputs are s.mu and s.yielded, pre-filled with values the law must
// overwrite (NaN, and 0xAB where 0 or 1 belongs); commit = false, dt = 0, no normal stress, no state.
inline ConstitutiveBatch output_batch(const std::vector<double>& rates, Sample& s) {
  s.mu.assign(rates.size(), std::numeric_limits<double>::quiet_NaN());
  s.yielded.assign(rates.size(), 0xAB);
  ConstitutiveBatch b;
  b.n = rates.size();
  b.shear_rate = rates.data();
  b.mu_app = s.mu.data();
  b.yielded = s.yielded.data();
  return b;
}

}  // namespace detail

// Evaluates the law on `rates`, each particle with a fresh state from init_state().
inline Sample evaluate(const LoadedLaw& L, const std::vector<double>& rates, double sigma_n, bool commit = false,
                       double dt = 0) {
  const std::size_t n = rates.size();
  Sample s;
  ConstitutiveBatch b = detail::output_batch(rates, s);
  for (const auto& f : L.info.fields) s.state.emplace_back(n * static_cast<std::size_t>(f.components), 0.0);
  std::vector<double*> ptr;
  for (auto& st : s.state) ptr.push_back(st.data());
  if (!ptr.empty()) L.law->init_state(n, ptr.data());
  s.state_before = s.state;
  std::vector<double> sn(n, sigma_n);
  b.dt = dt;
  b.commit = commit;
  b.normal_stress = L.info.needs_normal_stress ? sn.data() : nullptr;
  b.state = ptr.empty() ? nullptr : ptr.data();
  L.law->evaluate(b);
  return s;
}

inline double mu_at(const LoadedLaw& L, double rate, double sigma_n) { return evaluate(L, {rate}, sigma_n).mu[0]; }

// For a law's own unit tests, on a law its factory built (no LawCase, no loading): `law` evaluated
// on `rates` in one batch, with commit = false, dt = 0, no normal stress and no state fields (a law
// that declares state fields or asks for sigma_n goes through evaluate(LoadedLaw, ...)). mu and
// yielded start as NaN and 0xAB, so a value the law does not write cannot pass for one it did.
inline Sample evaluate_law(const ConstitutiveLaw& law, const std::vector<double>& rates) {
  Sample s;
  law.evaluate(detail::output_batch(rates, s));
  return s;
}

inline double mu_at(const ConstitutiveLaw& law, double rate) { return evaluate_law(law, {rate}).mu[0]; }

// gamma_dot = 1e-6 .. 1e6 1/s, `per_decade` points per decade.
inline std::vector<double> sweep(int per_decade = 20) {
  std::vector<double> r;
  for (int k = -6 * per_decade; k <= 6 * per_decade; ++k) r.push_back(std::pow(10.0, double(k) / per_decade));
  return r;
}

// ---- the checks, usable on their own -------------------------------------------------------------

inline ::testing::AssertionResult check_finite_at_rest(const LoadedLaw& L, double sigma_n) {
  const double mu = mu_at(L, 0.0, sigma_n);
  if (std::isfinite(mu) && mu > 0) return ::testing::AssertionSuccess() << "mu_app(0) = " << mu << " Pa.s";
  return ::testing::AssertionFailure() << "mu_app(0) = " << mu << " Pa.s: must be finite and > 0";
}

inline ::testing::AssertionResult check_finite_positive(const LoadedLaw& L, double sigma_n) {
  const auto rates = sweep();
  const Sample s = evaluate(L, rates, sigma_n);
  for (std::size_t k = 0; k < rates.size(); ++k) {
    if (!std::isfinite(s.mu[k]) || !(s.mu[k] > 0))
      return ::testing::AssertionFailure() << "mu_app(" << rates[k] << " 1/s) = " << s.mu[k] << ": must be finite and > 0";
    if (s.yielded[k] > 1)
      return ::testing::AssertionFailure() << "yielded[" << k << "] = " << int(s.yielded[k]) << " at " << rates[k]
                                           << " 1/s: the law must write 0 or 1 for every particle";
  }
  return ::testing::AssertionSuccess();
}

inline double stress(const LoadedLaw& L, double rate, double sigma_n) { return mu_at(L, rate, sigma_n) * rate; }

// No jump in tau on [0, 1e6]: every interval of the sweep whose stress change is above
// rel_tol (|tau_a| + |tau_b|) + 1e-12 max|tau| is bisected, keeping the half that changes more,
// down to a width of 1e-13 relative; a jump keeps its size under bisection, while the change of a
// continuous function vanishes.
inline ::testing::AssertionResult check_continuous(const LoadedLaw& L, double sigma_n, double rel_tol = 1e-9) {
  std::vector<double> rates = sweep(10);
  rates.insert(rates.begin(), 0.0);
  const Sample s = evaluate(L, rates, sigma_n);
  double tau_max = 0;
  for (std::size_t k = 0; k < rates.size(); ++k) tau_max = std::max(tau_max, std::abs(s.mu[k] * rates[k]));
  const double abs_tol = 1e-12 * tau_max + 1e-300;
  auto small = [&](double x, double y) { return std::abs(x - y) <= rel_tol * (std::abs(x) + std::abs(y)) + abs_tol; };
  for (std::size_t k = 0; k + 1 < rates.size(); ++k) {
    double a = rates[k], b = rates[k + 1];
    double ta = stress(L, a, sigma_n), tb = stress(L, b, sigma_n);
    for (int it = 0; it < 200 && !small(ta, tb) && b - a > 1e-13 * b; ++it) {
      const double m = 0.5 * (a + b), tm = stress(L, m, sigma_n);
      if (std::abs(tm - ta) >= std::abs(tb - tm)) b = m, tb = tm;
      else a = m, ta = tm;
    }
    if (!small(ta, tb))
      return ::testing::AssertionFailure() << "tau jumps from " << ta << " Pa to " << tb << " Pa between gamma_dot = " << a
                                           << " and " << b << " 1/s";
  }
  return ::testing::AssertionSuccess();
}

inline ::testing::AssertionResult check_monotone(const LoadedLaw& L, double sigma_n) {
  std::vector<double> rates = sweep(20);
  rates.insert(rates.begin(), 0.0);
  const Sample s = evaluate(L, rates, sigma_n);
  for (std::size_t k = 0; k + 1 < rates.size(); ++k) {
    const double t0 = s.mu[k] * rates[k], t1 = s.mu[k + 1] * rates[k + 1];
    if (t1 < t0 - 1e-12 * std::abs(t0))
      return ::testing::AssertionFailure() << "tau falls from " << t0 << " Pa at " << rates[k] << " 1/s to " << t1 << " Pa at "
                                           << rates[k + 1] << " 1/s";
  }
  return ::testing::AssertionSuccess();
}

inline ::testing::AssertionResult check_predictor_pure(const LoadedLaw& L, double sigma_n) {
  const std::vector<double> rates = [] {
    std::vector<double> r{0.0};
    for (int k = -6; k <= 6; ++k) r.push_back(std::pow(10.0, k)), r.push_back(3 * std::pow(10.0, k));
    return r;
  }();
  const std::vector<double> rates_copy = rates;
  const Sample a = evaluate(L, rates, sigma_n, false, 1e-3);
  if (rates != rates_copy) return ::testing::AssertionFailure() << "the law wrote into the shear-rate input";
  for (std::size_t f = 0; f < a.state.size(); ++f)
    for (std::size_t i = 0; i < a.state[f].size(); ++i)
      if (std::memcmp(&a.state[f][i], &a.state_before[f][i], sizeof(double)) != 0)
        return ::testing::AssertionFailure() << "evaluate(commit = false) changed state field '" << L.info.fields[f].name << "' ["
                                             << i << "] from " << a.state_before[f][i] << " to " << a.state[f][i];
  const Sample b = evaluate(L, rates, sigma_n, false, 1e-3);
  for (std::size_t i = 0; i < rates.size(); ++i)
    if (std::memcmp(&a.mu[i], &b.mu[i], sizeof(double)) != 0 || a.yielded[i] != b.yielded[i])
      return ::testing::AssertionFailure() << "two predictor evaluations at " << rates[i] << " 1/s differ: " << a.mu[i] << " vs "
                                           << b.mu[i];
  return ::testing::AssertionSuccess();
}

#if CFSIM_CONFORMANCE_ENGINE
// A block of fluid with an imposed linear velocity field v = A x (A = g0 R S R^T, S the simple or
// pure shear matrix, R a rotation by `angle`), one engine step of 1e-14 s (so that nothing moves),
// then gamma_dot and mu_app read back from the particle store.
struct EngineShear {
  bool simple = true;  // v_x = g0 y in a box periodic in x; else pure shear g0/2 (y, x), rotated
  double angle = 0;    // radians (pure shear only)
  double velocity_scale = 1;  // the field imposed is velocity_scale times the one of rate g0 (kit self-test)
};

inline std::string engine_scene(const LoadedLaw& L, const LawCase& c, const EngineShear& kind) {
  std::ostringstream y;
  y.precision(17);
  y << "name: conformance_simple_shear\nmethod: sph\ndimension: 2\n";
  if (kind.simple) y << "domain: {min: [-0.1, -0.1], max: [0.1, 0.1], periodic: [x]}\n";
  else y << "domain: {min: [-0.2, -0.2], max: [0.2, 0.2]}\n";
  y << "sph: {spacing: 0.01, smoothing_ratio: 1.3, sound_speed: 10}\n";
  y << "materials:\n  m: {law: " << L.info.name << ", density: " << c.density;
  for (const auto& p : L.info.params) {
    y << ", " << p.name << ": ";
    if (!p.choices.empty()) y << p.choices[static_cast<std::size_t>(L.values[p.name])];
    else y << L.values[p.name];
  }
  y << "}\nregions:\n";
  // Periodic in x: 20 columns exactly fill the period; 7 rows with free surfaces above and below.
  if (kind.simple) y << "  - {name: block, material: m, box: {min: [-0.1, -0.03], max: [0.095, 0.03]}}\n";
  else y << "  - {name: block, material: m, box: {min: [-0.05, -0.05], max: [0.05, 0.05]}}\n";
  y << "time: {end: 1.0e-14}\noutput: {vtk: false}\n";
  return y.str();
}

inline ::testing::AssertionResult check_engine_flow_curve(const LoadedLaw& L, const LawCase& c, double g0,
                                                          const EngineShear& kind, double rel_tol = 1e-6) {
  const std::string text = engine_scene(L, c, kind);
  std::string dir = L.library.substr(0, L.library.rfind('/'));
  try {
    PluginLoader loader({dir});
    const RunModel model(parse_scene_text(text, "<conformance simple shear>"), loader);
    auto method = make_sph(model);
    ParticleStore store;
    method->setup(store);
    if (!store.has("shear_rate") || !store.has("mu_app"))
      return ::testing::AssertionFailure() << "the engine allocated no shear_rate/mu_app fields for '" << L.info.name
                                           << "' (inviscid?)";
    const std::size_t n = method->material_particle_count();
    double A[2][2];
    if (kind.simple) {
      A[0][0] = 0, A[0][1] = g0, A[1][0] = 0, A[1][1] = 0;
    } else {
      const double cs = std::cos(kind.angle), sn = std::sin(kind.angle);
      const double R[2][2] = {{cs, -sn}, {sn, cs}}, S[2][2] = {{0, 0.5 * g0}, {0.5 * g0, 0}};
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) {
          A[i][j] = 0;
          for (int k = 0; k < 2; ++k)
            for (int l = 0; l < 2; ++l) A[i][j] += R[i][k] * S[k][l] * R[j][l];
        }
    }
    const double* x = store.f64("position");
    double* v = store.f64("velocity");
    for (std::size_t i = 0; i < n; ++i)
      for (int a = 0; a < 2; ++a) v[i * 2 + a] = kind.velocity_scale * (A[a][0] * x[i * 2] + A[a][1] * x[i * 2 + 1]);
    method->begin_step(store);
    method->advance(store);
    const double* g = store.f64("shear_rate");
    const double* mu = store.f64("mu_app");
    const double mu_law = mu_at(L, g0, 0.0);  // the scene has no gravity: sigma_n = max(p, 0) = 0
    std::size_t worst_g = 0, worst_mu = 0;
    double err_g = 0, err_mu = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double eg = std::abs(g[i] - g0) / g0, em = std::abs(mu[i] - mu_law) / mu_law;
      if (!(eg <= err_g)) err_g = eg, worst_g = i;
      if (!(em <= err_mu)) err_mu = em, worst_mu = i;
    }
    if (!(err_g <= rel_tol) || !(err_mu <= rel_tol))
      return ::testing::AssertionFailure() << "over " << n << " particles: worst gamma_dot " << g[worst_g] << " (want " << g0
                                           << ", relative error " << err_g << "), worst mu_app " << mu[worst_mu] << " (want "
                                           << mu_law << ", relative error " << err_mu << "), tolerance " << rel_tol;
    return ::testing::AssertionSuccess() << n << " particles, gamma_dot error " << err_g << ", mu_app error " << err_mu;
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "the simple-shear scene failed: " << e.what() << "\n" << text;
  }
}
#endif

}  // namespace cf::conformance

// ---- the parameterised suite ---------------------------------------------------------------------
// (Define CFSIM_CONFORMANCE_NO_SUITE to use the check functions above in further files of the same
// test program: the suite's tests may be defined in one file only.)
#ifndef CFSIM_CONFORMANCE_NO_SUITE

class ConstitutiveLawConformance : public ::testing::TestWithParam<cf::conformance::LawCase> {
 protected:
  void SetUp() override {
    law_ = cf::conformance::load(GetParam());
    ASSERT_TRUE(law_.ok()) << "cannot test '" << GetParam().plugin << "': " << law_.error;
  }
  std::optional<std::string> exempt(const char* check) const { return cf::conformance::exemption(law_.info, check); }
  double sigma_n() const { return GetParam().normal_stress; }
  cf::conformance::LoadedLaw law_;
};

// Skips the current test, saying why, when the law declares an exemption from `check`.
#define CFSIM_CONFORMANCE_SKIP_IF_EXEMPT(check)                                                             \
  if (auto why_ = exempt(check)) {                                                                         \
    std::cout << "[ EXEMPT   ] " << law_.info.name << " is exempt from '" << check << "': " << *why_ << "\n"; \
    GTEST_SKIP() << "'" << law_.info.name << "' declares an exemption from '" << check << "': " << *why_;   \
  }

TEST_P(ConstitutiveLawConformance, DeclaredExemptionsAreKnown) {
  const auto& names = cf::conformance::check_names();
  for (const auto& [check, why] : law_.info.conformance_exemptions) {
    EXPECT_NE(std::find(names.begin(), names.end(), check), names.end())
        << "exemption '" << check << "' names no check of the kit (typo?)";
    EXPECT_FALSE(why.empty()) << "exemption '" << check << "' gives no reason";
  }
}

TEST_P(ConstitutiveLawConformance, FiniteAndPositiveAtRest) {
  CFSIM_CONFORMANCE_SKIP_IF_EXEMPT("finite_at_rest");
  EXPECT_TRUE(cf::conformance::check_finite_at_rest(law_, sigma_n()));
}

TEST_P(ConstitutiveLawConformance, FiniteAndPositiveOverTheRateSweep) {
  CFSIM_CONFORMANCE_SKIP_IF_EXEMPT("finite_positive");
  EXPECT_TRUE(cf::conformance::check_finite_positive(law_, sigma_n()));
}

TEST_P(ConstitutiveLawConformance, StressContinuousInShearRate) {
  CFSIM_CONFORMANCE_SKIP_IF_EXEMPT("continuous");
  EXPECT_TRUE(cf::conformance::check_continuous(law_, sigma_n()));
}

TEST_P(ConstitutiveLawConformance, StressMonotoneInShearRate) {
  CFSIM_CONFORMANCE_SKIP_IF_EXEMPT("monotone");
  EXPECT_TRUE(cf::conformance::check_monotone(law_, sigma_n()));
}

TEST_P(ConstitutiveLawConformance, PredictorLeavesStateUntouched) {
  CFSIM_CONFORMANCE_SKIP_IF_EXEMPT("predictor_pure");
  EXPECT_TRUE(cf::conformance::check_predictor_pure(law_, sigma_n()));
}

TEST_P(ConstitutiveLawConformance, EngineReproducesTheFlowCurveInSimpleShear) {
  CFSIM_CONFORMANCE_SKIP_IF_EXEMPT("engine_flow_curve");
#if CFSIM_CONFORMANCE_ENGINE
  if (law_.library.empty()) GTEST_SKIP() << "an in-process law has no library for the engine to load";
  for (double g0 : GetParam().engine_rates) {
    EXPECT_TRUE(cf::conformance::check_engine_flow_curve(law_, GetParam(), g0, {true, 0.0})) << "simple shear, g0 = " << g0;
    EXPECT_TRUE(cf::conformance::check_engine_flow_curve(law_, GetParam(), g0, {false, std::numbers::pi / 6}))
        << "pure shear rotated by 30 degrees, g0 = " << g0;
  }
#else
  GTEST_SKIP() << "the engine check needs the cfsim engine in-process (cfsim's own tree, linked with cfcore); "
                  "this build has only the installed plugin API";
#endif
}
#endif  // CFSIM_CONFORMANCE_NO_SUITE
