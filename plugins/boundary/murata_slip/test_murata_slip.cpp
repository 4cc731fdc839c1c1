// Unit tests of the `murata_slip` boundary plugin, loaded the way a scene loads it.
//     tau_s(u) = eta_s u + tau_sy u / sqrt(u^2 + eps^2), on the wall slip velocity u;
//     a = -w(s) tau Dx^(d-1) / m along the tangential velocity; u = v_t - max(s, Dx/4) tau / mu.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "testing/law_testing.hpp"

namespace {

using namespace cf::plugin_testing;

const cf::RegisteredPlugin& plugin() { return load_plugin(cf::PluginKind::boundary, "murata_slip"); }

constexpr double kDx = 0.004, kRho = 2100, kDt = 1e-4;

// explicit_viscosity: the engine's explicit viscous step limit holds (the default of a viscous scene).
std::unique_ptr<cf::BoundaryLaw> make(double tau_sy, double eta_s, double eps = 1e-6, int dim = 2, bool explicit_viscosity = true,
                                      bool implicit_traction = false) {
  auto law = plugin().info.make_boundary(
      cf::ParamValues({{"yield_stress", tau_sy}, {"slip_viscosity", eta_s}, {"layer_viscosity", 0}, {"layer_thickness", 0.002},
                       {"stick_velocity", eps}}));
  cf::BoundaryContext ctx;
  ctx.dim = dim;
  ctx.spacing = kDx;
  ctx.smoothing_length = 1.3 * kDx;
  ctx.gravity = 9.81;
  ctx.fluid_height = 0.25;
  ctx.fluid_density = kRho;
  ctx.max_time_step = kDt;
  ctx.explicit_viscosity = explicit_viscosity;
  ctx.implicit_traction = implicit_traction;
  law->prepare(ctx);
  return law;
}

double tau_s(double tau_sy, double eta_s, double eps, double u) { return eta_s * u + tau_sy * u / std::sqrt(u * u + eps * eps); }

struct Particle {
  double s = 0.5 * kDx;               // distance to the wall surface
  std::vector<double> n = {0, 1};     // wall normal into the fluid
  std::vector<double> v = {0.1, 0};   // velocity relative to the wall
  double mu = 0;                      // 0: inviscid (viscosity pointer null)
};

// Acceleration of each particle; the wall-facing area is Dx^(d-1), the mass rho Dx^d.
std::vector<std::vector<double>> accel(const cf::BoundaryLaw& law, const std::vector<Particle>& ps) {
  const int dim = static_cast<int>(ps.at(0).n.size());
  std::vector<double> s, n, v, m, rho, mu, out(ps.size() * dim, -99.0);
  bool viscous = false;
  for (const auto& p : ps) {
    s.push_back(p.s), m.push_back(kRho * std::pow(kDx, dim)), rho.push_back(kRho), mu.push_back(p.mu);
    n.insert(n.end(), p.n.begin(), p.n.end());
    v.insert(v.end(), p.v.begin(), p.v.end());
    viscous |= p.mu > 0;
  }
  cf::BoundaryParticleBatch b;
  b.dim = dim;
  b.n = ps.size();
  b.wall_distance = s.data();
  b.wall_normal = n.data();
  b.rel_velocity = v.data();
  b.mass = m.data();
  b.density = rho.data();
  b.viscosity = viscous ? mu.data() : nullptr;
  b.accel = out.data();
  law.evaluate_particles(b);
  std::vector<std::vector<double>> r;
  for (std::size_t k = 0; k < ps.size(); ++k) r.emplace_back(out.begin() + k * dim, out.begin() + (k + 1) * dim);
  return r;
}

std::vector<double> accel1(const cf::BoundaryLaw& law, const Particle& p) { return accel(law, {p})[0]; }

// The wall shear stress the law applied: |a| m / (w Dx^(d-1)) with w = 1 (s <= 0.75 Dx).
double stress_of(const std::vector<double>& a) {
  double a2 = 0;
  for (double c : a) a2 += c * c;
  return std::sqrt(a2) * kRho * kDx;
}

}  // namespace

