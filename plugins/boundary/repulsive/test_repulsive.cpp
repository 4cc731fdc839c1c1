// Unit tests of the `repulsive` boundary plugin (Monaghan 1994), loaded the way a scene loads it.
//     f = D [(r0/r)^p1 - (r0/r)^p2] / r along r_hat (fluid minus boundary), r < r0; else 0
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "testing/law_testing.hpp"

namespace {

using namespace cf::plugin_testing;

const cf::RegisteredPlugin& plugin() { return load_plugin(cf::PluginKind::boundary, "repulsive"); }

std::unique_ptr<cf::BoundaryLaw> make(double strength, double cutoff, double p1 = 12, double p2 = 4) {
  return plugin().info.make_boundary(cf::ParamValues({{"strength", strength}, {"cutoff", cutoff}, {"p1", p1}, {"p2", p2}}));
}

cf::BoundaryContext context(int dim = 2) {
  cf::BoundaryContext ctx;
  ctx.dim = dim;
  ctx.spacing = 0.004;
  ctx.smoothing_length = 1.3 * 0.004;
  ctx.gravity = 9.81;
  ctx.fluid_height = 0.25;
  return ctx;
}

// Acceleration of a fluid particle at `offset` (fluid minus boundary) from one boundary particle.
std::vector<double> accel(const cf::BoundaryLaw& law, const std::vector<double>& offset) {
  const int dim = static_cast<int>(offset.size());
  double r = 0;
  for (double c : offset) r += c * c;
  r = std::sqrt(r);
  std::vector<double> zero(dim, 0.0), normal(dim, 0.0), out(dim, -99.0);
  normal[dim - 1] = 1;
  const double rho = 2100;
  cf::BoundaryPairBatch b;
  b.dim = dim;
  b.n = 1;
  b.offset = offset.data();
  b.distance = &r;
  b.rel_velocity = zero.data();
  b.wall_normal = normal.data();
  b.fluid_density = &rho;
  b.accel = out.data();
  law.evaluate(b);
  return out;
}

double formula(double D, double r0, double p1, double p2, double r) {
  return r < r0 ? D * (std::pow(r0 / r, p1) - std::pow(r0 / r, p2)) / r : 0.0;
}

}  // namespace

TEST(RepulsivePlugin, DefaultsComeFromTheBoundaryContext) {
  auto law = make(0, 0);  // the schema defaults: strength 0 -> g H, cutoff 0 -> spacing
  const auto ctx = context();
  law->prepare(ctx);
  EXPECT_DOUBLE_EQ(law->range(), ctx.spacing);  // r0 = initial particle spacing
  const double D = ctx.gravity * ctx.fluid_height;
  const double r = 0.5 * ctx.spacing;
  const auto a = accel(*law, {0.0, r});
  EXPECT_NEAR(a[1], formula(D, ctx.spacing, 12, 4, r), 1e-13 * std::abs(a[1]));
  EXPECT_EQ(a[0], 0.0);
}

TEST(RepulsivePlugin, GivenValuesOverrideTheContext) {
  auto law = make(20, 0.003, 10, 5);
  law->prepare(context());
  EXPECT_DOUBLE_EQ(law->range(), 0.003);
  const auto a = accel(*law, {0.002, 0.0});
  EXPECT_NEAR(a[0], formula(20, 0.003, 10, 5, 0.002), 1e-13 * a[0]);
}

TEST(RepulsivePlugin, ZeroAtAndBeyondTheCutoff) {
  auto law = make(0, 0);
  const auto ctx = context();
  law->prepare(ctx);
  for (double f : {1.0, 1.0 + 1e-12, 1.01, 1.5, 2.0, 10.0}) {
    const auto a = accel(*law, {0.6 * f * ctx.spacing, 0.8 * f * ctx.spacing});
    EXPECT_EQ(a[0], 0.0) << "r / r0 = " << f;
    EXPECT_EQ(a[1], 0.0) << "r / r0 = " << f;
  }
  // Continuous at r0: the force goes to zero as r -> r0 from below.
  const auto just_inside = accel(*law, {0.0, (1 - 1e-9) * ctx.spacing});
  EXPECT_GT(just_inside[1], 0.0);
  EXPECT_LT(just_inside[1], 1e-5);
}

TEST(RepulsivePlugin, RepulsiveBelowTheCutoffAndMatchesTheFormula) {
  auto law = make(0, 0);
  const auto ctx = context();
  law->prepare(ctx);
  const double D = ctx.gravity * ctx.fluid_height, r0 = ctx.spacing;
  double previous = 0;
  for (double f = 0.95; f >= 0.1; f -= 0.05) {
    const double r = f * r0;
    // An oblique pair: the acceleration points along offset (away from the wall particle).
    const std::vector<double> offset = {r * std::cos(0.3), r * std::sin(0.3)};
    const auto a = accel(*law, offset);
    const double mag = std::hypot(a[0], a[1]);
    EXPECT_GT(a[0] * offset[0] + a[1] * offset[1], 0.0) << "not repulsive at r/r0 = " << f;
    EXPECT_NEAR(a[0] * offset[1] - a[1] * offset[0], 0.0, 1e-12 * mag * r) << "not along the pair";
    EXPECT_NEAR(mag, formula(D, r0, 12, 4, r), 1e-13 * mag) << "r/r0 = " << f;
    EXPECT_GT(mag, previous) << "grows as the particle comes closer";
    previous = mag;
  }
}

