// Unit tests of the `bi_viscosity` plugin, loaded the way a scene loads it.
//     mu_app = mu_y (gamma_dot < gamma_c),  eta_b + tau0/gamma_dot (gamma_dot >= gamma_c),
//     mu_y = ratio eta_b,  gamma_c = tau0 / (mu_y - eta_b)
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "testing/law_testing.hpp"

namespace {

using namespace cf::plugin_testing;

const cf::RegisteredPlugin& plugin() { return load_plugin(cf::PluginKind::constitutive, "bi_viscosity"); }

std::unique_ptr<cf::ConstitutiveLaw> make(double tau0, double eta, double ratio) {
  return plugin().info.make_constitutive(
      cf::ParamValues({{"yield_stress", tau0}, {"plastic_viscosity", eta}, {"viscosity_ratio", ratio}}));
}

constexpr double kTau0 = 379, kEta = 5.6, kRatio = 1000;
const double kMuY = kRatio * kEta, kRateC = kTau0 / (kMuY - kEta);

}  // namespace

TEST(BiViscosityPlugin, FlowCurveMatchesTheFormulaAtEveryRate) {
  auto law = make(kTau0, kEta, kRatio);
  auto rates = rates_with_zero();
  for (double f : {0.5, 0.999, 1.0, 1.001, 2.0}) rates.push_back(f * kRateC);
  const Curve c = evaluate_law(*law, rates);
  for (size_t k = 0; k < rates.size(); ++k) {
    const double g = rates[k];
    const double ref = g < kRateC ? kMuY : static_cast<double>(kEta + static_cast<long double>(kTau0) / g);
    EXPECT_NEAR(c.mu[k], ref, 1e-15 * ref) << "gamma_dot = " << g;
  }
}

TEST(BiViscosityPlugin, FiniteAtRestWithThePreYieldViscosity) {
  auto law = make(kTau0, kEta, kRatio);
  const double mu0 = mu_at(*law, 0.0);
  ASSERT_TRUE(std::isfinite(mu0));
  EXPECT_DOUBLE_EQ(mu0, kMuY);
  EXPECT_DOUBLE_EQ(law->max_viscosity(), kMuY);
  for (double g : rates_with_zero()) EXPECT_LE(mu_at(*law, g), kMuY * (1 + 1e-15));
}

TEST(BiViscosityPlugin, StressIsContinuousAtTheCriticalRate) {
  auto law = make(kTau0, kEta, kRatio);
  const double tau_c = kMuY * kRateC;  // = tau0 + eta_b gamma_c
  EXPECT_NEAR(tau_c, kTau0 + kEta * kRateC, 1e-12 * tau_c);
  // Both branches meet at gamma_c: the jump across [gc(1-d), gc(1+d)] is O(d), not O(1).
  for (double d : {1e-3, 1e-6, 1e-9, 1e-12}) {
    const double below = mu_at(*law, kRateC * (1 - d)) * kRateC * (1 - d);
    const double above = mu_at(*law, kRateC * (1 + d)) * kRateC * (1 + d);
    EXPECT_GT(above, below);
    EXPECT_LE(above - below, 2.5 * d * tau_c + 1e-13 * tau_c) << "d = " << d;
  }
  EXPECT_NEAR(mu_at(*law, kRateC), kMuY, 1e-13 * kMuY);  // at gamma_c itself
  // The viscosity is continuous there too.
  EXPECT_NEAR(mu_at(*law, kRateC * (1 - 1e-12)), mu_at(*law, kRateC * (1 + 1e-12)), 1e-11 * kMuY);
}

TEST(BiViscosityPlugin, AboveTheCriticalRateTheStressIsTheIdealBinghamLine) {
  auto law = make(kTau0, kEta, kRatio);
  for (double g : {1.01 * kRateC, 0.1, 1.0, 100.0, 1e6}) {  // gamma_c = 0.0678 1/s
    const double ideal = kTau0 + kEta * g;
    EXPECT_NEAR(mu_at(*law, g) * g, ideal, 4e-15 * ideal) << "gamma_dot = " << g;  // a few roundings
  }
}

