// DEM verification (issue 5): the method and the `linear` contact against analytic results.
//  (1) normal impact, sphere–sphere and sphere–wall: restitution e = exp(−πζ/sqrt(1−ζ²)) and
//      contact duration t_c = π / sqrt(k/m_eff − (c/2m_eff)²), for several damping ratios, with
//      errors that fall as the steps per contact grow (tolerance C / steps per contact);
//  (2) a sphere on an incline rolls without slipping (a = 5/7 g sin α) up to tan α = 3.5 f and
//      slips beyond (a = g (sin α − f cos α));
//  (2) a clump block on an incline sticks below tan α = f and slides above it;
//  (4) the inertia tensor of known clumps; a torque-free clump keeps its angular momentum and
//      energy over 10⁴ steps;
//  (6) a settling bed of 2000 spheres comes to rest inside its box at a random packing fraction.
// The scenes run in-process, one thread, through the same parse/resolve/method path as cfsim.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/particle_store.hpp"
#include "methods/dem/dem.hpp"
#include "plugin/registry.hpp"
#include "scene/scene.hpp"
#include "support/support.hpp"

namespace {

struct DemRun {
  std::unique_ptr<cf::Scene> scene;
  std::unique_ptr<cf::PluginLoader> loader;
  std::unique_ptr<cf::Method> method;
  cf::ParticleStore store;