TEST(MurataSlipPlugin, SchemaPresetsAndKind) {
  const auto& info = plugin().info;
  EXPECT_EQ(info.kind, cf::PluginKind::boundary);
  EXPECT_TRUE(info.replaces_wall_viscosity);
  const auto find = param_lookup(info);
  ASSERT_EQ(info.params.size(), 5u);
  EXPECT_EQ(find("yield_stress").unit, "Pa");
  EXPECT_EQ(find("slip_viscosity").unit, "Pa.s/m");  // a stress per velocity
  EXPECT_EQ(find("layer_viscosity").unit, "Pa.s");   // Table 5.1's unit, over the layer's thickness
  EXPECT_EQ(find("layer_thickness").unit, "m");
  EXPECT_EQ(find("stick_velocity").unit, "m/s");
  EXPECT_TRUE(find("yield_stress").required());
  EXPECT_EQ(find("slip_viscosity").default_value, 0);
  EXPECT_EQ(find("layer_viscosity").default_value, 0);
  EXPECT_EQ(find("layer_thickness").default_value, 0.002);
  EXPECT_FALSE(find("layer_thickness").min_inclusive);
  EXPECT_EQ(find("stick_velocity").default_value, 1e-6);
  EXPECT_FALSE(find("stick_velocity").min_inclusive);
  EXPECT_EQ(make(1, 1)->input(), cf::BoundaryInput::particles);
  EXPECT_DOUBLE_EQ(make(1, 1)->range(), 1.25 * kDx);
  // Table 5.1: tau_sy (Pa), eta_s of mortars No.5-7, read as a stress per velocity (Pa.s/m) and as
  // the slip layer's viscosity (Pa.s, `_layer`).
  const std::map<std::string, std::pair<double, double>> table = {
      {"mortar_no5", {2.0, 100}}, {"mortar_no6", {1.0, 40}}, {"mortar_no7", {0.2, 5}}};
  ASSERT_EQ(info.presets.size(), 6u);
  for (const auto& pr : info.presets) {
    const bool per_velocity = !pr.name.ends_with("_layer");
    const std::string mortar = per_velocity ? pr.name : pr.name.substr(0, pr.name.size() - 6);
    ASSERT_TRUE(table.count(mortar)) << pr.name;
    EXPECT_EQ(pr.values.at("yield_stress"), table.at(mortar).first) << pr.name;
    EXPECT_EQ(pr.values.at(per_velocity ? "slip_viscosity" : "layer_viscosity"), table.at(mortar).second) << pr.name;
    EXPECT_EQ(pr.values.count(per_velocity ? "layer_viscosity" : "slip_viscosity"), 0u) << pr.name;
  }
}

// The layer reading is the per-velocity law with eta_s = layer_viscosity / layer_thickness, and the
// two add.
TEST(MurataSlipPlugin, SlipLayerViscosityOverItsThicknessIsAStressPerVelocity) {
  auto layer = [](double eta_direct, double eta_layer, double thickness) {
    auto law = plugin().info.make_boundary(cf::ParamValues({{"yield_stress", 1.0}, {"slip_viscosity", eta_direct},
                                                            {"layer_viscosity", eta_layer}, {"layer_thickness", thickness},
                                                            {"stick_velocity", 1e-6}}));
    cf::BoundaryContext ctx;
    ctx.dim = 2, ctx.spacing = kDx, ctx.smoothing_length = 1.3 * kDx, ctx.gravity = 9.81, ctx.fluid_height = 0.25;
    ctx.fluid_density = kRho, ctx.max_time_step = kDt, ctx.explicit_viscosity = true;
    law->prepare(ctx);
    return law;
  };
  Particle p;
  p.v = {0.05, 0};
  // 40 Pa.s over 2 mm: 20 000 Pa.s/m; at 0.05 m/s, 1000 Pa + tau_sy.
  EXPECT_NEAR(stress_of(accel1(*layer(0, 40, 0.002), p)), 1000 + 1, 1e-6);
  EXPECT_NEAR(stress_of(accel1(*layer(0, 40, 0.002), p)), stress_of(accel1(*make(1.0, 20000), p)), 1e-9);
  EXPECT_NEAR(stress_of(accel1(*layer(100, 40, 0.001), p)), stress_of(accel1(*make(1.0, 40100), p)), 1e-9);
}