TEST(RepulsivePlugin, ThreeDimensionalPairs) {
  auto law = make(5, 0.01);
  law->prepare(context(3));
  const std::vector<double> offset = {0.002, -0.003, 0.004};
  const double r = std::sqrt(0.002 * 0.002 + 0.003 * 0.003 + 0.004 * 0.004);
  const auto a = accel(*law, offset);
  const double f = formula(5, 0.01, 12, 4, r);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], f * offset[k] / r, 1e-13 * f);
}

TEST(RepulsivePlugin, BatchOfManyPairs) {
  auto law = make(0, 0);
  const auto ctx = context();
  law->prepare(ctx);
  const std::size_t n = 200;
  std::vector<double> offset(2 * n), dist(n), vel(2 * n, 0.0), nrm(2 * n, 0.0), rho(n, 2100), out(2 * n, -1.0);
  for (std::size_t k = 0; k < n; ++k) {
    const double r = (0.05 + 1.5 * double(k) / n) * ctx.spacing, th = 0.1 * double(k);
    offset[2 * k] = r * std::cos(th), offset[2 * k + 1] = r * std::sin(th), dist[k] = r;
  }
  cf::BoundaryPairBatch b;
  b.dim = 2;
  b.n = n;
  b.offset = offset.data();
  b.distance = dist.data();
  b.rel_velocity = vel.data();
  b.wall_normal = nrm.data();
  b.fluid_density = rho.data();
  b.accel = out.data();
  law->evaluate(b);
  for (std::size_t k = 0; k < n; ++k) {
    const double f = formula(ctx.gravity * ctx.fluid_height, ctx.spacing, 12, 4, dist[k]);
    EXPECT_NEAR(out[2 * k], f * offset[2 * k] / dist[k], 1e-13 * std::abs(f) + 1e-300) << k;
    EXPECT_NEAR(out[2 * k + 1], f * offset[2 * k + 1] / dist[k], 1e-13 * std::abs(f) + 1e-300) << k;
  }
}

TEST(RepulsivePlugin, ParameterSchemaHasUnitsDefaultsAndRanges) {
  const auto& info = plugin().info;
  EXPECT_EQ(info.kind, cf::PluginKind::boundary);
  ASSERT_EQ(info.params.size(), 4u);
  const auto find = param_lookup(info);
  EXPECT_EQ(find("strength").unit, "m^2/s^2");  // D / r is an acceleration
  EXPECT_EQ(find("strength").default_value, 0);
  EXPECT_EQ(find("cutoff").unit, "m");
  EXPECT_EQ(find("cutoff").default_value, 0);
  EXPECT_EQ(find("p1").default_value, 12);
  EXPECT_EQ(find("p2").default_value, 4);
  EXPECT_EQ(find("p1").unit, "");
  for (const char* n : {"strength", "cutoff"}) EXPECT_EQ(find(n).min, 0) << n;
  for (const char* n : {"p1", "p2"}) EXPECT_FALSE(find(n).min_inclusive) << n;
  for (const auto& p : info.params) EXPECT_FALSE(p.description.empty()) << p.name;
}

TEST(RepulsivePlugin, RejectsExponentsThatWouldAttract) {
  EXPECT_THROW(make(1, 0.01, 4, 12), std::invalid_argument);
  EXPECT_THROW(make(1, 0.01, 4, 4), std::invalid_argument);
  // Through a scene: a located input error.
  auto resolve = [](const std::string& params) {
    const std::string text =
        "name: t\nmethod: sph\ndimension: 2\ndomain: {min: [-1, -1], max: [2, 2]}\nsph: {spacing: 0.1, sound_speed: 10}\n"
        "materials:\n  water: {law: newtonian, density: 1000, viscosity: 0.001}\n"
        "boundaries:\n  tank: {law: repulsive" +
        params +
        "}\nregions:\n  - {material: water, box: {min: [0.2, 0.2], max: [0.5, 0.5]}}\n"
        "  - {boundary: tank, walls: {min: [0, 0], max: [1, 1], sides: [y-]}}\ntime: {end: 0.1}\n";
    return resolve_scene(text, "repulsive_test.yaml");
  };
  EXPECT_NO_THROW(resolve(", strength: 20"));
  EXPECT_DOUBLE_EQ(resolve(", cutoff: \"4 mm\"").boundary_law(0)->values["cutoff"], 0.004);
  EXPECT_THROW(resolve(", p1: 2, p2: 4"), cf::InputError);
  EXPECT_THROW(resolve(", strength: -1"), cf::InputError);
  EXPECT_THROW(resolve(", p1: 0"), cf::InputError);
}
