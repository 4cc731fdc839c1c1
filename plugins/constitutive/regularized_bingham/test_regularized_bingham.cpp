// Unit tests of the `regularized_bingham` plugin (Papanastasiou), loaded the way a scene loads it.
//     mu_app = eta_b + tau0 (1 - exp(-beta gamma_dot)) / gamma_dot,   eta_b + tau0 beta at rest
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "scene/yaml_cursor.hpp"
#include "testing/law_testing.hpp"

namespace {

using namespace cf::plugin_testing;

const cf::RegisteredPlugin& plugin() { return load_plugin(cf::PluginKind::constitutive, "regularized_bingham"); }

std::unique_ptr<cf::ConstitutiveLaw> make(double tau0, double eta, double beta) {
  return plugin().info.make_constitutive(cf::ParamValues({{"yield_stress", tau0}, {"plastic_viscosity", eta}, {"beta", beta}}));
}

// (1 - e^-x)/x in long double: the alternating series sum_k (-x)^k/(k+1)! for small x (exact to
// long-double rounding for x < 1), expm1l above.
long double one_minus_exp_over_x(long double x) {
  if (x < 1) {
    long double term = 1, sum = 1;
    for (int k = 1; k < 40; ++k) {
      term *= -x / (k + 1);
      sum += term;
    }
    return sum;
  }
  return -std::expm1(-x) / x;
}

double reference_mu(double tau0, double eta, double beta, double g) {
  return static_cast<double>(eta + static_cast<long double>(tau0) * beta * one_minus_exp_over_x(static_cast<long double>(beta) * g));
}

constexpr double kTau0 = 379, kEta = 5.6, kBeta = 1000;

}  // namespace

TEST(RegularizedBinghamPlugin, FlowCurveMatchesTheFormulaAtEveryRate) {
  auto law = make(kTau0, kEta, kBeta);
  const auto rates = rates_with_zero();
  const Curve c = evaluate_law(*law, rates);
  for (size_t k = 0; k < rates.size(); ++k) {
    const double ref = reference_mu(kTau0, kEta, kBeta, rates[k]);
    EXPECT_NEAR(c.mu[k], ref, 1e-15 * ref) << "gamma_dot = " << rates[k];
  }
}

TEST(RegularizedBinghamPlugin, FiniteAtRestWithLimitEtaPlusTau0Beta) {
  auto law = make(kTau0, kEta, kBeta);
  const double mu0 = mu_at(*law, 0.0);
  ASSERT_TRUE(std::isfinite(mu0));
  EXPECT_DOUBLE_EQ(mu0, kEta + kTau0 * kBeta);
  EXPECT_DOUBLE_EQ(law->max_viscosity(), mu0);
  // The rest value is the limit of the flowing values, approached from above.
  // (1 - e^-x)/x = 1 - x/2 + ...: at x = beta gamma_dot = 1e-12 the relative gap is 5e-13.
  EXPECT_NEAR(mu_at(*law, 1e-15), mu0, 1e-12 * mu0);
  EXPECT_LT(mu_at(*law, 1e-15), mu0);
  for (double g : rates_with_zero()) EXPECT_LE(mu_at(*law, g), mu0);
}