// Inviscid fluid: the slip velocity is the particle's tangential velocity.
TEST(MurataSlipPlugin, TractionIsTheRegularisedMurataLawAgainstTheTangentialVelocity) {
  const double tau_sy = 2, eta_s = 100, eps = 1e-6;
  auto law = make(tau_sy, eta_s, eps);
  for (double u : {1e-3, 0.015, 0.1, 0.5}) {
    Particle p;
    p.v = {u, -0.3};  // the normal component plays no part
    const auto a = accel1(*law, p);
    EXPECT_NEAR(a[0], -tau_s(tau_sy, eta_s, eps, u) * kDx / (kRho * kDx * kDx), 1e-12 * std::abs(a[0])) << u;
    EXPECT_EQ(a[1], 0.0);
    // Above eps the regularisation is invisible: Murata's tau_s = eta_s u + tau_sy within 1e-6.
    EXPECT_NEAR(stress_of(a), eta_s * u + tau_sy, 1e-6 * (eta_s * u + tau_sy)) << u;
  }
  Particle rest;
  rest.v = {0, 0.2};  // only normal motion: no traction
  EXPECT_EQ(accel1(*law, rest), (std::vector<double>{0.0, 0.0}));
}

TEST(MurataSlipPlugin, ObliqueWallAndThreeDimensions) {
  auto law = make(1, 40, 1e-6, 3);
  Particle p;
  const double c = 1 / std::sqrt(3.0);
  p.n = {c, c, c};
  p.v = {0.2, -0.1, 0.05};
  const auto a = accel1(*law, p);
  const double vn = (0.2 - 0.1 + 0.05) * c;
  const std::vector<double> vt = {0.2 - vn * c, -0.1 - vn * c, 0.05 - vn * c};
  const double u = std::sqrt(vt[0] * vt[0] + vt[1] * vt[1] + vt[2] * vt[2]);
  const double f = tau_s(1, 40, 1e-6, u) * kDx * kDx / (kRho * kDx * kDx * kDx);  // area Dx^2 in 3D
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], -f * vt[k] / u, 1e-12 * f) << k;
  EXPECT_NEAR(a[0] * c + a[1] * c + a[2] * c, 0.0, 1e-12 * f) << "tangential";
}

// Wall-adjacent: weight 1 up to 0.75 Dx, linear to 0 at 1.25 Dx (continuous), 0 beyond.
TEST(MurataSlipPlugin, WallAdjacentWeight) {
  auto law = make(2, 100);
  Particle p;
  const double full = accel1(*law, p)[0];
  ASSERT_LT(full, 0);
  for (double s : {-0.2, 0.0, 0.3, 0.75}) {
    p.s = s * kDx;
    EXPECT_DOUBLE_EQ(accel1(*law, p)[0], full) << s;
  }
  for (double s : {0.8, 1.0, 1.2}) {
    p.s = s * kDx;
    EXPECT_NEAR(accel1(*law, p)[0], full * (1.25 - s) / 0.5, 1e-12 * std::abs(full)) << s;
  }
  for (double s : {1.25, 1.5, 3.0}) {
    p.s = s * kDx;
    EXPECT_EQ(accel1(*law, p)[0], 0.0) << s;
  }
}

// Continuous and monotone through the stick branch: the stress rises from 0 with u, never
// decreases, and has no jump (eps = 1 mm/s keeps the slope below the inviscid cap here).
TEST(MurataSlipPlugin, StickBranchIsContinuousAndMonotone) {
  const double tau_sy = 1, eta_s = 40, eps = 1e-3;
  auto law = make(tau_sy, eta_s, eps);
  auto stress = [&](double u) {
    Particle p;
    p.v = {u, 0};
    return stress_of(accel1(*law, p));
  };
  double prev = 0;
  for (int k = -160; k <= 0; ++k) {
    const double u = std::pow(10.0, k / 20.0);
    const double tau = stress(u);
    EXPECT_GT(tau, prev) << u;
    EXPECT_NEAR(tau, tau_s(tau_sy, eta_s, eps, u), 1e-12 * tau) << u;
    // No jump: a relative step of 1e-9 in u moves the stress by at most the law's slope times it.
    EXPECT_LE(stress(u * (1 + 1e-9)) - tau, (eta_s + tau_sy / eps) * u * 1e-9 * (1 + 1e-6) + 1e-15) << u;
    prev = tau;
  }
  // Below tau_sy: a creep, at u = eps/2 the stress is tau_sy/sqrt(5) + eta_s eps/2.
  EXPECT_NEAR(stress(0.5 * eps), tau_sy / std::sqrt(5.0) + eta_s * 0.5 * eps, 1e-12);
}

