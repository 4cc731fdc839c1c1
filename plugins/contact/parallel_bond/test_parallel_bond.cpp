// Parallel bond (Potyondy & Cundall 2004; dissertation 4-3..4-11). The kernel: two bonded
// particles pulled apart, sheared, twisted and bent at a constant relative rate. Each load path
// checks the stiffness against k A, k J or k I, and the breaking point against the analytic one:
//   tension  δ_b = σ_c / k_n,        F_b = σ_c A
//   shear    δ_b = τ_c / k_s,        F_b = τ_c A
//   twist    θ_b = τ_c / (k_s r̄),   M_b = τ_c J / r̄
//   bending  θ_b = σ_c / (k_n r̄),   M_b = σ_c I / r̄
// The bond breaks within one step of the analytic point (the tolerance is one step's increment;
// the loads are then within one increment of k times it). Then the plugin on the engine's contact
// batches: the sign conventions of the API, momentum balance, release on breakage, walls, 2D.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "contact/parallel_bond/parallel_bond_kernel.hpp"
#include "testing/law_testing.hpp"

namespace {

namespace pb = cf::parallel_bond;
using pb::Vec3;

constexpr double kPi = std::numbers::pi;
constexpr double kRi = 1.5e-3, kRj = 1.0e-3;  // r̄ = 0.5 · 1 mm = 0.5 mm
// Stiff enough that the bond breaks after a small motion (the table's values need 0.1 m: see
// TableValuesNeedATenthOfAMetreOfOpening).
const pb::Params kParams{2e11, 8e10, 2e5, 1e5};
constexpr double kDt = 1e-6;

struct BondRun {
  int steps_intact = 0;      // steps before the one that broke the bond
  pb::Loads last_intact{};   // loads in the last step the bond held
  pb::State state{};
  bool broke = false;
};

// Drives one bond at a constant relative velocity and spin until it breaks (or max_steps).
BondRun drive(const pb::Section& s, const Vec3& n, const Vec3& v, const Vec3& w, int max_steps) {
  BondRun r;
  for (int k = 0; k < max_steps; ++k) {
    const pb::Loads l = pb::update(kParams, s, r.state, n, v, w, kDt);
    if (l.broke) {
      r.broke = true;
      return r;
    }
    r.last_intact = l;
    ++r.steps_intact;
  }
  return r;
}

const Vec3 kN{1, 0, 0}, kZero{0, 0, 0};

// The bond held at `intact` and broke one increment later: the analytic breaking point lies in
// between (up to rounding, 1e-9 relative).
void expect_breaks_within_one_step(double intact, double step, double analytic) {
  EXPECT_LE(intact, analytic * (1 + 1e-9));
  EXPECT_GE(intact + step, analytic * (1 - 1e-9));
}

}  // namespace

TEST(ParallelBondKernel, SectionOfASphereBond) {
  const pb::Section s = pb::section_3d(pb::bond_radius(0.5, kRi, kRj));
  const double r = 0.5e-3;
  EXPECT_DOUBLE_EQ(s.radius, r);  // λ min(r_i, r_j)
  EXPECT_DOUBLE_EQ(s.area, kPi * r * r);
  EXPECT_DOUBLE_EQ(s.polar, 0.5 * kPi * r * r * r * r);
  EXPECT_DOUBLE_EQ(s.inertia, 0.25 * kPi * r * r * r * r);
  EXPECT_DOUBLE_EQ(pb::bond_radius(0.5, kRj, kRi), r);  // symmetric in the pair
}

TEST(ParallelBondKernel, SectionOfADiscBondIsPfc2dRectangle) {
  const pb::Section s = pb::section_2d(pb::bond_radius(0.5, kRi, kRj), 1.0);
  const double r = 0.5e-3;
  EXPECT_DOUBLE_EQ(s.area, 2 * r);
  EXPECT_DOUBLE_EQ(s.inertia, 2.0 / 3.0 * r * r * r);
  EXPECT_EQ(s.polar, 0.0);
}

