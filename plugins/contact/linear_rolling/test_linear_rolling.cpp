// Unit tests of the `linear_rolling` contact plugin on batches, against its README:
//     M_r rotated into the tangent plane, then M_r −= k_r ω_r Δt, k_r = k_s R², |M_r| ≤ μ_r R |F_n|,
//     ω_r = ω_i − ω_j less its twist; couples M_r on i and −M_r on j; forces as `linear`.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "testing/contact_batch.hpp"
#include "testing/law_testing.hpp"

namespace {

using namespace cf::plugin_testing;

const double kKn = 2000, kKs = 500, kMuR = 0.1;

std::unique_ptr<cf::ContactLaw> make(const std::string& name, std::map<std::string, double> over = {}) {
  std::map<std::string, double> p = {{"normal_stiffness", kKn}, {"shear_stiffness", kKs}, {"friction", 0.3},
                                     {"normal_damping", 0.2},   {"shear_damping", 0.1},   {"restitution", 1},
                                     {"damping", 0},            {"tension", 0}};
  if (name == "linear_rolling") p["rolling_friction"] = kMuR;
  for (const auto& [k, v] : over) p[k] = v;
  return load_plugin(cf::PluginKind::contact, name).info.make_contact(cf::ParamValues(p));
}

// A 3D contact along +z with an overlap of 1e-5 m, rolling about x.
ContactTestBatch rolling_contact(double wx) {
  ContactTestBatch b(3);
  b.normal = {0, 0, 1};
  b.overlap = {1e-5};
  b.rw = {wx, 0, 0};
  return b;
}

}  // namespace

TEST(LinearRollingContact, SchemaIsLinearsWithTheRollingCoefficientCombinedByTheMinimum) {
  const auto& rolling = load_plugin(cf::PluginKind::contact, "linear_rolling").info;
  const auto& linear = load_plugin(cf::PluginKind::contact, "linear").info;
  ASSERT_EQ(rolling.params.size(), linear.params.size() + 1);
  for (std::size_t k = 0; k < linear.params.size(); ++k) EXPECT_EQ(rolling.params[k].name, linear.params[k].name);
  auto find = param_lookup(rolling);
  EXPECT_EQ(find("rolling_friction").combine, cf::ParamSpec::Combine::min);
  EXPECT_TRUE(std::isnan(find("rolling_friction").default_value));  // required
  ASSERT_EQ(rolling.fields.size(), 2u);
  EXPECT_EQ(rolling.fields[1].components, cf::FieldSpec::kSpin);
  EXPECT_TRUE(rolling.fields[1].restart);
}

TEST(LinearRollingContact, SpringBuildsFromTheRollingRateThenHoldsAtItsLimit) {
  const double w = 0.5, dt = 1e-5, R = 1e-3;
  auto law = make("linear_rolling", {{"normal_damping", 0}});
  ContactTestBatch b = rolling_contact(w);
  law->evaluate(b.view(dt));
  const double kr = kKs * R * R;
  EXPECT_NEAR(b.roll[0], -kr * w * dt, 1e-20);
  EXPECT_NEAR(b.ti[0], -kr * w * dt, 1e-20);
  EXPECT_NEAR(b.tj[0], kr * w * dt, 1e-20);
  // Keep rolling: the moment grows until μ_r R F_n, then stays there.
  const double limit = kMuR * R * kKn * 1e-5;
  const int steps = static_cast<int>(limit / (kr * w * dt)) + 20;
  for (int s = 0; s < steps; ++s) b.zero_outputs(), law->evaluate(b.view(dt));
  EXPECT_NEAR(b.roll[0], -limit, 1e-18);
  EXPECT_NEAR(b.ti[0], -limit, 1e-18);
  EXPECT_NEAR(b.tj[0], limit, 1e-18);
  EXPECT_EQ(b.roll[1], 0);
  EXPECT_EQ(b.roll[2], 0);
}

TEST(LinearRollingContact, TwistIsNotResistedAndTheSpringTurnsWithTheNormal) {
  auto law = make("linear_rolling");
  ContactTestBatch b = rolling_contact(0);
  b.rw = {0, 0, 3.0};  // spin about the normal only
  law->evaluate(b.view(1e-5));
  for (double m : b.roll) EXPECT_EQ(m, 0);
  for (double t : b.ti) EXPECT_EQ(t, 0);
  // A loaded spring, the normal tilted by 30° in the y–z plane: its normal part goes, its length stays.
  b.rw = {0, 0, 0};
  b.roll = {0, 1e-9, 0};
  const double a = M_PI / 6;
  b.normal = {0, std::sin(a), std::cos(a)};
  law->evaluate(b.view(1e-5));
  EXPECT_NEAR(b.roll[1] * b.normal[1] + b.roll[2] * b.normal[2], 0, 1e-24);
  EXPECT_NEAR(std::hypot(b.roll[1], b.roll[2]), 1e-9, 1e-22);
}

TEST(LinearRollingContact, ForcesAndArmTorquesAreLinearsExactly) {
  ContactTestBatch a(3, 2), b(3, 2);
  // Structure of arrays: the x of both contacts, then y, then z. Contact 0 along +z, contact 1 along +x.
  for (ContactTestBatch* x : {&a, &b}) {
    x->normal = {0, 1, 0, 0, 1, 0};
    x->overlap = {1e-5, 2e-5};
    x->rv = {0.01, 0.002, -0.02, 0.004, 0.03, 0};
    x->rw = {1.0, 0, 2.0, 0, 0.5, 0};  // the second contact does not roll
    x->ai = {0, 1e-3, 0, 0, 1e-3, 0};
    x->aj = {0, -1e-3, 0, 0, -1e-3, 0};
  }
  make("linear")->evaluate(a.view(1e-5));
  make("linear_rolling")->evaluate(b.view(1e-5));
  for (std::size_t k = 0; k < a.force.size(); ++k) EXPECT_EQ(a.force[k], b.force[k]);
  for (std::size_t k = 0; k < a.xi.size(); ++k) EXPECT_EQ(a.xi[k], b.xi[k]);
  // The torques differ by the rolling couple alone: +M_r on i, −M_r on j.
  for (std::size_t k = 0; k < a.ti.size(); ++k) {
    EXPECT_NEAR(b.ti[k] - a.ti[k], b.roll[k], 1e-22);
    EXPECT_NEAR(b.tj[k] - a.tj[k], -b.roll[k], 1e-22);
  }
  EXPECT_NE(b.at(b.roll, 0, 0), 0);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(b.at(b.roll, 1, c), 0);
}

TEST(LinearRollingContact, DiscsRollAboutZAndAnOpenedContactForgetsItsSpring) {
  auto law = make("linear_rolling");
  ContactTestBatch b(2);
  b.normal = {1, 0};
  b.overlap = {1e-5};
  b.rw = {2.0};
  law->evaluate(b.view(1e-5));
  EXPECT_NEAR(b.roll[0], -kKs * 1e-6 * 2.0 * 1e-5, 1e-22);
  EXPECT_NEAR(b.ti[0], b.roll[0], 1e-22);
  EXPECT_NEAR(b.tj[0], -b.roll[0], 1e-22);
  b.overlap = {-1e-6};
  b.zero_outputs();
  law->evaluate(b.view(1e-5));
  EXPECT_EQ(b.roll[0], 0);
  EXPECT_EQ(b.ti[0], 0);
}