// Viscous fluid: the particle at s moves at u_wall + s tau/mu (the fluid between it and the wall is
// sheared by the wall stress), and the law holds at the wall: tau = tau_s(u_wall).
TEST(MurataSlipPlugin, SlipVelocityIsExtrapolatedToTheWallSurface) {
  const double tau_sy = 2, eta_s = 100, eps = 1e-6, mu = 50;
  auto law = make(tau_sy, eta_s, eps);
  for (double u_wall : {0.0, 1e-7, 1e-6, 1e-4, 0.01, 0.2}) {
    for (double s : {0.5 * kDx, 0.7 * kDx}) {
      const double tau = tau_s(tau_sy, eta_s, eps, u_wall);
      Particle p;
      p.s = s, p.mu = mu;
      p.v = {u_wall + s * tau / mu, 0};
      if (p.v[0] == 0) continue;
      EXPECT_NEAR(stress_of(accel1(*law, p)), tau, 1e-9 * tau + 1e-15) << "u_wall = " << u_wall << ", s = " << s;
    }
  }
  // Closer than Dx/4 the fluid layer counts as Dx/4 thick (the no-slip mirror's cap).
  Particle close;
  close.s = 0.1 * kDx, close.mu = mu;
  const double tau = tau_s(tau_sy, eta_s, eps, 0.01);
  close.v = {0.01 + 0.25 * kDx * tau / mu, 0};
  EXPECT_NEAR(stress_of(accel1(*law, close)), tau, 1e-9 * tau);
}

// Below tau_sy with a viscous fluid the wall sticks: the stress is the no-slip wall's mu v / s.
TEST(MurataSlipPlugin, StickIsANoSlipWallForAViscousFluid) {
  const double mu = 1e-3, s = 0.5 * kDx, v = 1e-4;  // mu v / s = 0.05 Pa, far below tau_sy
  auto law = make(1, 40, 1e-9);
  Particle p;
  p.s = s, p.mu = mu, p.v = {v, 0};
  EXPECT_NEAR(stress_of(accel1(*law, p)), mu * v / s, 1e-6 * mu * v / s);
}

// An inviscid fluid has no layer between particle and wall: the stick slope is capped at
// rho Dx / (2 dt_max), the stiffest the explicit step integrates.
TEST(MurataSlipPlugin, InviscidStickSlopeIsCappedForTheTimeStep) {
  auto law = make(2, 100, 1e-9);  // slope tau_sy / eps = 2e9 Pa.s/m
  const double k_max = kRho * kDx / (2 * kDt);
  Particle p;
  p.v = {1e-6, 0};
  EXPECT_NEAR(stress_of(accel1(*law, p)), k_max * 1e-6, 1e-9 * k_max * 1e-6);
  // Far above the stick branch the cap is not reached.
  p.v = {1.0, 0};
  EXPECT_NEAR(stress_of(accel1(*law, p)), tau_s(2, 100, 1e-9, 1.0), 1e-9 * 102);
}

// With implicit viscosity the engine integrates the traction implicitly (implicit_traction), so the
// viscous stick branch (slope mu/s') is the law's own, as with explicit viscosity. Only a viscous
// fluid whose step bounds neither (no implicit traction, no explicit viscous limit) would need the
// cap rho Dx / (2 dt_max) v of the inviscid case.
TEST(MurataSlipPlugin, ImplicitTractionKeepsTheStiffStick) {
  const double mu = 800, s = 0.5 * kDx, v = 1e-5;  // mu v / s = 4 Pa > tau_sy: would stick hard
  const double k_max = kRho * kDx / (2 * kDt);
  Particle p;
  p.s = s, p.mu = mu, p.v = {v, 0};
  auto implicit = make(5, 100, 1e-9, 2, false, true);
  auto explicit_law = make(5, 100, 1e-9, 2, true);
  auto unbounded = make(5, 100, 1e-9, 2, false, false);
  EXPECT_DOUBLE_EQ(stress_of(accel1(*implicit, p)), stress_of(accel1(*explicit_law, p)));
  EXPECT_GT(stress_of(accel1(*implicit, p)), 2 * k_max * v);
  EXPECT_NEAR(stress_of(accel1(*unbounded, p)), k_max * v, 1e-9 * k_max * v);
}