TEST(RegularizedBinghamPlugin, OneMinusExpOverXKeepsFullPrecisionNearZero) {
  // With eta_b negligible and tau0 = beta = 1, mu_app is (1 - e^-x)/x at x = gamma_dot itself.
  auto law = make(1.0, 1e-300, 1.0);
  std::vector<double> xs = {0.0, 1e-300, 1e-30, 1e-20, 1e-17, 1e-16, 3e-16, 1e-15, 1e-13, 1e-12, 1e-10,
                            0.99e-8, 1e-8, 1.01e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 0.1, 0.5, 1, 2, 10, 40, 700};
  double worst = 0;
  for (double x : xs) {
    const double got = mu_at(*law, x);
    const double ref = static_cast<double>(one_minus_exp_over_x(x));
    const double rel = std::abs(got - ref) / ref;
    worst = std::max(worst, rel);
    EXPECT_LE(rel, 4e-16) << "x = " << x << ": got " << got << ", series " << ref;
  }
  // The stated tolerance is a real bar: the naive (1 - exp(-x))/x in double misses it by far.
  const double x = 1e-12;
  const double naive = (1 - std::exp(-x)) / x;
  EXPECT_GT(std::abs(naive - static_cast<double>(one_minus_exp_over_x(x))), 1e-6);
  RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(RegularizedBinghamPlugin, ContinuousAcrossTheSeriesSwitch) {
  // The plugin switches to 1 - x/2 below x = 1e-8: no step there beyond rounding.
  auto law = make(kTau0, kEta, 1.0);
  for (double d : {1e-6, 1e-10, 1e-14}) {
    const double below = mu_at(*law, 1e-8 * (1 - d)), above = mu_at(*law, 1e-8 * (1 + d));
    EXPECT_NEAR(below, above, 1e-15 * above + kTau0 * 1e-8 * d) << "delta = " << d;
  }
}

TEST(RegularizedBinghamPlugin, HighRateStressApproachesTheIdealBinghamLine) {
  // tau - (tau0 + eta_b g) = -tau0 exp(-beta g).
  auto law = make(kTau0, kEta, kBeta);
  for (double g : {1e-4, 1e-3, 3e-3, 1e-2, 0.1, 1.0, 100.0, 1e6}) {
    const double tau = mu_at(*law, g) * g, ideal = kTau0 + kEta * g;
    const double expected_gap = kTau0 * std::exp(-kBeta * g);
    EXPECT_NEAR(ideal - tau, expected_gap, 2e-15 * ideal) << "gamma_dot = " << g;
  }
  EXPECT_DOUBLE_EQ(mu_at(*law, 1.0) * 1.0, kTau0 + kEta);  // e^-1000 is below rounding
}

TEST(RegularizedBinghamPlugin, ConvergesToIdealBinghamAsBetaGrows) {
  // Over gamma_dot >= 0.01 1/s the relative stress error is at most exp(-0.01 beta): the tolerance
  // shrinks exponentially with beta, and the measured error must follow it.
  const double g_min = 0.01;
  double previous = std::numeric_limits<double>::infinity();
  for (double beta : {10.0, 100.0, 460.0, 1000.0, 3000.0}) {
    auto law = make(kTau0, kEta, beta);
    double worst = 0;
    for (double g = g_min; g <= 1e4; g *= 1.1) {
      const double ideal = kTau0 + kEta * g;
      worst = std::max(worst, std::abs(mu_at(*law, g) * g - ideal) / ideal);
    }
    EXPECT_LE(worst, std::exp(-beta * g_min) + 1e-15) << "beta = " << beta;
    EXPECT_LE(worst, previous) << "beta = " << beta;
    previous = worst;
  }
  // The regularisation error is < 1 % above 0.01 1/s once beta >= ln(100)/0.01 = 460.5 s
  // (at exactly 460 s the error is 1.005 %).
  auto error_at_g_min = [&](double beta) {
    auto law = make(kTau0, kEta, beta);
    const double ideal = kTau0 + kEta * g_min;
    return std::abs(mu_at(*law, g_min) * g_min - ideal) / ideal;
  };
  EXPECT_LT(error_at_g_min(461), 0.01);
  EXPECT_GT(error_at_g_min(450), 0.01);
  EXPECT_LT(error_at_g_min(plugin().info.params[2].default_value), 1e-4);  // the default, 1000 s
}

TEST(RegularizedBinghamPlugin, ZeroYieldStressIsNewtonian) {
  auto law = make(0.0, kEta, kBeta);
  const auto rates = rates_with_zero();
  const Curve c = evaluate_law(*law, rates);
  for (size_t k = 0; k < rates.size(); ++k) {
    EXPECT_EQ(c.mu[k], kEta) << "gamma_dot = " << rates[k];
    EXPECT_EQ(c.yielded[k], 1);
  }
}

TEST(RegularizedBinghamPlugin, YieldedFlagMarksStressAtOrAboveTheYieldStress) {
  auto law = make(kTau0, kEta, kBeta);
  const auto rates = rates_with_zero();
  const Curve c = evaluate_law(*law, rates);
  for (size_t k = 0; k < rates.size(); ++k) {
    ASSERT_TRUE(c.yielded[k] == 0 || c.yielded[k] == 1);
    EXPECT_EQ(c.yielded[k], c.mu[k] * rates[k] >= kTau0 ? 1 : 0) << "gamma_dot = " << rates[k];
  }
  EXPECT_EQ(c.yielded[0], 0);
  EXPECT_EQ(c.yielded.back(), 1);
  // tau >= tau0  <=>  eta_b g >= tau0 e^(-beta g): just below and above the root.
  double lo = 1e-6, hi = 1;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (kEta * mid >= kTau0 * std::exp(-kBeta * mid) ? hi : lo) = mid;
  }
  EXPECT_EQ(evaluate_law(*law, {lo * (1 - 1e-6)}).yielded[0], 0);
  EXPECT_EQ(evaluate_law(*law, {hi * (1 + 1e-6)}).yielded[0], 1);
}

TEST(RegularizedBinghamPlugin, ParameterSchemaHasUnitsDefaultsAndRanges) {
  const auto& info = plugin().info;
  ASSERT_EQ(info.params.size(), 3u);
  const auto find = param_lookup(info);
  EXPECT_EQ(find("yield_stress").unit, "Pa");
  EXPECT_TRUE(find("yield_stress").required());
  EXPECT_EQ(find("plastic_viscosity").unit, "Pa.s");
  EXPECT_TRUE(find("plastic_viscosity").required());
  const auto& beta = find("beta");
  EXPECT_EQ(beta.unit, "s");
  EXPECT_EQ(beta.default_value, 1000);
  EXPECT_EQ(beta.min, 0);
  EXPECT_FALSE(beta.min_inclusive);
  const cf::Range declared{beta.min, beta.max, beta.min_inclusive, beta.max_inclusive};
  EXPECT_FALSE(declared.contains(0.0));
  EXPECT_FALSE(declared.contains(-5.0));
  EXPECT_TRUE(declared.contains(1e-3));
  for (const auto& p : info.params) EXPECT_FALSE(p.description.empty()) << p.name;
}

TEST(RegularizedBinghamPlugin, SceneRejectsBetaOutsideItsRange) {
  auto resolve = [](const std::string& params) {
    return resolve_scene(one_material_scene("regularized_bingham", ", " + params), "papanastasiou_test.yaml");
  };
  const std::string base = "yield_stress: 379, plastic_viscosity: 5.6";
  EXPECT_EQ(resolve(base + ", beta: \"2 min\"").material_law(0).values["beta"], 120);  // units convert
  EXPECT_EQ(resolve(base).material_law(0).values["beta"], 1000);
  for (const char* bad : {", beta: 0", ", beta: -1"}) {
    try {
      resolve(base + bad);
      ADD_FAILURE() << "accepted" << bad;
    } catch (const cf::InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("beta"), std::string::npos) << msg;
      EXPECT_NE(msg.find("> 0"), std::string::npos) << msg;
    }
  }
  EXPECT_THROW(resolve(base + ", beta: \"3 Pa\""), cf::InputError);  // wrong dimension
}