TEST(ParallelBondKernel, RejectsANonPositiveRadiusMultiplier) {
  EXPECT_THROW(pb::bond_radius(0.0, kRi, kRj), std::invalid_argument);
  EXPECT_THROW(pb::bond_radius(-0.5, kRi, kRj), std::invalid_argument);
  EXPECT_THROW(pb::bond_radius(0.5, kRi, 0.0), std::invalid_argument);
}

TEST(ParallelBondKernel, TensionStiffnessAndBreakingLoad) {
  const pb::Section s = pb::section_3d(pb::bond_radius(0.5, kRi, kRj));
  const double v = 1e-3;  // opening 1 nm per step
  const BondRun r = drive(s, kN, {v, 0, 0}, kZero, 10000);
  ASSERT_TRUE(r.broke);
  const double opening = r.steps_intact * v * kDt;
  // Force on i pulls it toward j (+n) by k_n A δ; the bond is in tension (F_n < 0).
  EXPECT_NEAR(r.last_intact.force_on_i[0], kParams.kn * s.area * opening, 1e-12 * kParams.kn * s.area * opening);
  EXPECT_TRUE(r.state.broken);
  EXPECT_NEAR(r.last_intact.sigma, kParams.kn * opening, 1e-9 * kParams.sigma_c);
  const double analytic = kParams.sigma_c / kParams.kn;  // 1 µm
  expect_breaks_within_one_step(opening, v * kDt, analytic);
  EXPECT_NEAR(r.last_intact.force_on_i[0], kParams.sigma_c * s.area, kParams.kn * s.area * v * kDt);
}

TEST(ParallelBondKernel, ShearStiffnessAndBreakingLoad) {
  const pb::Section s = pb::section_3d(pb::bond_radius(0.5, kRi, kRj));
  const double v = 1e-3;  // j slides along +y
  const BondRun r = drive(s, kN, {0, v, 0}, kZero, 10000);
  ASSERT_TRUE(r.broke);
  const double slip = r.steps_intact * v * kDt;
  // The bond drags i along with j (+y) by k_s A δ_s; no normal force, no moment.
  EXPECT_NEAR(r.last_intact.force_on_i[1], kParams.ks * s.area * slip, 1e-12 * kParams.ks * s.area * slip);
  EXPECT_EQ(r.last_intact.force_on_i[0], 0.0);
  EXPECT_EQ(pb::norm(r.last_intact.moment_on_i), 0.0);
  EXPECT_NEAR(r.last_intact.tau, kParams.ks * slip, 1e-9 * kParams.tau_c);
  expect_breaks_within_one_step(slip, v * kDt, kParams.tau_c / kParams.ks);
  EXPECT_NEAR(r.last_intact.force_on_i[1], kParams.tau_c * s.area, kParams.ks * s.area * v * kDt);
}

TEST(ParallelBondKernel, TwistStiffnessAndBreakingMoment) {
  const pb::Section s = pb::section_3d(pb::bond_radius(0.5, kRi, kRj));
  const double w = 1.0;  // rad/s about the normal
  const BondRun r = drive(s, kN, kZero, {w, 0, 0}, 100000);
  ASSERT_TRUE(r.broke);
  const double angle = r.steps_intact * w * kDt;
  EXPECT_NEAR(r.last_intact.moment_on_i[0], kParams.ks * s.polar * angle, 1e-12 * kParams.ks * s.polar * angle);
  EXPECT_EQ(pb::norm(r.last_intact.force_on_i), 0.0);
  EXPECT_NEAR(r.last_intact.tau, kParams.ks * s.radius * angle, 1e-9 * kParams.tau_c);
  expect_breaks_within_one_step(angle, w * kDt, kParams.tau_c / (kParams.ks * s.radius));
  EXPECT_NEAR(r.last_intact.moment_on_i[0], kParams.tau_c * s.polar / s.radius, kParams.ks * s.polar * w * kDt);
}