TEST(MurataSlipPlugin, BatchEqualsSingleParticles) {
  auto law = make(1, 40);
  std::vector<Particle> ps;
  for (int k = 0; k < 300; ++k) {
    Particle p;
    const double th = 0.05 * k;
    p.n = {std::sin(th), std::cos(th)};
    p.v = {1e-3 * k * std::cos(3 * th), 1e-3 * std::sin(th)};
    p.s = (k % 7) * 0.2 * kDx;
    p.mu = (k % 3) ? 10.0 * k : 1e-3;
    ps.push_back(p);
  }
  const auto all = accel(*law, ps);
  for (std::size_t k = 0; k < ps.size(); ++k) {
    const auto one = accel1(*law, ps[k]);
    EXPECT_EQ(all[k], one) << k;
  }
}

TEST(MurataSlipPlugin, SceneDefaultsToFreeSlipAndRejectsNoSlip) {
  auto resolve = [](const std::string& wall) {
    const std::string text =
        "name: t\nmethod: sph\ndimension: 2\ndomain: {min: [-1, -1], max: [2, 2]}\nsph: {spacing: 0.1, sound_speed: 10}\n"
        "materials:\n  water: {law: newtonian, density: 1000, viscosity: 0.001}\n"
        "boundaries:\n  tank: " + wall +
        "\nregions:\n  - {material: water, box: {min: [0.2, 0.2], max: [0.5, 0.5]}}\n"
        "  - {boundary: tank, walls: {min: [0, 0], max: [1, 1], sides: [y-]}}\ntime: {end: 0.1}\n";
    return resolve_scene(text, "murata_test.yaml");
  };
  auto s = resolve("{law: murata_slip, preset: mortar_no6}");
  EXPECT_FALSE(s.no_slip(0)) << "a murata_slip wall is free slip in the viscous sums";
  EXPECT_DOUBLE_EQ(s.boundary_law(0)->values["yield_stress"], 1.0);
  EXPECT_DOUBLE_EQ(s.boundary_law(0)->values["slip_viscosity"], 40);
  EXPECT_DOUBLE_EQ(s.boundary_law(0)->values["layer_viscosity"], 0);
  const auto layer = resolve("{law: murata_slip, preset: mortar_no6_layer, layer_thickness: 1 mm}");
  EXPECT_DOUBLE_EQ(layer.boundary_law(0)->values["layer_viscosity"], 40);
  EXPECT_DOUBLE_EQ(layer.boundary_law(0)->values["layer_thickness"], 0.001);
  EXPECT_DOUBLE_EQ(layer.boundary_law(0)->values["slip_viscosity"], 0);
  EXPECT_FALSE(resolve("{law: murata_slip, viscous: free_slip, yield_stress: 2, slip_viscosity: 100}").no_slip(0));
  EXPECT_DOUBLE_EQ(resolve("{law: murata_slip, preset: mortar_no5, yield_stress: 3}").boundary_law(0)->values["yield_stress"], 3);
  try {
    resolve("{law: murata_slip, viscous: no_slip, preset: mortar_no7}");
    ADD_FAILURE() << "viscous: no_slip accepted on a murata_slip wall";
  } catch (const cf::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "murata_test.yaml:9:37: boundaries.tank.viscous: boundary 'tank': its law 'murata_slip' is the wall's tangential "
              "traction and replaces the no-slip viscous coupling; write 'viscous: free_slip' or leave 'viscous' out");
  }
  EXPECT_THROW(resolve("{law: murata_slip}"), cf::InputError);  // yield_stress missing
  EXPECT_THROW(resolve("{law: murata_slip, preset: mortar_no5_layer, layer_thickness: 0}"), cf::InputError);
  EXPECT_THROW(resolve("{law: murata_slip, preset: mortar_no8}"), cf::InputError);
  EXPECT_THROW(resolve("{law: murata_slip, preset: mortar_no5, stick_velocity: 0}"), cf::InputError);
  EXPECT_THROW(resolve("{law: murata_slip, preset: mortar_no5, slip_viscosity: -1}"), cf::InputError);
}
