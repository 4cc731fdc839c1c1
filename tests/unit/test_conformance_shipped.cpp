// The conformance kit (framework/testing/conformance.hpp) over every constitutive plugin the build
// ships, and tests of the kit itself: each of its checks fails on a law built to break it, and an
// exemption skips exactly the declared check and says why.
#include "testing/conformance.hpp"

#include <filesystem>
#include <set>

#include "support/support.hpp"

namespace {

namespace conf = cf::conformance;
namespace fs = std::filesystem;

conf::LawCase make_case(std::string plugin, std::map<std::string, double> params, std::string label = "") {
  conf::LawCase c;
  c.plugin = std::move(plugin);
  c.params = std::move(params);
  c.label = label.empty() ? c.plugin : label;
  c.dirs = {CFSIM_PLUGIN_DIR};
  return c;
}

// Parameter sets for the laws we know; mortar-like values (Table 5.1 scale), the regularisation at its
// default and at a stiff setting, and tau0 = 0.
std::vector<conf::LawCase> known_cases() {
  return {
      make_case("newtonian", {{"viscosity", 1.0}}),
      make_case("newtonian", {{"viscosity", 1e-3}}, "newtonian_water"),
      make_case("bingham", {{"yield_stress", 50}, {"plastic_viscosity", 10}}),
      make_case("bingham", {{"yield_stress", 379}, {"plastic_viscosity", 5.6}, {"epsilon", 1e-4}}, "bingham_stiff"),
      make_case("bingham", {{"yield_stress", 0}, {"plastic_viscosity", 10}}, "bingham_tau0_zero"),
      make_case("regularized_bingham", {{"yield_stress", 50}, {"plastic_viscosity", 10}}),
      make_case("regularized_bingham", {{"yield_stress", 379}, {"plastic_viscosity", 5.6}, {"beta", 1e5}},
                "regularized_bingham_stiff"),
      make_case("regularized_bingham", {{"yield_stress", 0}, {"plastic_viscosity", 10}}, "regularized_bingham_tau0_zero"),
      make_case("bi_viscosity", {{"yield_stress", 50}, {"plastic_viscosity", 10}}),
      make_case("bi_viscosity", {{"yield_stress", 379}, {"plastic_viscosity", 5.6}, {"viscosity_ratio", 10}}, "bi_viscosity_ratio10"),
      make_case("bi_viscosity", {{"yield_stress", 0}, {"plastic_viscosity", 10}}, "bi_viscosity_tau0_zero"),
  };
}

// Every constitutive plugin in the build's plugin folder: the known ones with the sets above, any
// other with each of its presets (or its defaults alone). A new law with required parameters and
// no preset fails here until it gets a case: the registry drives the suite.
std::vector<conf::LawCase> shipped_cases() {
  std::vector<conf::LawCase> cases = known_cases();
  std::set<std::string> known;
  for (const auto& c : cases) known.insert(c.plugin);
  const std::string prefix = "cfplugin_constitutive_";
  std::vector<std::string> others;
  std::error_code ec;
  for (fs::directory_iterator it(CFSIM_PLUGIN_DIR, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string f = it->path().filename().string();
    if (f.rfind(prefix, 0) != 0 || f.size() <= prefix.size() + 3 || f.substr(f.size() - 3) != ".so") continue;
    const std::string name = f.substr(prefix.size(), f.size() - prefix.size() - 3);
    if (!known.count(name)) others.push_back(name);
  }
  std::sort(others.begin(), others.end());
  for (const auto& name : others) {
    conf::LoadedLaw probe = conf::load(make_case(name, {}));
    std::vector<cf::Preset> presets;
    if (probe.error.empty() || probe.error.find("required parameter") != std::string::npos) {
      std::vector<cf::PluginInfo> infos;
      if (conf::detail::load_library(std::string(CFSIM_PLUGIN_DIR) + "/" + prefix + name + ".so", infos).empty())
        for (const auto& i : infos)
          if (i.name == name) presets = i.presets;
    }
    if (presets.empty()) cases.push_back(make_case(name, {}));
    for (const auto& p : presets) cases.push_back(make_case(name, p.values, name + "_" + p.name));
  }
  return cases;
}

// ---- laws built to break the checks (in-process registrations) ------------------------------------

// Stress with a hump: tau = g (1 + 10 e^-g) falls between g ~ 1.2 and 3.7 1/s. Continuous.
class Humped final : public cf::ConstitutiveLaw {
 public:
  void evaluate(const cf::ConstitutiveBatch& b) const override {
    for (std::size_t i = 0; i < b.n; ++i) b.mu_app[i] = 1 + 10 * std::exp(-b.shear_rate[i]), b.yielded[i] = 1;
  }
  double max_viscosity() const override { return 11; }
};

// A stress jump of 5 Pa at g = 2 1/s (monotone, finite, positive).
class Jump final : public cf::ConstitutiveLaw {
 public:
  void evaluate(const cf::ConstitutiveBatch& b) const override {
    for (std::size_t i = 0; i < b.n; ++i) {
      const double g = b.shear_rate[i];
      b.mu_app[i] = 1 + (g > 2 ? 5 / g : 0);
      b.yielded[i] = g > 2;
    }
  }
  double max_viscosity() const override { return 3.5; }
};

// mu_app = 0 at rest.
class ZeroAtRest final : public cf::ConstitutiveLaw {
 public:
  void evaluate(const cf::ConstitutiveBatch& b) const override {
    for (std::size_t i = 0; i < b.n; ++i) b.mu_app[i] = b.shear_rate[i] / (1 + b.shear_rate[i]), b.yielded[i] = 1;
  }
  double max_viscosity() const override { return 1; }
};

// Accumulates strain in its state: `careful` only when committing, otherwise always (a bug).
class Accumulating final : public cf::ConstitutiveLaw {
 public:
  explicit Accumulating(bool careful) : careful_(careful) {}
  void evaluate(const cf::ConstitutiveBatch& b) const override {
    for (std::size_t i = 0; i < b.n; ++i) {
      double& strain = b.state[0][i];
      b.mu_app[i] = 1 + 1 / (1 + strain);
      b.yielded[i] = 1;
      if (b.commit || !careful_) strain += b.shear_rate[i] * b.dt;
    }
  }
  double max_viscosity() const override { return 2; }
  void init_state(std::size_t n, double* const* state) const override { std::fill(state[0], state[0] + n, 0.0); }

 private:
  bool careful_;
};

// Leaves `yielded` unwritten.
class NoFlag final : public cf::ConstitutiveLaw {
 public:
  void evaluate(const cf::ConstitutiveBatch& b) const override {
    for (std::size_t i = 0; i < b.n; ++i) b.mu_app[i] = 1;
  }
  double max_viscosity() const override { return 1; }
};

template <class Law, class... Args>
conf::LawCase synthetic(const std::string& name, std::map<std::string, std::string> exemptions, Args... args) {
  conf::LawCase c;
  c.plugin = c.label = name;
  c.in_process = [=] {
    cf::PluginInfo info;
    info.kind = cf::PluginKind::constitutive;
    info.name = name;
    info.version = "test";
    info.conformance_exemptions = exemptions;
    if constexpr (std::is_same_v<Law, Accumulating>) info.fields = {{"strain", 1, false, true, "accumulated strain"}};
    info.make_constitutive = [=](const cf::ParamValues&) { return std::make_unique<Law>(args...); };
    return info;
  };
  return c;
}

const char* kHumpReason = "the test law drops its stress on purpose";

conf::LoadedLaw loaded(const conf::LawCase& c) {
  conf::LoadedLaw L = conf::load(c);
  EXPECT_TRUE(L.ok()) << L.error;
  return L;
}

}  // namespace

INSTANTIATE_TEST_SUITE_P(Shipped, ConstitutiveLawConformance, ::testing::ValuesIn(shipped_cases()), conf::case_name);

// The kit on a law that declares one exemption: only that check is skipped (see
// ConformanceKit.ExemptionSkipsExactlyTheDeclaredCheckAndSaysWhy).
INSTANTIATE_TEST_SUITE_P(KitSelfTest, ConstitutiveLawConformance,
                         ::testing::Values(synthetic<Humped>("humped", {{"monotone", kHumpReason}})), conf::case_name);
// The same law without the exemption: must fail its monotone check. Disabled; run by the test below.
INSTANTIATE_TEST_SUITE_P(DISABLED_KitNegative, ConstitutiveLawConformance,
                         ::testing::Values(synthetic<Humped>("humped_undeclared", {})), conf::case_name);

TEST(ConformanceKit, CoversEveryShippedConstitutivePlugin) {
  std::set<std::string> covered;
  for (const auto& c : shipped_cases()) covered.insert(c.plugin);
  for (const char* name : {"newtonian", "bingham", "regularized_bingham", "bi_viscosity", "vgm"})
    EXPECT_TRUE(covered.count(name)) << name;
  cf::PluginLoader loader({CFSIM_PLUGIN_DIR});
  for (const auto& name : loader.available(cf::PluginKind::constitutive)) EXPECT_TRUE(covered.count(name)) << name;
}

TEST(ConformanceKit, EachCheckFailsOnALawThatBreaksIt) {
  auto humped = loaded(synthetic<Humped>("humped", {}));
  EXPECT_FALSE(conf::check_monotone(humped, 0));
  EXPECT_TRUE(conf::check_continuous(humped, 0));
  EXPECT_TRUE(conf::check_finite_at_rest(humped, 0));

  auto jump = loaded(synthetic<Jump>("jump", {}));
  auto r = conf::check_continuous(jump, 0);
  EXPECT_FALSE(r);
  EXPECT_NE(std::string(r.message()).find("jumps"), std::string::npos) << r.message();
  EXPECT_TRUE(conf::check_monotone(jump, 0));

  auto zero = loaded(synthetic<ZeroAtRest>("zero_at_rest", {}));
  EXPECT_FALSE(conf::check_finite_at_rest(zero, 0));
  EXPECT_TRUE(conf::check_finite_positive(zero, 0)) << "mu_app(1e-6) ~ 1e-6 is positive: only the rest check catches it";

  auto careless = loaded(synthetic<Accumulating>("careless", {}, false));
  EXPECT_FALSE(conf::check_predictor_pure(careless, 0));
  auto careful = loaded(synthetic<Accumulating>("careful", {}, true));
  EXPECT_TRUE(conf::check_predictor_pure(careful, 0));
  // ... and the careful law does advance its state when committing.
  auto committed = conf::evaluate(careful, {2.0}, 0, true, 0.5);
  EXPECT_EQ(committed.state[0][0], 1.0);

  auto noflag = loaded(synthetic<NoFlag>("no_flag", {}));
  EXPECT_FALSE(conf::check_finite_positive(noflag, 0));
}

TEST(ConformanceKit, ExemptionLookupIsExact) {
  auto humped = loaded(synthetic<Humped>("humped", {{"monotone", kHumpReason}}));
  ASSERT_TRUE(conf::exemption(humped.info, "monotone").has_value());
  EXPECT_EQ(*conf::exemption(humped.info, "monotone"), kHumpReason);
  for (const auto& check : conf::check_names())
    if (check != "monotone") {
      EXPECT_FALSE(conf::exemption(humped.info, check).has_value()) << check;
    }
}

TEST(ConformanceKit, ExemptionSkipsExactlyTheDeclaredCheckAndSaysWhy) {
  // Runs this test program on the self-test suites and reads what it reports.
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  auto r = cf::test::run_shell("'" + self + "' --gtest_filter='KitSelfTest/*' --gtest_color=no");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("[  SKIPPED ] KitSelfTest/ConstitutiveLawConformance.StressMonotoneInShearRate/humped"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(kHumpReason), std::string::npos) << "the reason is not printed:\n" << r.output;
  for (const char* t : {"StressContinuousInShearRate", "FiniteAndPositiveAtRest", "FiniteAndPositiveOverTheRateSweep",
                        "PredictorLeavesStateUntouched", "DeclaredExemptionsAreKnown"})
    EXPECT_NE(r.output.find(std::string("[       OK ] KitSelfTest/ConstitutiveLawConformance.") + t + "/humped"),
              std::string::npos)
        << t << " did not run and pass:\n"
        << r.output;
  // Two skips: the exempt check, and the engine check, which an in-process law cannot take.
  EXPECT_NE(r.output.find("[  SKIPPED ] 2 tests, listed below"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("[  SKIPPED ] KitSelfTest/ConstitutiveLawConformance.EngineReproducesTheFlowCurveInSimpleShear/humped"),
            std::string::npos)
      << r.output;

  // Without the declaration the same law fails the monotone check.
  auto neg = cf::test::run_shell("'" + self +
                                 "' --gtest_also_run_disabled_tests --gtest_color=no "
                                 "--gtest_filter='DISABLED_KitNegative/*StressMonotone*'");
  EXPECT_NE(neg.exit_code, 0) << neg.output;
  EXPECT_NE(neg.output.find("[  FAILED  ] DISABLED_KitNegative/ConstitutiveLawConformance.StressMonotoneInShearRate"),
            std::string::npos)
      << neg.output;
  EXPECT_NE(neg.output.find("tau falls"), std::string::npos) << neg.output;
}

TEST(ConformanceKit, UnknownExemptionAndBadCasesAreReported) {
  // A case that misses a required parameter, or sets an undeclared one, or leaves the range.
  EXPECT_NE(conf::load(make_case("bingham", {{"plastic_viscosity", 1}})).error.find("required parameter 'yield_stress'"),
            std::string::npos);
  EXPECT_NE(conf::load(make_case("bingham", {{"yield_stress", 1}, {"plastic_viscosity", 1}, {"eps", 1}})).error.find("'eps'"),
            std::string::npos);
  EXPECT_NE(conf::load(make_case("regularized_bingham", {{"yield_stress", 1}, {"plastic_viscosity", 1}, {"beta", 0}}))
                .error.find("outside its declared range"),
            std::string::npos);
  EXPECT_NE(conf::load(make_case("no_such_law", {})).error.find("no cfplugin_constitutive_no_such_law.so"), std::string::npos);
}

#if CFSIM_CONFORMANCE_ENGINE
TEST(ConformanceKit, EngineCheckFailsWhenTheRateIsOffByOnePartIn1e4) {
  // Imposing a field 1e-4 steeper than the rate the check expects must fail it (the check can
  // fail); the exact field passes, in simple shear and in the rotated pure shear.
  const auto c = make_case("regularized_bingham", {{"yield_stress", 50}, {"plastic_viscosity", 10}});
  auto L = loaded(c);
  for (bool simple : {true, false}) {
    auto exact = conf::check_engine_flow_curve(L, c, 1.0, {simple, 0.5});
    EXPECT_TRUE(exact);
    std::cout << (simple ? "simple shear: " : "rotated pure shear: ") << exact.message() << "\n";
  }
  auto r = conf::check_engine_flow_curve(L, c, 1.0, {true, 0.0, 1 + 1e-4});
  EXPECT_FALSE(r);
  EXPECT_NE(std::string(r.message()).find("worst gamma_dot"), std::string::npos) << r.message();
  EXPECT_FALSE(conf::check_engine_flow_curve(L, c, 1.0, {false, 0.5, 1 - 1e-4}));
}
#endif
