// Unit tests of the `newtonian` plugin, loaded the way a scene loads it.   mu_app = mu
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "plugin/registry.hpp"
#include "scene/scene.hpp"

namespace {

const cf::RegisteredPlugin& plugin() {
  static cf::PluginLoader loader({CFSIM_PLUGIN_DIR});
  return loader.require(cf::PluginKind::constitutive, "newtonian", {});
}

std::unique_ptr<cf::ConstitutiveLaw> make(double mu) { return plugin().info.make_constitutive(cf::ParamValues({{"viscosity", mu}})); }

std::vector<double> rates_with_zero() {
  std::vector<double> r{0.0};
  for (int k = -80; k <= 80; ++k) r.push_back(std::pow(10.0, k / 10.0));
  return r;
}

}  // namespace

TEST(NewtonianPlugin, ConstantViscosityAndLinearStressAtEveryRate) {
  for (double mu : {1e-3, 0.8, 560.0}) {
    auto law = make(mu);
    const auto rates = rates_with_zero();
    std::vector<double> out(rates.size(), -1);
    std::vector<std::uint8_t> yielded(rates.size(), 7);
    cf::ConstitutiveBatch b;
    b.n = rates.size();
    b.shear_rate = rates.data();
    b.mu_app = out.data();
    b.yielded = yielded.data();
    law->evaluate(b);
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
  auto resolve = [](const std::string& params) {
    const std::string text =
        "name: t\nmethod: sph\ndimension: 2\ndomain: {min: [0, 0], max: [1, 1]}\nsph: {spacing: 0.1, sound_speed: 10}\n"
        "materials:\n  water: {law: newtonian, density: 1000" +
        params + "}\nregions:\n  - {material: water, box: {min: [0.2, 0.2], max: [0.5, 0.5]}}\ntime: {end: 0.1}\n";
    cf::Scene s = cf::parse_scene_text(text, "newtonian_test.yaml");
    cf::PluginLoader loader({CFSIM_PLUGIN_DIR});
    cf::resolve_plugins(s, loader);
    return s;
  };
  EXPECT_DOUBLE_EQ(resolve(", viscosity: \"800 mPa.s\"").materials[0].law.values["viscosity"], 0.8);
  EXPECT_EQ(resolve(", viscosity: 0").materials[0].law.values["viscosity"], 0.0);
  EXPECT_THROW(resolve(", viscosity: -1"), cf::InputError);
  EXPECT_THROW(resolve(""), cf::InputError);  // required
  EXPECT_THROW(resolve(", viscosity: \"1 Pa\""), cf::InputError);  // wrong dimension
}
