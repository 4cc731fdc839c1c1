// Unit tests of the `linear` contact plugin on batches, against the closed forms of its README:
//     F_n = k_n δ + c_n u_n, c = 2 C sqrt(m_eff k), C_n(e) = −ln e / sqrt(π² + ln² e)
//     F_t = −k_s ξ − c_s v_t, |F_t| ≤ f |F_n|, ξ rotated into the tangent plane, then ξ += v_t Δt
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "testing/contact_batch.hpp"
#include "testing/law_testing.hpp"

namespace {

using namespace cf::plugin_testing;

const cf::RegisteredPlugin& plugin() { return load_plugin(cf::PluginKind::contact, "linear"); }

std::unique_ptr<cf::ContactLaw> make(std::map<std::string, double> over = {}) {
  std::map<std::string, double> p = {{"normal_stiffness", 2000}, {"shear_stiffness", 500}, {"friction", 0.3},
                                     {"normal_damping", 0},      {"shear_damping", 0},     {"restitution", 1},
                                     {"damping", 0},             {"tension", 0}};
  for (const auto& [k, v] : over) p[k] = v;
  return plugin().info.make_contact(cf::ParamValues(p));
}

using Batch = ContactTestBatch;

}  // namespace

TEST(LinearContact, SchemaCombinesStiffnessInSeriesAndFrictionByTheMinimum) {
  auto find = param_lookup(plugin().info);
  EXPECT_EQ(find("normal_stiffness").combine, cf::ParamSpec::Combine::series);
  EXPECT_EQ(find("shear_stiffness").combine, cf::ParamSpec::Combine::series);
  EXPECT_EQ(find("friction").combine, cf::ParamSpec::Combine::min);
  EXPECT_FALSE(find("normal_stiffness").min_inclusive);  // k_n = 0 or below is rejected
  EXPECT_EQ(find("friction").min, 0.0);
  ASSERT_EQ(plugin().info.fields.size(), 1u);
  EXPECT_EQ(plugin().info.fields[0].components, cf::FieldSpec::kVector);
  auto law = make();
  EXPECT_EQ(law->stiffness().normal, 2000);
  EXPECT_EQ(law->stiffness().shear, 500);
  EXPECT_LT(law->bond_gap(), 0);
}

TEST(LinearContact, NormalSpringAndDashpotFromTheDampingRatio) {
  const double C = 0.3, k = 2000, m = 1e-4, delta = 2e-5, un = 0.05;
  auto law = make({{"normal_damping", C}});
  Batch b(3, 2);
  // Contact 0 along +x approaching (v·n > 0), contact 1 along −z separating; structure of arrays
  // (x of both contacts, then y, then z).
  b.normal = {1, 0, 0, 0, 0, -1};
  b.overlap = {delta, delta};
  b.rv = {un, 0, 0, 0, 0, un};
  b.meff = {m, m};
  law->evaluate(b.view(1e-6));
  const double c = 2 * C * std::sqrt(m * k);
  EXPECT_NEAR(b.at(b.force, 0, 0), -(k * delta + c * un), 1e-15);  // pushed back along −n
  EXPECT_NEAR(b.at(b.force, 0, 1), 0, 1e-15);
  EXPECT_NEAR(b.at(b.force, 1, 2), (k * delta - c * un), 1e-15);  // separating: the dashpot pulls
  for (double t : b.ti) EXPECT_EQ(t, 0);                   // arms are zero here
}

TEST(LinearContact, RestitutionFormGivesTheCriticalRatioOfTheDampedSpring) {
  const double e = 0.3, k = 2000, m = 1e-4, un = 0.1;
  auto law = make({{"damping", 1}, {"restitution", e}});
  Batch b(3);
  b.normal = {0, 0, 1};
  b.rv = {0, 0, un};
  b.meff = {m};
  b.overlap = {1e-9};  // touching: the law acts only on overlap
  law->evaluate(b.view(1e-6));
  const double zeta = -std::log(e) / std::sqrt(M_PI * M_PI + std::log(e) * std::log(e));
  EXPECT_NEAR(zeta, 0.35785713, 1e-8);  // SCENE.md's β for e = 0.3
  EXPECT_NEAR(b.force[2], -k * 1e-9 - 2 * zeta * std::sqrt(m * k) * un, 1e-15);
}

TEST(LinearContact, RestitutionWithoutItsDampingFormIsRefused) {
  EXPECT_THROW(make({{"restitution", 0.5}}), std::invalid_argument);
}

