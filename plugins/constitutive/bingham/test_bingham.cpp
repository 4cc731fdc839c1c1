// Unit tests of the `bingham` plugin (Bercovier–Engelman regularised Bingham law), loaded the way
// a scene loads it: cf::PluginLoader on the build's plugin folder, then its factory.
//     mu_app = eta_b + tau0 / sqrt(gamma_dot^2 + eps^2)
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "testing/law_testing.hpp"

namespace {

using namespace cf::plugin_testing;

const cf::RegisteredPlugin& plugin() { return load_plugin(cf::PluginKind::constitutive, "bingham"); }

std::unique_ptr<cf::ConstitutiveLaw> make(double tau0, double eta, double eps) {
  return plugin().info.make_constitutive(cf::ParamValues({{"yield_stress", tau0}, {"plastic_viscosity", eta}, {"epsilon", eps}}));
}

// The formula in long double, as the reference.
double reference_mu(double tau0, double eta, double eps, double g) {
  const long double G = g, E = eps;
  return static_cast<double>(eta + tau0 / std::sqrt(G * G + E * E));
}

constexpr double kTau0 = 379, kEta = 5.6, kEps = 0.01;

}  // namespace

TEST(BinghamPlugin, FlowCurveMatchesTheFormulaAtEveryRate) {
  auto law = make(kTau0, kEta, kEps);
  const auto rates = rates_with_zero();
  const Curve c = evaluate_law(*law, rates);
  for (size_t k = 0; k < rates.size(); ++k) {
    const double ref = reference_mu(kTau0, kEta, kEps, rates[k]);
    EXPECT_NEAR(c.mu[k], ref, 1e-15 * ref) << "gamma_dot = " << rates[k];
    // The stress is mu_app times the rate: the same relative accuracy.
    EXPECT_NEAR(c.mu[k] * rates[k], ref * rates[k], 1.5e-15 * ref * rates[k]);
  }
}

TEST(BinghamPlugin, FiniteAtRestWithTheRegularisedLimit) {
  auto law = make(kTau0, kEta, kEps);
  const double mu0 = mu_at(*law, 0.0);
  ASSERT_TRUE(std::isfinite(mu0));
  EXPECT_DOUBLE_EQ(mu0, kEta + kTau0 / kEps);  // eta_b + tau0/eps
  // The law's own cap is the value at rest, the largest it returns.
  EXPECT_DOUBLE_EQ(law->max_viscosity(), mu0);
  for (double g : rates_with_zero()) EXPECT_LE(mu_at(*law, g), mu0 * (1 + 1e-15));
}

TEST(BinghamPlugin, HighRateStressApproachesTheIdealBinghamLine) {
  // tau0 - tau0 g/sqrt(g^2+eps^2) <= tau0 eps^2 / (2 g^2): the gap to tau0 + eta_b g closes as 1/g^2.
  auto law = make(kTau0, kEta, kEps);
  double previous = std::numeric_limits<double>::infinity();
  // (Up to 1e4 1/s the gap is far above the rounding of tau0 + eta_b g; 1e6 is checked below.)
  for (double g : {0.1, 1.0, 10.0, 100.0, 1e3, 1e4}) {
    const double tau = mu_at(*law, g) * g, ideal = kTau0 + kEta * g;
    const double gap = ideal - tau;
    EXPECT_GE(gap, -1e-15 * ideal) << "regularised stress above the ideal line at " << g;
    EXPECT_LE(gap, kTau0 * kEps * kEps / (2 * g * g) + 4e-16 * ideal) << "gamma_dot = " << g;
    EXPECT_LE(gap, previous);
    previous = gap;
  }
  EXPECT_LT(std::abs(mu_at(*law, 1e6) * 1e6 - (kTau0 + kEta * 1e6)) / (kTau0 + kEta * 1e6), 1e-15);
}

TEST(BinghamPlugin, ConvergesToIdealBinghamAsEpsilonShrinks) {
  // Over gamma_dot >= 0.1 1/s the stress error is at most tau0 eps^2 / (2 * 0.1^2): the tolerance
  // shrinks with eps^2, and the measured error must follow it.
  const double g_min = 0.1;
  double previous = std::numeric_limits<double>::infinity();
  for (double eps : {1e-1, 1e-2, 1e-3, 1e-4, 1e-5}) {
    auto law = make(kTau0, kEta, eps);
    double worst = 0;
    for (double g = g_min; g <= 1e4; g *= 1.25) worst = std::max(worst, std::abs(mu_at(*law, g) * g - (kTau0 + kEta * g)));
    const double tol = kTau0 * eps * eps / (2 * g_min * g_min);
    EXPECT_LE(worst, tol + 1e-12) << "epsilon = " << eps;
    EXPECT_LT(worst, previous) << "no convergence at epsilon = " << eps;
    previous = worst;
  }
  EXPECT_LT(previous, 2e-6);  // tau0 eps^2 / (2 * 0.1^2) = 1.9e-6 Pa at eps = 1e-5
}