TEST(ParallelBondKernel, BendingStiffnessAndBreakingMoment) {
  const pb::Section s = pb::section_3d(pb::bond_radius(0.5, kRi, kRj));
  const double w = 1.0;  // rad/s about z, in the contact plane
  const BondRun r = drive(s, kN, kZero, {0, 0, w}, 100000);
  ASSERT_TRUE(r.broke);
  const double angle = r.steps_intact * w * kDt;
  EXPECT_NEAR(r.last_intact.moment_on_i[2], kParams.kn * s.inertia * angle, 1e-12 * kParams.kn * s.inertia * angle);
  EXPECT_NEAR(r.last_intact.sigma, kParams.kn * s.radius * angle, 1e-9 * kParams.sigma_c);
  EXPECT_EQ(r.last_intact.tau, 0.0);
  expect_breaks_within_one_step(angle, w * kDt, kParams.sigma_c / (kParams.kn * s.radius));
  EXPECT_NEAR(r.last_intact.moment_on_i[2], kParams.sigma_c * s.inertia / s.radius, kParams.kn * s.inertia * w * kDt);
}

TEST(ParallelBondKernel, TensionAndBendingAddOnTheRim) {
  // σ = −F_n/A + |M_s| r̄/I: half the tensile strength from each breaks the bond at once.
  const pb::Section s = pb::section_3d(pb::bond_radius(0.5, kRi, kRj));
  pb::State b;
  b.fn = -0.49 * kParams.sigma_c * s.area;
  b.ms = {0, 0.49 * kParams.sigma_c * s.inertia / s.radius, 0};
  EXPECT_NEAR(pb::tensile_stress(s, b), 0.98 * kParams.sigma_c, 1e-12 * kParams.sigma_c);
  EXPECT_FALSE(pb::update(kParams, s, b, kN, kZero, kZero, kDt).broke);
  b.fn = -0.52 * kParams.sigma_c * s.area;
  EXPECT_TRUE(pb::update(kParams, s, b, kN, kZero, kZero, kDt).broke);
}

TEST(ParallelBondKernel, CompressionNeverBreaks) {
  const pb::Section s = pb::section_3d(pb::bond_radius(0.5, kRi, kRj));
  // Closing by 100 times the tensile breaking opening: σ = −k_n δ stays negative.
  const double v = -1e-3;
  const BondRun r = drive(s, kN, {v, 0, 0}, kZero, 100000);
  EXPECT_FALSE(r.broke);
  EXPECT_FALSE(r.state.broken);
  const double closing = -r.steps_intact * v * kDt;  // 100 µm
  EXPECT_NEAR(r.state.fn, kParams.kn * s.area * closing, 1e-9 * kParams.kn * s.area * closing);
  EXPECT_LT(r.last_intact.sigma, 0);
  EXPECT_NEAR(r.last_intact.force_on_i[0], -kParams.kn * s.area * closing, 1e-9 * kParams.kn * s.area * closing);
}

TEST(ParallelBondKernel, BreakageIsIrreversible) {
  const pb::Section s = pb::section_3d(pb::bond_radius(0.5, kRi, kRj));
  BondRun r = drive(s, kN, {1e-3, 0, 0}, kZero, 10000);
  ASSERT_TRUE(r.broke);
  // Closing again, then shearing and bending: a broken bond carries nothing and stays broken.
  for (int k = 0; k < 5000; ++k) {
    const pb::Loads l = pb::update(kParams, s, r.state, kN, {-1e-3, 1e-3, 0}, {0, 0, 1.0}, kDt);
    ASSERT_FALSE(l.broke);
    ASSERT_EQ(pb::norm(l.force_on_i), 0.0);
    ASSERT_EQ(pb::norm(l.moment_on_i), 0.0);
  }
  EXPECT_TRUE(r.state.broken);
  EXPECT_EQ(r.state.fn, 0.0);
}

