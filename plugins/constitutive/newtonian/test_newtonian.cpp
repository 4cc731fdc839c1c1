// Unit tests of the `newtonian` plugin, loaded the way a scene loads it.   mu_app = mu
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "testing/law_testing.hpp"

namespace {

using namespace cf::plugin_testing;

const cf::RegisteredPlugin& plugin() { return load_plugin(cf::PluginKind::constitutive, "newtonian"); }

std::unique_ptr<cf::ConstitutiveLaw> make(double mu) { return plugin().info.make_constitutive(cf::ParamValues({{"viscosity", mu}})); }

}  // namespace

TEST(NewtonianPlugin, ConstantViscosityAndLinearStressAtEveryRate) {
  for (double mu : {1e-3, 0.8, 560.0}) {
    auto law = make(mu);
    const auto rates = rates_with_zero();
    const Curve c = evaluate_law(*law, rates);
    const std::vector<double>& out = c.mu;
    const std::vector<std::uint8_t>& yielded = c.yielded;
    for (size_t k = 0; k < rates.size(); ++k) {
      EXPECT_EQ(out[k], mu) << "gamma_dot = " << rates[k];  // finite at rest: mu itself
      EXPECT_EQ(out[k] * rates[k], mu * rates[k]);          // tau = mu gamma_dot
      EXPECT_EQ(yielded[k], 1) << "a fluid without yield stress always flows";
    }
    EXPECT_EQ(law->max_viscosity(), mu);
  }
}

TEST(NewtonianPlugin, ZeroViscosityIsInviscidAndNeedsNoShearRate) {
  auto law = make(0.0);
  EXPECT_EQ(law->max_viscosity(), 0.0);
  // The engine skips the velocity-gradient pass for it (and allocates no gamma_dot / mu_app).
  EXPECT_FALSE(plugin().info.needs_shear_rate);
  EXPECT_FALSE(plugin().info.needs_normal_stress);
  EXPECT_TRUE(plugin().info.fields.empty());
}

TEST(NewtonianPlugin, ParameterSchemaHasUnitsAndRange) {
  const auto& info = plugin().info;
  ASSERT_EQ(info.params.size(), 1u);
  const auto& mu = info.params[0];
  EXPECT_EQ(mu.name, "viscosity");
  EXPECT_EQ(mu.unit, "Pa.s");
  EXPECT_TRUE(mu.required());
  EXPECT_EQ(mu.min, 0);
  EXPECT_TRUE(mu.min_inclusive);
  EXPECT_FALSE(mu.description.empty());
}

TEST(NewtonianPlugin, SceneConvertsUnitsAndRejectsNegativeViscosity) {
  auto resolve = [](const std::string& params) { return resolve_scene(one_material_scene("newtonian", params), "newtonian_test.yaml"); };
  EXPECT_DOUBLE_EQ(resolve(", viscosity: \"800 mPa.s\"").material_law(0).values["viscosity"], 0.8);
  EXPECT_EQ(resolve(", viscosity: 0").material_law(0).values["viscosity"], 0.0);
  EXPECT_THROW(resolve(", viscosity: -1"), cf::InputError);
  EXPECT_THROW(resolve(""), cf::InputError);  // required
  EXPECT_THROW(resolve(", viscosity: \"1 Pa\""), cf::InputError);  // wrong dimension
}