  explicit DemRun(const cf::Scene& parsed) {
    omp_set_num_threads(1);
    scene = std::make_unique<cf::Scene>(parsed);
    loader = std::make_unique<cf::PluginLoader>(std::vector<std::string>{CFSIM_PLUGIN_DIR});
    cf::resolve_plugins(*scene, *loader);
    method = cf::make_dem(*scene);
    method->setup(store);
  }
  void step() {
    method->prepare(store);
    method->advance(store);
  }
  double time() { return method->clock().time; }
  bool done() { return time() >= scene->time.end; }
  // Index of the particle with persistent id `id` (the store reorders).
  std::size_t at(std::int64_t id) const {
    for (std::size_t i = 0; i < store.size(); ++i)
      if (store.ids()[i] == id) return i;
    throw std::runtime_error("no particle " + std::to_string(id));
  }
  const double* f(const char* name, std::int64_t id, int comps) const { return store.f64(name) + at(id) * comps; }
};

const double kR = 1.5e-3, kRho = 2088, kK = 2000, kV0 = 0.05;
const double kMass = kRho * 4.0 / 3.0 * M_PI * kR * kR * kR;

struct Impact {
  double e = 0, tc = 0, e_exact = 0, tc_exact = 0, wall_s = 0, steps_per_contact = 0;
};

// Two spheres approaching head on at ±v0 along x (or one sphere falling onto a floor at v0), no
// gravity, a gap of 0.02 mm plus `phase` of the distance closed in one step (where in a step the
// contact starts changes the error's sign); runs until the contact is over.
Impact impact(double zeta, double steps_per_contact, bool wall, double phase) {
  const double meff = wall ? kMass : kMass / 2;
  Impact r;
  const double wn = std::sqrt(kK / meff);
  r.tc_exact = M_PI / (wn * std::sqrt(1 - zeta * zeta));
  r.e_exact = std::exp(-M_PI * zeta / std::sqrt(1 - zeta * zeta));
  const double dt = r.tc_exact / steps_per_contact;
  r.steps_per_contact = steps_per_contact;
  const double gap = 2e-5 + phase * (wall ? 1 : 2) * kV0 * dt;
  const double t_hit = wall ? gap / kV0 : gap / (2 * kV0);
  const std::string law = fmt::format(
      "law: linear, normal_stiffness: {}, shear_stiffness: 0, friction: 0, normal_damping: {}", kK, zeta);
  std::string yaml = fmt::format(
      "name: impact\nmethod: dem\ndimension: 3\ndomain: {{min: [-0.01, -0.01, -0.01], max: [0.01, 0.01, 0.01]}}\n"
      "dem:\n  safety_factor: 1\n  combine: per_pair\n",
      0);
  if (wall) {
    yaml += "  walls:\n    floor: {plane: {point: [0, 0, 0], normal: [0, 0, 1]}}\n";
    yaml += "  contacts:\n    - {between: [grains, grains], " + law + "}\n    - {between: [grains, floor], " + law + "}\n";
    yaml += fmt::format("materials: {{grains: {{density: {}}}}}\nregions:\n"
                        "  - {{material: grains, radius: {}, points: [[0, 0, {}]], velocity: [0, 0, {}]}}\n",
                        kRho, kR, kR + gap, -kV0);
  } else {
    yaml += "  contacts:\n    - {between: [grains, grains], " + law + "}\n";
    yaml += fmt::format("materials: {{grains: {{density: {}}}}}\nregions:\n"
                        "  - {{material: grains, radius: {}, points: [[0, 0, 0]], velocity: [{}, 0, 0]}}\n"
                        "  - {{material: grains, radius: {}, points: [[{}, 0, 0]], velocity: [{}, 0, 0]}}\n",
                        kRho, kR, kV0, kR, 2 * kR + gap, -kV0);
  }
  yaml += fmt::format("time: {{end: {}, dt_max: {}}}\n", t_hit + 1.5 * r.tc_exact, dt);
  DemRun run(cf::parse_scene_text(yaml, "impact.yaml"));
  const int axis = wall ? 2 : 0;
  auto overlap = [&] {
    if (wall) return kR - run.f("position", 0, 3)[2];
    return 2 * kR - (run.f("position", 1, 3)[0] - run.f("position", 0, 3)[0]);
  };
  auto approach = [&] {
    if (wall) return -run.f("velocity", 0, 3)[2];
    return run.f("velocity", 0, 3)[axis] - run.f("velocity", 1, 3)[axis];
  };
  const double u0 = approach();
  double t_start = -1, t_end = -1, prev_d = overlap(), prev_t = 0;
  auto t0 = std::chrono::steady_clock::now();
  while (!run.done()) {
    run.step();
    const double d = overlap(), t = run.time();
    // Contact start and end where the overlap changes sign, interpolated within the step.
    if (t_start < 0 && prev_d <= 0 && d > 0) t_start = prev_t + (t - prev_t) * (-prev_d) / (d - prev_d);
    if (t_start >= 0 && t_end < 0 && prev_d > 0 && d <= 0) t_end = prev_t + (t - prev_t) * prev_d / (prev_d - d);
    prev_d = d, prev_t = t;
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(t_end, t_start) << "the contact did not end";
  r.tc = t_end - t_start;
  r.e = -approach() / u0;
  return r;
}

class ImpactTest : public ::testing::TestWithParam<bool> {};

TEST_P(ImpactTest, RestitutionAndDurationConvergeToTheDampedSpring) {
  const bool wall = GetParam();
  std::printf("%s impact: zeta, steps/contact, e, e_exact, |e err|, t_c err (rel), wall s\n", wall ? "sphere-wall" : "sphere-sphere");
  for (double zeta : {0.0, 0.1, 0.3, 0.6}) {
    double prev_err = 1;
    for (double n : {10.0, 20.0, 40.0, 80.0}) {
      // The worst error over four start phases within a step.
      double e_err = 0, tc_err = 0;
      Impact r;
      for (double phase : {0.0, 0.25, 0.5, 0.75}) {
        r = impact(zeta, n, wall, phase);
        e_err = std::max(e_err, std::abs(r.e - r.e_exact)), tc_err = std::max(tc_err, std::abs(r.tc / r.tc_exact - 1));
      }
      std::printf("  %.1f %5.0f %.6f %.6f %.2e %.2e %.4f\n", zeta, n, r.e, r.e_exact, e_err, tc_err, r.wall_s);
      // First order in the step (the dashpot sees the half-step velocity): C / steps per contact,
      // with C from the measured worst 0.63 (e, t_c) at ζ = 0.3-0.6 plus a margin.
      EXPECT_LT(e_err, 0.7 / n) << "zeta " << zeta << ", " << n << " steps per contact";
      EXPECT_LT(tc_err, 0.7 / n) << "zeta " << zeta << ", " << n << " steps per contact";
      // Halving the step must cut the error (about in half) once the contact is resolved.
      if (zeta > 0 && n >= 40) {
        EXPECT_LT(e_err, 0.7 * prev_err) << "the error must fall as the step shrinks (zeta " << zeta << ")";
      }
      prev_err = e_err;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Dem, ImpactTest, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& p) { return p.param ? "SphereWall" : "SphereSphere"; });

// A sphere released on an incline of angle α (gravity tilted in the x–z plane, floor z = 0).
struct Incline {
  double accel = 0, spin_accel = 0, slip = 0, speed = 0;
};

Incline incline(double tan_alpha, double friction) {
  const double a = std::atan(tan_alpha), g = 9.81;
  const std::string law = fmt::format(
      "law: linear, normal_stiffness: {}, shear_stiffness: {}, friction: {}, normal_damping: 0.7, shear_damping: 0.3", kK,
      2.0 / 7.0 * kK, friction);
  const std::string yaml = fmt::format(
      "name: incline\nmethod: dem\ndimension: 3\ndomain: {{min: [-0.5, -0.01, -0.01], max: [0.5, 0.01, 0.01]}}\n"
      "gravity: [{}, 0, {}]\n"
      "dem:\n  walls:\n    floor: {{plane: {{point: [0, 0, 0], normal: [0, 0, 1]}}, {}}}\n"
      "materials: {{grains: {{density: {}, {}}}}}\n"
      "regions:\n  - {{material: grains, radius: {}, points: [[0, 0, {}]]}}\n"
      "time: {{end: 0.06}}\n",
      g * std::sin(a), -g * std::cos(a), law, kRho, law, kR, kR + 1e-7);
  DemRun run(cf::parse_scene_text(yaml, "incline.yaml"));
  double v1 = 0, w1 = 0, t1 = 0;
  while (!run.done()) {
    run.step();
    if (t1 == 0 && run.time() >= 0.03) t1 = run.time(), v1 = run.f("velocity", 0, 3)[0], w1 = run.f("angular_velocity", 0, 3)[1];
  }
  Incline r;
  const double v2 = run.f("velocity", 0, 3)[0], w2 = run.f("angular_velocity", 0, 3)[1];
  r.accel = (v2 - v1) / (run.time() - t1);
  r.spin_accel = (w2 - w1) / (run.time() - t1);
  const double z = run.f("position", 0, 3)[2];
  r.slip = v2 - w2 * z;  // velocity of the contact point (ω_y > 0 rolls towards +x)
  r.speed = v2;
  return r;
}

TEST(DemVerification, SphereRollsWithoutSlippingUpToTanAlphaOf3Point5TimesFriction) {
  const double f = 0.2, g = 9.81;
  for (double ratio : {0.5, 0.9}) {  // tan α / (3.5 f)
    const double t = ratio * 3.5 * f, a = std::atan(t);
    Incline r = incline(t, f);
    const double rolling = 5.0 / 7.0 * g * std::sin(a);
    std::printf("roll: tan a = %.3f: accel %.5f (rolling %.5f), slip %.2e of speed %.3f\n", t, r.accel, rolling, r.slip, r.speed);
    EXPECT_NEAR(r.accel / rolling, 1, 0.01) << "tan a = " << t;
    EXPECT_LT(std::abs(r.slip), 1e-3 * r.speed) << "tan a = " << t;
  }
  for (double ratio : {1.2, 2.0}) {
    const double t = ratio * 3.5 * f, a = std::atan(t);
    Incline r = incline(t, f);
    const double sliding = g * (std::sin(a) - f * std::cos(a));
    const double spin = 2.5 * f * g * std::cos(a) / kR;  // torque f N r over I = 0.4 m r²
    std::printf("slip: tan a = %.3f: accel %.5f (sliding %.5f), spin accel %.2f (%.2f)\n", t, r.accel, sliding, r.spin_accel, spin);
    EXPECT_NEAR(r.accel / sliding, 1, 0.01) << "tan a = " << t;
    EXPECT_NEAR(r.spin_accel / spin, 1, 0.01) << "tan a = " << t;
    EXPECT_GT(r.slip, 0.05 * r.speed) << "tan a = " << t;
  }
}

TEST(DemVerification, SettlingBedComesToRestInsideItsBoxAtARandomPacking) {
  DemRun run(cf::parse_scene_file(cf::test::source_path("configs/verification/dem_settle_bed.yaml")));
  const std::size_t n = run.store.size();
  ASSERT_EQ(n, 2000u);
  double pe0 = 0;
  const double* x0 = run.store.f64("position");
  const double* m = run.store.f64("mass");
  for (std::size_t i = 0; i < n; ++i) pe0 += m[i] * 9.81 * x0[i * 3 + 2];
  auto t0 = std::chrono::steady_clock::now();
  while (!run.done()) run.step();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The store reorders its particles while running: every field is looked up again.
  const double* x = run.store.f64("position");
  const double* r = run.store.f64("radius");
  m = run.store.f64("mass");
  double pe1 = 0, zsum = 0;
  const double L = 0.0385;
  std::size_t outside = 0;
  for (std::size_t i = 0; i < n; ++i) {
    pe1 += m[i] * 9.81 * x[i * 3 + 2];
    zsum += x[i * 3 + 2];
    for (int a = 0; a < 2; ++a) outside += x[i * 3 + a] < r[i] * 0.9 || x[i * 3 + a] > L - r[i] * 0.9;
    outside += x[i * 3 + 2] < r[i] * 0.9;
  }
  auto metrics = run.method->metrics();
  const double ke = metrics["kinetic_energy_J"] + metrics["rotational_energy_J"];
  // At rest: the kinetic energy left is a millionth of the potential energy the fall released.
  const double released = pe0 - pe1;
  // Packing fraction sampled on a grid in the bed's interior, 2 diameters from walls, floor and top.
  const double d = 3e-3, top = 2 * zsum / n;
  const double lo = 2 * d, hi = L - 2 * d, zlo = 2 * d, zhi = top - 2 * d;
  const int g = 40;
  std::size_t in = 0, total = 0;
  for (int a = 0; a < g; ++a)
    for (int b = 0; b < g; ++b)
      for (int c = 0; c < g; ++c) {
        const double p[3] = {lo + (a + 0.5) * (hi - lo) / g, lo + (b + 0.5) * (hi - lo) / g, zlo + (c + 0.5) * (zhi - zlo) / g};
        ++total;
        for (std::size_t i = 0; i < n; ++i) {
          const double dx = p[0] - x[i * 3], dy = p[1] - x[i * 3 + 1], dz = p[2] - x[i * 3 + 2];
          if (dx * dx + dy * dy + dz * dz < r[i] * r[i]) {
            ++in;
            break;
          }
        }
      }
  const double phi = double(in) / double(total);
  std::printf("settling bed: released %.4g J, kinetic left %.3g J (%.2e of it), packing %.4f in z [%.4f, %.4f] m, "
              "%zu outside, %.1f s\n",
              released, ke, ke / released, phi, zlo, zhi, outside, wall_s);
  EXPECT_GT(released, 0);
  EXPECT_LT(ke, 1e-6 * released);
  EXPECT_EQ(outside, 0u);
  EXPECT_GT(zhi - zlo, 4 * d) << "the bed is too shallow to measure";
  EXPECT_GE(phi, 0.55);
  EXPECT_LE(phi, 0.64);
}

}  // namespace

TEST(DemVerification, InertiaTensorOfKnownClumps) {
  const double m = 2.0, r = 0.5;
  // Two touching spheres along x: I_xx = 2 (2/5) m r², I_yy = I_zz = 2 (2/5) m r² + 2 m r².
  cf::RigidBody two = cf::rigid_body({{0, 0, 0}, {2 * r, 0, 0}}, {m, m}, {r, r});
  EXPECT_DOUBLE_EQ(two.mass, 2 * m);
  EXPECT_NEAR(two.centre[0], r, 1e-15);
  EXPECT_NEAR(two.principal[0], 0.8 * m * r * r, 1e-14);
  EXPECT_NEAR(two.principal[1], 2.8 * m * r * r, 1e-14);
  EXPECT_NEAR(two.principal[2], 2.8 * m * r * r, 1e-14);
  EXPECT_NEAR(std::abs(two.axes[0][0]), 1, 1e-14);  // the long axis is the axis of least inertia
  // An L of three equal spheres at 0, 2r x̂, 2r ŷ: centre (2r/3, 2r/3, 0),
  // I_xx = I_yy = (24/9 + 6/5) m r², I_zz = (48/9 + 6/5) m r², I_xy = (12/9) m r²,
  // principal moments I_xx ∓ I_xy and I_zz.
  cf::RigidBody ell = cf::rigid_body({{0, 0, 0}, {2 * r, 0, 0}, {0, 2 * r, 0}}, {m, m, m}, {r, r, r});
  const double mr2 = m * r * r, ixx = (24.0 / 9 + 1.2) * mr2, izz = (48.0 / 9 + 1.2) * mr2, ixy = 12.0 / 9 * mr2;
  EXPECT_NEAR(ell.tensor[0][0], ixx, 1e-14);
  EXPECT_NEAR(ell.tensor[1][1], ixx, 1e-14);
  EXPECT_NEAR(ell.tensor[2][2], izz, 1e-14);
  EXPECT_NEAR(ell.tensor[0][1], ixy, 1e-14);
  EXPECT_NEAR(ell.principal[0], ixx - ixy, 1e-13);
  EXPECT_NEAR(ell.principal[1], ixx + ixy, 1e-13);
  EXPECT_NEAR(ell.principal[2], izz, 1e-13);
}

// Angular momentum about the centre of mass and kinetic energy of the particles, from the store.
struct Rotor {
  double L[3] = {0, 0, 0};
  double energy = 0;
  double d01 = 0, d02 = 0;  // member distances: rigidity
};

Rotor rotor_state(const DemRun& run) {
  Rotor s;
  const std::size_t n = run.store.size();
  const double* x = run.store.f64("position");
  const double* v = run.store.f64("velocity");
  const double* w = run.store.f64("angular_velocity");
  const double* m = run.store.f64("mass");
  const double* r = run.store.f64("radius");
  double X[3] = {0, 0, 0}, M = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) X[a] += m[i] * x[i * 3 + a], M += a == 0 ? m[i] : 0;
  for (double& c : X) c /= M;
  for (std::size_t i = 0; i < n; ++i) {
    const double d[3] = {x[i * 3] - X[0], x[i * 3 + 1] - X[1], x[i * 3 + 2] - X[2]};
    const double* vi = v + i * 3;
    const double I = 0.4 * m[i] * r[i] * r[i];
    s.L[0] += m[i] * (d[1] * vi[2] - d[2] * vi[1]) + I * w[i * 3];
    s.L[1] += m[i] * (d[2] * vi[0] - d[0] * vi[2]) + I * w[i * 3 + 1];
    s.L[2] += m[i] * (d[0] * vi[1] - d[1] * vi[0]) + I * w[i * 3 + 2];
    for (int a = 0; a < 3; ++a) s.energy += 0.5 * m[i] * vi[a] * vi[a] + 0.5 * I * w[i * 3 + a] * w[i * 3 + a];
  }
  auto dist = [&](std::int64_t a, std::int64_t b) {
    const double* xa = run.f("position", a, 3);
    const double* xb = run.f("position", b, 3);
    return std::sqrt((xa[0] - xb[0]) * (xa[0] - xb[0]) + (xa[1] - xb[1]) * (xa[1] - xb[1]) + (xa[2] - xb[2]) * (xa[2] - xb[2]));
  };
  s.d01 = dist(0, 1), s.d02 = dist(0, 2);
  return s;
}

TEST(DemVerification, TorqueFreeClumpKeepsAngularMomentumAndEnergyOver10000Steps) {
  // Three unequal spheres in an L: three distinct principal moments, spun about no principal axis.
  const std::string yaml =
      "name: rotor\nmethod: dem\ndimension: 3\ndomain: {min: [-1, -1, -1], max: [1, 1, 1]}\n"
      "dem:\n  clumps: {law: clump, members: [[0, 1, 2]]}\n"
      "materials: {grains: {density: 2088, law: linear, normal_stiffness: 2000, shear_stiffness: 571, friction: 0.2}}\n"
      "regions:\n"
      "  - {material: grains, radius: 1.5 mm, points: [[0, 0, 0]], angular_velocity: [300, 200, 100], velocity: [0.1, 0, 0]}\n"
      "  - {material: grains, radius: 1.0 mm, points: [[0.0025, 0, 0]], angular_velocity: [300, 200, 100], velocity: [0.1, 0, 0]}\n"
      "  - {material: grains, radius: 1.2 mm, points: [[0, 0.0027, 0.0004]], angular_velocity: [300, 200, 100], "
      "velocity: [0.1, 0, 0]}\n"
      "time: {end: 1, max_steps: 10000}\n";
  DemRun run(cf::parse_scene_text(yaml, "rotor.yaml"));
  const Rotor s0 = rotor_state(run);
  double worst_L = 0, worst_E = 0, worst_d = 0;
  const double L0 = std::sqrt(s0.L[0] * s0.L[0] + s0.L[1] * s0.L[1] + s0.L[2] * s0.L[2]);
  for (int k = 0; k < 10000; ++k) {
    run.step();
    if (k % 100 != 99) continue;
    const Rotor s = rotor_state(run);
    double dL = 0;
    for (int a = 0; a < 3; ++a) dL += (s.L[a] - s0.L[a]) * (s.L[a] - s0.L[a]);
    worst_L = std::max(worst_L, std::sqrt(dL) / L0);
    worst_E = std::max(worst_E, std::abs(s.energy / s0.energy - 1));
    worst_d = std::max({worst_d, std::abs(s.d01 / s0.d01 - 1), std::abs(s.d02 / s0.d02 - 1)});
  }
  const double turns = 300.0 * run.time() / (2 * M_PI);
  std::printf("torque-free clump: %lld steps (dt %.3g s, %.1f turns): |dL|/|L| %.2e, |dE|/E %.2e, distances %.2e\n",
              static_cast<long long>(run.method->clock().step), run.method->clock().dt, turns, worst_L, worst_E, worst_d);
  EXPECT_EQ(run.method->clock().step, 10000);
  EXPECT_GT(turns, 1);
  EXPECT_LT(worst_L, 1e-10);
  EXPECT_LT(worst_E, 1e-5);  // bounded, O(dt²): measured 1e-6
  EXPECT_LT(worst_d, 1e-12);
}

// A flat clump of 2 x 2 spheres on an incline (gravity tilted), friction f with the floor.
double block_accel(double tan_alpha, double friction, double* speed) {
  const double a = std::atan(tan_alpha), g = 9.81, z = kR + 1e-7, s = 2 * kR;
  const std::string law = fmt::format(
      "law: linear, normal_stiffness: {}, shear_stiffness: {}, friction: {}, normal_damping: 0.7, shear_damping: 0.3", kK,
      2.0 / 7.0 * kK, friction);
  const std::string yaml = fmt::format(
      "name: block\nmethod: dem\ndimension: 3\ndomain: {{min: [-0.5, -0.02, -0.01], max: [0.5, 0.02, 0.02]}}\n"
      "gravity: [{}, 0, {}]\n"
      "dem:\n  clumps: {{law: clump, members: [[0, 1, 2, 3]]}}\n"
      "  walls:\n    floor: {{plane: {{point: [0, 0, 0], normal: [0, 0, 1]}}, {}}}\n"
      "materials: {{grains: {{density: {}, {}}}}}\n"
      "regions:\n  - {{material: grains, radius: {}, points: [[0, 0, {}], [{}, 0, {}], [0, {}, {}], [{}, {}, {}]]}}\n"
      "time: {{end: 0.06}}\n",
      g * std::sin(a), -g * std::cos(a), law, kRho, law, kR, z, s, z, s, z, s, s, z);
  DemRun run(cf::parse_scene_text(yaml, "block.yaml"));
  double v1 = 0, t1 = 0;
  while (!run.done()) {
    run.step();
    if (t1 == 0 && run.time() >= 0.03) t1 = run.time(), v1 = run.f("velocity", 0, 3)[0];
  }
  *speed = run.f("velocity", 0, 3)[0];
  return (*speed - v1) / (run.time() - t1);
}

TEST(DemVerification, ClumpBlockOnAnInclineSlipsAtTanAlphaEqualToFriction) {
  const double f = 0.3, g = 9.81;
  double speed = 0;
  const double t_stick = 0.8 * f, a_stick = std::atan(t_stick);
  const double acc_stick = block_accel(t_stick, f, &speed);
  std::printf("block: tan a = %.3f: accel %.3g, speed %.3g m/s\n", t_stick, acc_stick, speed);
  // Sticking: after the landing the block creeps only elastically, far below free sliding.
  EXPECT_LT(std::abs(speed), 1e-3 * g * std::sin(a_stick) * 0.06);
  for (double ratio : {1.2, 2.0}) {
    const double t = ratio * f, a = std::atan(t);
    const double acc = block_accel(t, f, &speed);
    const double sliding = g * (std::sin(a) - f * std::cos(a));
    std::printf("block: tan a = %.3f: accel %.5f (sliding %.5f)\n", t, acc, sliding);
    EXPECT_NEAR(acc / sliding, 1, 0.01) << "tan a = " << t;
  }
}