TEST(ParallelBondKernel, DiscBondStiffnessesAndNoTwist) {
  const pb::Section s = pb::section_2d(pb::bond_radius(0.5, kRi, kRj), 1.0);
  pb::State b;
  // One step of opening and of in-plane spin.
  const pb::Loads l = pb::update(kParams, s, b, kN, {1e-3, 0, 0}, {0, 0, 1.0}, kDt);
  ASSERT_FALSE(l.broke);
  EXPECT_NEAR(l.force_on_i[0], kParams.kn * 2 * s.radius * 1e-9, 1e-12 * kParams.kn * 2 * s.radius * 1e-9);
  EXPECT_NEAR(l.moment_on_i[2], kParams.kn * (2.0 / 3.0) * std::pow(s.radius, 3) * 1e-6,
              1e-12 * kParams.kn * (2.0 / 3.0) * std::pow(s.radius, 3) * 1e-6);
  EXPECT_EQ(b.mn, 0.0);
  EXPECT_TRUE(std::isfinite(l.tau));
}

TEST(ParallelBondKernel, ShearForceFollowsTheTurningContactPlane) {
  // Build a shear force along +y, then let the normal turn by 10° about z: the force stays in
  // the new contact plane with its magnitude.
  const pb::Section s = pb::section_3d(pb::bond_radius(0.5, kRi, kRj));
  pb::State b;
  pb::update(kParams, s, b, kN, {0, 1e-3, 0}, kZero, 100 * kDt);
  const double before = pb::norm(b.fs);
  const double a = 10 * kPi / 180;
  const Vec3 n2{std::cos(a), std::sin(a), 0};
  const pb::Loads l = pb::update(kParams, s, b, n2, kZero, kZero, kDt);
  EXPECT_NEAR(pb::dot(b.fs, n2), 0.0, 1e-15 * before);
  EXPECT_NEAR(pb::norm(b.fs), before, 1e-12 * before);
  EXPECT_NEAR(pb::dot(l.force_on_i, n2), 0.0, 1e-15 * before);
}

TEST(ParallelBondKernel, TableValuesNeedATenthOfAMetreOfOpening) {
  // Units: with Table 4.2 in SI (k_n0 = 5500 N/m³, σ_c = 550 Pa) the bond breaks
  // in tension only after δ = σ_c/k_n = 0.1 m, and adds k_n A ≈ 0.0043 N/m for r̄ = 0.5 mm.
  const pb::Params table{5500, 600, 550, 22};
  const pb::Section s = pb::section_3d(pb::bond_radius(0.5, kRi, kRj));
  pb::State b;
  const double dt = 1e-3;
  const Vec3 v{1.0, 0, 0};  // 1 mm per step
  int steps = 0;
  while (!pb::update(table, s, b, kN, v, kZero, dt).broke && steps < 1000) ++steps;
  // The last opening it held lies within one step (1 mm) below 0.1 m.
  EXPECT_LE(steps * 1e-3, 0.1 + 1e-12);
  EXPECT_GE(steps * 1e-3, 0.099 - 1e-12);
  EXPECT_NEAR(table.kn * s.area, 5500 * kPi * 0.25e-6, 1e-15);
}

// ------------------------------------------------------------------------------------------------
// The plugin on the engine's contact batches (plugin_api.hpp, ABI 3): loaded from the build's
// plugin folder as a scene loads it.
namespace {

const cf::RegisteredPlugin& plugin() { return cf::plugin_testing::load_plugin(cf::PluginKind::contact, "parallel_bond"); }

std::unique_ptr<cf::ContactLaw> make_law(bool rectangle = false, double gap = 0) {
  return plugin().info.make_contact(cf::ParamValues({{"radius_multiplier", 0.5},
                                                     {"normal_stiffness", kParams.kn},
                                                     {"shear_stiffness", kParams.ks},
                                                     {"tensile_strength", kParams.sigma_c},
                                                     {"shear_strength", kParams.tau_c},
                                                     {"bond_gap", gap},
                                                     {"section", rectangle ? 1.0 : 0.0},
                                                     {"thickness", 1.0},
                                                     {"stiffness_radius", 2e-3}}));
}

// One contact between sphere i at the origin and sphere j on +x, touching at x = r_i, as the
// engine hands it over: relative motion of i against j.
struct OneContact {
  int dim = 3, spin = 3;
  double normal[3] = {1, 0, 0}, overlap = 0, vrel[3] = {0, 0, 0}, wrel[3] = {0, 0, 0};
  double arm_i[3] = {kRi, 0, 0}, arm_j[3] = {-kRj, 0, 0};
  double meff = 1e-5, reff = kRi * kRj / (kRi + kRj), rmin = kRj;
  std::uint8_t fresh = 0, bonded = 1;
  double fn = 0, fs[3] = {0, 0, 0}, mn = 0, ms[3] = {0, 0, 0};
  double* state[4] = {&fn, fs, &mn, ms};
  double force[3] = {0, 0, 0}, torque_i[3] = {0, 0, 0}, torque_j[3] = {0, 0, 0};
  cf::ContactPair pair = cf::ContactPair::particle_particle;