TEST(LinearContact, ClampSwitchRemovesTheTensileDashpotForce) {
  for (int clamp : {0, 1}) {
    auto law = make({{"normal_damping", 0.5}, {"tension", double(clamp)}});
    Batch b(3);
    b.normal = {1, 0, 0};
    b.overlap = {1e-7};
    b.rv = {-0.1, 0, 0};  // separating fast
    law->evaluate(b.view(1e-6));
    const double fn = 2000 * 1e-7 - 2 * 0.5 * std::sqrt(1e-4 * 2000) * 0.1;
    ASSERT_LT(fn, 0);
    EXPECT_NEAR(b.force[0], clamp ? 0.0 : -fn, 1e-15) << "clamp " << clamp;
  }
}

TEST(LinearContact, ShearSpringIntegratesTheTangentialVelocityThenSlipsAtTheCoulombLimit) {
  const double k = 2000, ks = 500, f = 0.3, delta = 1e-5, vt = 0.01, dt = 1e-5;
  auto law = make();
  Batch b(3);
  b.normal = {0, 0, 1};
  b.overlap = {delta};
  b.rv = {vt, 0, 0};
  law->evaluate(b.view(dt));
  EXPECT_NEAR(b.xi[0], vt * dt, 1e-18);
  EXPECT_NEAR(b.force[0], -ks * vt * dt, 1e-15);
  // Keep sliding: the spring grows until |F_t| = f F_n, then stays there.
  const int stick_steps = static_cast<int>(f * k * delta / (ks * vt * dt));
  for (int s = 0; s < stick_steps + 20; ++s) {
    b.zero_outputs();
    law->evaluate(b.view(dt));
  }
  EXPECT_NEAR(b.force[0], -f * k * delta, 1e-12);
  EXPECT_NEAR(ks * b.xi[0], f * k * delta, 1e-12);  // the spring was rescaled to the limit
  EXPECT_NEAR(b.force[2], -k * delta, 1e-12);
}

TEST(LinearContact, SpringIsRotatedIntoTheNewTangentPlaneKeepingItsLength) {
  auto law = make({{"friction", 10}});
  Batch b(3);
  b.overlap = {1e-4};
  b.xi = {1e-6, 0, 0};
  // The normal tilted by 30° in the x–z plane: the spring's normal part goes, its length stays.
  const double a = M_PI / 6;
  b.normal = {std::sin(a), 0, std::cos(a)};
  law->evaluate(b.view(1e-6));
  double dot = 0, len = 0;
  for (int c = 0; c < 3; ++c) dot += b.xi[c] * b.normal[c], len += b.xi[c] * b.xi[c];
  EXPECT_NEAR(dot, 0, 1e-20);
  EXPECT_NEAR(std::sqrt(len), 1e-6, 1e-18);
}

TEST(LinearContact, TorquesAreTheArmsCrossTheForceOnEachSide) {
  auto law = make();
  Batch b(3);
  b.normal = {0, 0, 1};
  b.overlap = {1e-5};
  b.rv = {0.01, 0.02, 0};
  b.ai = {0, 0, 1e-3};
  b.aj = {0, 0, -2e-3};
  law->evaluate(b.view(1e-5));
  const double* F = b.force.data();
  const double* a = b.ai.data();
  const double* c = b.aj.data();
  EXPECT_NEAR(b.ti[0], a[1] * F[2] - a[2] * F[1], 1e-18);
  EXPECT_NEAR(b.ti[1], a[2] * F[0] - a[0] * F[2], 1e-18);
  EXPECT_NEAR(b.tj[0], -(c[1] * F[2] - c[2] * F[1]), 1e-18);
  EXPECT_NEAR(b.tj[1], -(c[2] * F[0] - c[0] * F[2]), 1e-18);
  EXPECT_NE(b.ti[0], 0);
}

TEST(LinearContact, OutputsAccumulateOverLawsOfAPair) {
  auto law = make();
  Batch b(2);
  b.normal = {1, 0};
  b.overlap = {1e-5};
  b.force = {1.0, 2.0};
  law->evaluate(b.view(1e-5));
  EXPECT_NEAR(b.force[0], 1.0 - 2000 * 1e-5, 1e-15);
  EXPECT_NEAR(b.force[1], 2.0, 1e-15);
}

TEST(LinearContact, DiscsIn2DHaveOneTorqueComponent) {
  auto law = make();
  Batch b(2);
  b.normal = {0, -1};
  b.overlap = {1e-5};
  b.rv = {0.01, 0};
  b.ai = {0, -1e-3};
  law->evaluate(b.view(1e-5));
  EXPECT_NEAR(b.force[1], 2000 * 1e-5, 1e-15);
  EXPECT_NEAR(b.force[0], -500 * 0.01 * 1e-5, 1e-15);
  EXPECT_NEAR(b.ti[0], b.ai[0] * b.force[1] - b.ai[1] * b.force[0], 1e-18);
}