TEST(BinghamPlugin, ZeroYieldStressIsNewtonian) {
  auto law = make(0.0, kEta, kEps);
  const auto rates = rates_with_zero();
  const Curve c = evaluate_law(*law, rates);
  for (size_t k = 0; k < rates.size(); ++k) {
    EXPECT_EQ(c.mu[k], kEta) << "gamma_dot = " << rates[k];
    EXPECT_EQ(c.yielded[k], 1) << "with tau0 = 0 every rate is past yield";
  }
}

TEST(BinghamPlugin, YieldedFlagMarksStressAtOrAboveTheYieldStress) {
  auto law = make(kTau0, kEta, kEps);
  const auto rates = rates_with_zero();
  const Curve c = evaluate_law(*law, rates);
  int yielded = 0, unyielded = 0;
  for (size_t k = 0; k < rates.size(); ++k) {
    ASSERT_TRUE(c.yielded[k] == 0 || c.yielded[k] == 1);
    EXPECT_EQ(c.yielded[k], c.mu[k] * rates[k] >= kTau0 ? 1 : 0) << "gamma_dot = " << rates[k];
    (c.yielded[k] ? yielded : unyielded)++;
  }
  EXPECT_EQ(c.yielded[0], 0);  // at rest
  EXPECT_EQ(c.yielded.back(), 1);
  EXPECT_GT(yielded, 10);
  EXPECT_GT(unyielded, 10);
}

TEST(BinghamPlugin, ParameterSchemaHasUnitsDefaultsAndRanges) {
  const auto& info = plugin().info;
  EXPECT_EQ(info.kind, cf::PluginKind::constitutive);
  EXPECT_TRUE(info.needs_shear_rate);
  EXPECT_TRUE(info.fields.empty());
  ASSERT_EQ(info.params.size(), 3u);
  const auto find = param_lookup(info);
  const auto& tau0 = find("yield_stress");
  EXPECT_EQ(tau0.unit, "Pa");
  EXPECT_TRUE(tau0.required());
  EXPECT_EQ(tau0.min, 0);
  EXPECT_TRUE(tau0.min_inclusive);
  const auto& eta = find("plastic_viscosity");
  EXPECT_EQ(eta.unit, "Pa.s");
  EXPECT_TRUE(eta.required());
  EXPECT_EQ(eta.min, 0);
  EXPECT_FALSE(eta.min_inclusive);
  const auto& eps = find("epsilon");
  EXPECT_EQ(eps.unit, "1/s");
  EXPECT_EQ(eps.default_value, 0.01);
  EXPECT_EQ(eps.min, 0);
  EXPECT_FALSE(eps.min_inclusive);
  for (const auto& p : info.params) EXPECT_FALSE(p.description.empty()) << p.name;
}

TEST(BinghamPlugin, SceneRejectsValuesOutsideTheDeclaredRanges) {
  auto resolve = [](const std::string& extra, const std::string& base = "yield_stress: 10, plastic_viscosity: 1") {
    return resolve_scene(one_material_scene("bingham", ", " + base + extra), "bingham_test.yaml");
  };
  cf::RunModel ok = resolve(", epsilon: \"0.5 1/s\"");
  EXPECT_EQ(ok.material_law(0).values["epsilon"], 0.5);
  EXPECT_EQ(resolve("").material_law(0).values["epsilon"], 0.01);  // the default
  for (const char* bad : {", epsilon: 0", ", epsilon: -1"}) {
    try {
      resolve(bad);
      ADD_FAILURE() << "accepted" << bad;
    } catch (const cf::InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("epsilon"), std::string::npos) << msg;
      EXPECT_NE(msg.find("> 0"), std::string::npos) << msg;
      EXPECT_NE(msg.find("bingham_test.yaml:"), std::string::npos) << msg;
    }
  }
  EXPECT_THROW(resolve(", plastic_viscosity_x: 3"), cf::InputError);  // unknown key
  EXPECT_THROW(resolve("", "yield_stress: -1, plastic_viscosity: 1"), cf::InputError);
  EXPECT_THROW(resolve("", "yield_stress: 10, plastic_viscosity: 0"), cf::InputError);
  EXPECT_THROW(resolve("", "plastic_viscosity: 1"), cf::InputError);  // tau0 is required
}