  cf::ContactBatch batch() {
    cf::ContactBatch b;
    b.dim = dim, b.spin = spin, b.n = 1, b.stride = 1, b.pair = pair, b.dt = kDt;
    b.normal = normal, b.overlap = &overlap, b.rel_velocity = vrel, b.rel_omega = wrel;
    b.arm_i = arm_i, b.arm_j = arm_j, b.eff_mass = &meff, b.eff_radius = &reff, b.min_radius = &rmin;
    b.fresh = &fresh, b.bonded = &bonded, b.state = state;
    b.force = force, b.torque_i = torque_i, b.torque_j = torque_j;
    return b;
  }
  void step(const cf::ContactLaw& law) {
    for (double* o : {force, torque_i, torque_j}) std::fill_n(o, 3, 0.0);
    law.evaluate(batch());
  }
};

}  // namespace

TEST(ParallelBondPlugin, SchemaRejectsANonPositiveRadiusMultiplier) {
  const auto find = cf::plugin_testing::param_lookup(plugin().info);
  const cf::ParamSpec& lambda = find("radius_multiplier");
  EXPECT_EQ(lambda.min, 0.0);
  EXPECT_FALSE(lambda.min_inclusive);
  EXPECT_TRUE(lambda.required());
  EXPECT_EQ(find("normal_stiffness").unit, "N/m^3");
  EXPECT_EQ(find("tensile_strength").unit, "Pa");
  EXPECT_FALSE(find("tensile_strength").min_inclusive);
  EXPECT_EQ(plugin().info.fields.size(), 4u);
}

TEST(ParallelBondPlugin, StiffnessIsThatOfTheLargestBond) {
  const auto law = make_law();
  const double r = 0.5 * 2e-3, area = kPi * r * r;
  EXPECT_DOUBLE_EQ(law->stiffness().normal, kParams.kn * area);
  EXPECT_DOUBLE_EQ(law->stiffness().shear, kParams.ks * area);
  EXPECT_DOUBLE_EQ(make_law(true)->stiffness().normal, kParams.kn * 2 * r * 1.0);
  EXPECT_EQ(law->bond_gap(), 0.0);
  EXPECT_EQ(make_law(false, 5e-5)->bond_gap(), 5e-5);
}

TEST(ParallelBondPlugin, OpeningPullsThePairTogetherThenBreaksAndReleasesTheBond) {
  const auto law = make_law();
  OneContact c;
  c.vrel[0] = -1e-3;  // i moves away from j: the pair opens by 1 nm a step
  const pb::Section s = pb::section_3d(0.5 * kRj);
  int steps = 0;
  for (; steps < 10000 && c.bonded; ++steps) {
    c.step(*law);
    if (!c.bonded) break;
    const double opening = (steps + 1) * 1e-9;
    ASSERT_NEAR(c.force[0], kParams.kn * s.area * opening, 1e-9 * kParams.kn * s.area * opening);
    ASSERT_EQ(c.torque_i[1] * c.torque_i[1] + c.torque_i[2] * c.torque_i[2], 0.0);  // central force
  }
  ASSERT_FALSE(c.bonded);
  expect_breaks_within_one_step(steps * 1e-9, 1e-9, kParams.sigma_c / kParams.kn);
  // Released: the state is zero and nothing is added any more.
  EXPECT_EQ(c.fn, 0.0);
  c.step(*law);
  EXPECT_EQ(c.force[0], 0.0);
}