TEST(BiViscosityPlugin, ConvergesToIdealBinghamAsTheRatioGrows) {
  // The stress differs from the ideal Bingham law only below gamma_c = tau0/((ratio-1) eta_b): the
  // band where it may differ (the tolerance) shrinks as 1/ratio, and the measured band must too.
  double previous = std::numeric_limits<double>::infinity();
  for (double ratio : {10.0, 100.0, 1e3, 1e4, 1e5}) {
    auto law = make(kTau0, kEta, ratio);
    const double rate_c = kTau0 / ((ratio - 1) * kEta);
    double last_deviation = 0;  // largest sampled rate where tau differs from tau0 + eta_b g
    for (double g = 1e-9; g <= 1e3; g *= 1.01) {
      const double ideal = kTau0 + kEta * g;
      if (std::abs(mu_at(*law, g) * g - ideal) > 1e-14 * ideal) last_deviation = g;
    }
    EXPECT_LT(last_deviation, rate_c) << "ratio = " << ratio;
    EXPECT_GT(last_deviation, rate_c / 1.02) << "ratio = " << ratio;
    EXPECT_LT(last_deviation, previous);
    previous = last_deviation;
  }
  EXPECT_LT(previous, 1e-3);
}

TEST(BiViscosityPlugin, ZeroYieldStressIsNewtonian) {
  auto law = make(0.0, kEta, kRatio);
  const auto rates = rates_with_zero();
  const Curve c = evaluate_law(*law, rates);
  for (size_t k = 0; k < rates.size(); ++k) {
    EXPECT_EQ(c.mu[k], kEta) << "gamma_dot = " << rates[k];
    EXPECT_EQ(c.yielded[k], 1);
  }
  EXPECT_EQ(law->max_viscosity(), kEta);
}

TEST(BiViscosityPlugin, YieldedFlagMarksTheFlowingBranch) {
  auto law = make(kTau0, kEta, kRatio);
  auto rates = rates_with_zero();
  const Curve c = evaluate_law(*law, rates);
  for (size_t k = 0; k < rates.size(); ++k) {
    ASSERT_TRUE(c.yielded[k] == 0 || c.yielded[k] == 1);
    EXPECT_EQ(c.yielded[k], rates[k] >= kRateC ? 1 : 0) << "gamma_dot = " << rates[k];
    // ... which is where the stress has reached tau0.
    if (std::abs(rates[k] / kRateC - 1) > 1e-12) {
      EXPECT_EQ(c.yielded[k], c.mu[k] * rates[k] >= kTau0 ? 1 : 0);
    }
  }
  EXPECT_EQ(evaluate_law(*law, {kRateC * (1 - 1e-9)}).yielded[0], 0);
  EXPECT_EQ(evaluate_law(*law, {kRateC * (1 + 1e-9)}).yielded[0], 1);
}

TEST(BiViscosityPlugin, ParameterSchemaHasUnitsDefaultsAndRanges) {
  const auto& info = plugin().info;
  ASSERT_EQ(info.params.size(), 3u);
  const auto find = param_lookup(info);
  EXPECT_EQ(find("yield_stress").unit, "Pa");
  EXPECT_EQ(find("plastic_viscosity").unit, "Pa.s");
  const auto& ratio = find("viscosity_ratio");
  EXPECT_EQ(ratio.unit, "");  // dimensionless
  EXPECT_EQ(ratio.default_value, 1000);
  EXPECT_EQ(ratio.min, 1);
  EXPECT_FALSE(ratio.min_inclusive);  // mu_y must exceed eta_b, or gamma_c is undefined
  for (const auto& p : info.params) EXPECT_FALSE(p.description.empty()) << p.name;
}

TEST(BiViscosityPlugin, SceneRejectsARatioOfOneOrLess) {
  auto resolve = [](const std::string& params) {
    return resolve_scene(one_material_scene("bi_viscosity", ", " + params), "biviscosity_test.yaml");
  };
  const std::string base = "yield_stress: 379, plastic_viscosity: 5.6";
  EXPECT_EQ(resolve(base).material_law(0).values["viscosity_ratio"], 1000);
  EXPECT_EQ(resolve(base + ", viscosity_ratio: 50").material_law(0).values["viscosity_ratio"], 50);
  for (const char* bad : {", viscosity_ratio: 1", ", viscosity_ratio: 0.5", ", viscosity_ratio: -3"}) {
    try {
      resolve(base + bad);
      ADD_FAILURE() << "accepted" << bad;
    } catch (const cf::InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("viscosity_ratio"), std::string::npos) << msg;
      EXPECT_NE(msg.find("> 1"), std::string::npos) << msg;
    }
  }
}