TEST(ParallelBondPlugin, AnyMotionConservesMomentumAndAngularMomentum) {
  // i at the origin, j at (r_i + r_j) x: the forces are opposite, and the torques about the
  // origin, x_i × F + x_j × (−F) + torque_i + torque_j, cancel.
  const auto law = make_law();
  OneContact c;
  c.vrel[0] = 2e-4, c.vrel[1] = -3e-4, c.vrel[2] = 5e-4;
  c.wrel[0] = 0.3, c.wrel[1] = -0.2, c.wrel[2] = 0.4;
  for (int k = 0; k < 200; ++k) c.step(*law);
  ASSERT_TRUE(c.bonded);
  const double xj[3] = {kRi + kRj, 0, 0};
  const double total[3] = {c.torque_i[0] + c.torque_j[0] - (xj[1] * c.force[2] - xj[2] * c.force[1]),
                           c.torque_i[1] + c.torque_j[1] - (xj[2] * c.force[0] - xj[0] * c.force[2]),
                           c.torque_i[2] + c.torque_j[2] - (xj[0] * c.force[1] - xj[1] * c.force[0])};
  const double scale = pb::norm({c.torque_i[0], c.torque_i[1], c.torque_i[2]});
  ASSERT_GT(scale, 0);
  for (double t : total) EXPECT_NEAR(t, 0.0, 1e-12 * scale);
}

TEST(ParallelBondPlugin, BendingCoupleActsOppositeOnTheTwoParticles) {
  const auto law = make_law();
  OneContact c;
  c.wrel[2] = -1.0;  // j turns +z against i
  c.step(*law);
  const pb::Section s = pb::section_3d(0.5 * kRj);
  // i is dragged along (+z), j held back: k_n I θ each way, no force.
  EXPECT_NEAR(c.torque_i[2], kParams.kn * s.inertia * 1e-6, 1e-12 * kParams.kn * s.inertia * 1e-6);
  EXPECT_NEAR(c.torque_j[2], -kParams.kn * s.inertia * 1e-6, 1e-12 * kParams.kn * s.inertia * 1e-6);
  EXPECT_EQ(pb::norm({c.force[0], c.force[1], c.force[2]}), 0.0);
}

TEST(ParallelBondPlugin, UnbondedContactsAndWallsGetNothing) {
  const auto law = make_law();
  OneContact free_pair;
  free_pair.bonded = 0;
  free_pair.vrel[0] = 1e-3;
  free_pair.step(*law);
  EXPECT_EQ(free_pair.force[0], 0.0);
  EXPECT_EQ(free_pair.fn, 0.0);
  OneContact wall;
  wall.pair = cf::ContactPair::particle_wall;
  wall.vrel[0] = 1e-3;
  wall.step(*law);
  EXPECT_EQ(wall.bonded, 0);  // a wall is never bonded: released at once
  EXPECT_EQ(wall.force[0], 0.0);
}

TEST(ParallelBondPlugin, DiscsUseTheRectangularSectionAndOneSpinComponent) {
  const auto law = make_law(true);
  OneContact c;
  c.dim = 2, c.spin = 1;
  c.vrel[0] = -1e-3;  // opening, 2 components per vector now
  c.wrel[0] = -1.0;   // j turns +z against i: the one spin component
  c.step(*law);
  const pb::Section s = pb::section_2d(0.5 * kRj, 1.0);
  EXPECT_NEAR(c.force[0], kParams.kn * s.area * 1e-9, 1e-12 * kParams.kn * s.area * 1e-9);
  EXPECT_NEAR(c.torque_i[0], kParams.kn * s.inertia * 1e-6, 1e-12 * kParams.kn * s.inertia * 1e-6);
  EXPECT_NEAR(c.torque_j[0], -kParams.kn * s.inertia * 1e-6, 1e-12 * kParams.kn * s.inertia * 1e-6);
  EXPECT_EQ(c.mn, 0.0);
}
