// DEM verification: the method and the `linear` contact against analytic results. Each
// case is a scene under configs/verification/ that cfsim runs; its probe puts the error against the
// analytic value (written in the scene, which derives it) into summary.json beside wall_s, and the
// test reads it from there:
//  (1) normal impact, sphere–sphere (dem_impact.yaml) and sphere–wall (dem_impact_wall.yaml):
//      restitution e = exp(−πζ/sqrt(1−ζ²)) and contact duration t_c = π / sqrt(k/m_eff − (c/2m_eff)²),
//      for several damping ratios, with errors that fall as the steps per contact grow (tolerance
//      C / steps per contact);
//  (2) a sphere on an incline (dem_incline.yaml) rolls without slipping (a = 5/7 g sin α) up to
//      tan α = 3.5 f and slips beyond (a = g (sin α − f cos α)); with rolling resistance
//      (dem_incline_rolling.yaml) it holds still up to tan α = μ_r and rolls beyond at
//      a = 5/7 g (sin α − μ_r cos α); a clump block
//      (dem_incline_block.yaml) sticks below tan α = f and slides above it;
//  (3) a parallel bond in tension (dem_bond.yaml), shear (dem_bond_shear.yaml), twist
//      (dem_bond_twist.yaml) and bending (dem_bond_bending.yaml; discs: dem_bond_bending_2d.yaml)
//      breaks at its strength, taking the energy of its spring loaded to the breaking point.
//  (4) the inertia tensor of known clumps (in-process: a function, no scene); a torque-free clump
//      (dem_clump_rotor.yaml) keeps its angular momentum and energy over 10⁴ steps;
//  (2, 4) for clumps of discs (2D): the block on an incline (dem_incline_block_2d.yaml), the
//      torque-free rotor (dem_clump_rotor_2d.yaml), and a dumbbell hit off its centre whose speed
//      and spin follow from its mass and I_z (dem_clump_impact_2d.yaml);
//  (6) a settling bed of 2000 spheres (dem_settle_bed.yaml) comes to rest inside its box at a random
//      packing fraction;
// The scenes run with one thread; the tests vary them with --set, and compute the analytic values
// they pass to the probes for the linear law the scenes use.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include <fmt/format.h>

#include "methods/dem/dem.hpp"
#include "support/support.hpp"

namespace cf::test {
namespace {

nlohmann::json run_scene(const std::string& scene, const std::string& out_name, const std::string& sets = "") {
  const std::string out = scratch_dir("dem_verification_" + out_name);
  Result r = run_cfsim("run " + source_path("configs/verification/" + scene) + " -o " + out + " -q --threads 1 " + sets);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json s = read_json(out + "/summary.json");
  EXPECT_EQ(s["status"], "completed");
  EXPECT_GT(s["wall_s"].get<double>(), 0);
  return s;
}

// The value of summary.json's error `name`: NaN, and a failure, when it is missing or null.
double error(const nlohmann::json& s, const std::string& name) {
  for (const auto& e : s["errors"]) {
    if (e["name"] != name) continue;
    EXPECT_TRUE(e.contains("norm") && e.contains("reference")) << e.dump();
    if (e["value"].is_number()) return e["value"].get<double>();
    ADD_FAILURE() << name << " is null: " << e["norm"];
    return NAN;
  }
  ADD_FAILURE() << "no error '" << name << "' in " << s["errors"].dump();
  return NAN;
}

std::string set(const std::string& key, double value) { return fmt::format(" --set {}={:.17g}", key, value); }

const double kR = 1.5e-3, kRho = 2088, kK = 2000, kV0 = 0.05, kG = 9.81;
const double kMass = kRho * 4.0 / 3.0 * M_PI * kR * kR * kR;

struct Impact {
  double e = 0, e_exact = 0, e_err = 0, tc_err = 0, wall_s = 0;
};

// The impact scene at damping ratio ζ and `steps_per_contact`, its second sphere (or the falling
// one) moved by `phase` of the distance closed in one step beyond the 0.02 mm gap, so that the
// contact starts at that point of a step (it changes the error's sign).
Impact impact(double zeta, double steps_per_contact, bool wall, double phase) {
  const double meff = wall ? kMass : kMass / 2;
  const double wn = std::sqrt(kK / meff);
  const double tc = M_PI / (wn * std::sqrt(1 - zeta * zeta));
  Impact r;
  r.e_exact = std::exp(-M_PI * zeta / std::sqrt(1 - zeta * zeta));
  const double dt = tc / steps_per_contact;
  const double gap = 2e-5 + phase * (wall ? 1 : 2) * kV0 * dt;
  std::string sets = set("time.dt_max", dt) + set("probes.0.reference_restitution", r.e_exact) + set("probes.0.reference_duration", tc) +
                     set("dem.contacts.0.normal_damping", zeta);
  sets += wall ? set("dem.contacts.1.normal_damping", zeta) + set("regions.0.points.0.2", kR + gap) : set("regions.1.points.0.0", 2 * kR + gap);
  const auto s = run_scene(wall ? "dem_impact_wall.yaml" : "dem_impact.yaml", wall ? "impact_wall" : "impact", sets);
  r.e = s["metrics"]["impact_restitution"].get<double>();
  r.e_err = error(s, "impact_restitution");
  r.tc_err = error(s, "impact_duration");
  r.wall_s = s["wall_s"].get<double>();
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
        e_err = std::max(e_err, r.e_err), tc_err = std::max(tc_err, r.tc_err);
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

// An incline scene at tan α (gravity tilted in the x–z plane), its probe's references set.
nlohmann::json incline(const std::string& scene, const std::string& out, double tan_alpha, double reference, const std::string& more = "") {
  const double a = std::atan(tan_alpha);
  return run_scene(scene, out, set("gravity.0", kG * std::sin(a)) + set("gravity.2", -kG * std::cos(a)) + set("probes.0.reference", reference) + more);
}

TEST(DemVerification, SphereRollsWithoutSlippingUpToTanAlphaOf3Point5TimesFriction) {
  const double f = 0.2;
  for (double ratio : {0.5, 0.9}) {  // tan α / (3.5 f)
    const double t = ratio * 3.5 * f, a = std::atan(t);
    const double rolling = 5.0 / 7.0 * kG * std::sin(a);
    // Rolling: the spin follows the speed, ω = v / r.
    const auto s = incline("dem_incline.yaml", "roll", t, rolling, set("probes.0.reference_spin", rolling / kR));
    const auto& m = s["metrics"];
    std::printf("roll: tan a = %.3f: accel %.5f (rolling %.5f), spin accel %.2f, slip %.2e of the speed, %.3f s\n", t,
                m["sphere_acceleration_m_per_s2"].get<double>(), rolling, m["sphere_spin_acceleration_rad_per_s2"].get<double>(),
                m["sphere_slip_fraction"].get<double>(), s["wall_s"].get<double>());
    EXPECT_LT(error(s, "sphere_acceleration"), 0.01) << "tan a = " << t;
    EXPECT_LT(error(s, "sphere_spin_acceleration"), 0.01) << "tan a = " << t;
    EXPECT_LT(m["sphere_slip_fraction"].get<double>(), 1e-3) << "tan a = " << t;
  }
  for (double ratio : {1.2, 2.0}) {
    const double t = ratio * 3.5 * f, a = std::atan(t);
    const double sliding = kG * (std::sin(a) - f * std::cos(a));
    const double spin = 2.5 * f * kG * std::cos(a) / kR;  // torque f N r over I = 0.4 m r²
    const auto s = incline("dem_incline.yaml", "slip", t, sliding, set("probes.0.reference_spin", spin));
    const auto& m = s["metrics"];
    std::printf("slip: tan a = %.3f: accel %.5f (sliding %.5f), spin accel %.2f (%.2f), slip %.3f of the speed, %.3f s\n", t,
                m["sphere_acceleration_m_per_s2"].get<double>(), sliding, m["sphere_spin_acceleration_rad_per_s2"].get<double>(), spin,
                m["sphere_slip_fraction"].get<double>(), s["wall_s"].get<double>());
    EXPECT_LT(error(s, "sphere_acceleration"), 0.01) << "tan a = " << t;
    EXPECT_LT(error(s, "sphere_spin_acceleration"), 0.01) << "tan a = " << t;
    EXPECT_GT(m["sphere_slip_fraction"].get<double>(), 0.05) << "tan a = " << t;
  }
}

// Rolling resistance (linear_rolling, μ_r = 0.05, f = 0.2): the sphere holds still up to tan α = μ_r
// and rolls beyond it at a = 5/7 g (sin α − μ_r cos α), its spin following its speed.
TEST(DemVerification, RollingResistanceHoldsASphereUpToTanAlphaOfMuRAndSlowsItsRollBeyond) {
  const double mu_r = 0.05;
  for (double ratio : {0.5, 0.9, 1.5, 2.0, 4.0}) {  // tan α / μ_r
    const double t = ratio * mu_r, a = std::atan(t);
    const double rolling = ratio <= 1 ? 0.0 : 5.0 / 7.0 * kG * (std::sin(a) - mu_r * std::cos(a));
    const auto s = incline("dem_incline_rolling.yaml", "rolling_resistance", t, rolling, set("probes.0.reference_spin", rolling / kR));
    const auto& m = s["metrics"];
    std::printf("rolling resistance: tan a = %.4f: accel %.6f (analytic %.6f), spin accel %.3f, %.3f s\n", t,
                m["sphere_acceleration_m_per_s2"].get<double>(), rolling, m["sphere_spin_acceleration_rad_per_s2"].get<double>(),
                s["wall_s"].get<double>());
    if (rolling == 0) {
      // Held: |a| / g, and the spin's rate in rad/s² (measured 2.7e-6 and 0.011 at tan α = 0.5 μ_r,
      // against 116 rad/s² rolling at 1.5 μ_r), from the elastic rolling spring's ringing alone.
      EXPECT_LT(error(s, "sphere_acceleration"), 1e-5) << "tan a = " << t;
      EXPECT_LT(error(s, "sphere_spin_acceleration"), 0.1) << "tan a = " << t;
    } else {
      // Measured 1.7e-4 to 5e-4.
      EXPECT_LT(error(s, "sphere_acceleration"), 2e-3) << "tan a = " << t;
      EXPECT_LT(error(s, "sphere_spin_acceleration"), 2e-3) << "tan a = " << t;
      EXPECT_LT(m["sphere_slip_fraction"].get<double>(), 1e-3) << "tan a = " << t;
    }
  }
}

TEST(DemVerification, ClumpBlockOnAnInclineSlipsAtTanAlphaEqualToFriction) {
  const double f = 0.3;
  const double t_stick = 0.8 * f, a_stick = std::atan(t_stick);
  const auto s = incline("dem_incline_block.yaml", "block_stick", t_stick, 0);
  const double speed = s["metrics"]["block_speed_m_per_s"].get<double>();
  std::printf("block: tan a = %.3f: |a|/g %.3g, speed %.3g m/s, %.3f s\n", t_stick, error(s, "block_acceleration"), speed, s["wall_s"].get<double>());
  // Sticking: after the landing the block creeps only elastically, far below free sliding.
  EXPECT_LT(speed, 1e-3 * kG * std::sin(a_stick) * 0.06);
  EXPECT_LT(error(s, "block_acceleration"), 1e-3 * std::sin(a_stick));
  for (double ratio : {1.2, 2.0}) {
    const double t = ratio * f, a = std::atan(t);
    const double sliding = kG * (std::sin(a) - f * std::cos(a));
    const auto r = incline("dem_incline_block.yaml", "block_slide", t, sliding);
    std::printf("block: tan a = %.3f: accel %.5f (sliding %.5f), %.3f s\n", t, r["metrics"]["block_acceleration_m_per_s2"].get<double>(), sliding,
                r["wall_s"].get<double>());
    EXPECT_LT(error(r, "block_acceleration"), 0.01) << "tan a = " << t;
  }
}

TEST(DemVerification, TorqueFreeClumpKeepsAngularMomentumAndEnergyOver10000Steps) {
  const auto s = run_scene("dem_clump_rotor.yaml", "rotor");
  const double turns = 300.0 * s["simulated_time_s"].get<double>() / (2 * M_PI);
  const double dL = error(s, "clump_angular_momentum_drift"), dE = error(s, "clump_energy_drift"), dJ = error(s, "clump_rigidity");
  std::printf("torque-free clump: %lld steps (dt %.3g s, %.1f turns): |dL|/|L| %.2e, |dE|/E %.2e, |dJ|/J %.2e, %.3f s\n",
              s["steps"].get<long long>(), s["dt_max_s"].get<double>(), turns, dL, dE, dJ, s["wall_s"].get<double>());
  EXPECT_EQ(s["steps"], 10000);
  EXPECT_GT(turns, 1);
  EXPECT_LT(dL, 1e-10);
  EXPECT_LT(dE, 1e-5);  // bounded, O(dt²): measured 1e-6
  EXPECT_LT(dJ, 1e-12);
}

// The same three checks for a clump of discs (2D): it turns about z alone, with I_z = Σ m r²/2 + m d².
TEST(DemVerification, DiscClumpOnAnInclineSticksBelowTanAlphaEqualToFrictionAndSlidesAbove) {
  const double f = 0.3;
  auto tilted = [&](const std::string& out, double tan_alpha, double reference) {
    const double a = std::atan(tan_alpha);
    return run_scene("dem_incline_block_2d.yaml", out,
                     set("gravity.0", kG * std::sin(a)) + set("gravity.1", -kG * std::cos(a)) + set("probes.0.reference", reference));
  };
  const double t_stick = 0.8 * f;
  const auto s = tilted("disc_block_stick", t_stick, 0);
  std::printf("disc block: tan a = %.3f: |a|/g %.3g, %.3f s\n", t_stick, error(s, "block_acceleration"), s["wall_s"].get<double>());
  EXPECT_LT(error(s, "block_acceleration"), 1e-3 * std::sin(std::atan(t_stick)));
  for (double ratio : {1.2, 2.0}) {
    const double t = ratio * f, a = std::atan(t);
    const double sliding = kG * (std::sin(a) - f * std::cos(a));
    const auto r = tilted("disc_block_slide", t, sliding);
    std::printf("disc block: tan a = %.3f: accel %.5f (sliding %.5f), %.3f s\n", t, r["metrics"]["block_acceleration_m_per_s2"].get<double>(),
                sliding, r["wall_s"].get<double>());
    EXPECT_LT(error(r, "block_acceleration"), 0.01) << "tan a = " << t;
  }
}

TEST(DemVerification, TorqueFreeDiscClumpKeepsAngularMomentumAndEnergyOver10000Steps) {
  const auto s = run_scene("dem_clump_rotor_2d.yaml", "rotor_2d");
  const double dL = error(s, "clump_angular_momentum_drift"), dE = error(s, "clump_energy_drift"), dJ = error(s, "clump_rigidity");
  std::printf("torque-free disc clump: %lld steps: |dL|/|L| %.2e, |dE|/E %.2e, |dJ|/J %.2e, %.3f s\n", s["steps"].get<long long>(), dL, dE,
              dJ, s["wall_s"].get<double>());
  EXPECT_EQ(s["steps"], 10000);
  // A rotation about z is exact: only rounding is left (measured 1.5e-14, 7e-16, 3.9e-14).
  EXPECT_LT(dL, 1e-12);
  EXPECT_LT(dE, 1e-12);
  EXPECT_LT(dJ, 1e-12);
}

// A disc hitting a resting dumbbell of two discs off its centre (dem_clump_impact_2d.yaml): the
// clump leaves with V = 6/11 u and ω = 4/11 u/r, which hold only with I_z = 3 m r². The error comes
// from the step and from the clump turning while the contact lasts; it must fall with the step
// (measured 7.2e-5 and 5.9e-5 at the scene's 1e-5 s, 4.7e-6 and 8.1e-6 at 2.5e-6 s).
TEST(DemVerification, DiscClumpHitOffCentreTakesTheSpeedAndSpinOfItsInertia) {
  double prev_v = 1, prev_w = 1;
  for (double dt : {1e-5, 2.5e-6}) {
    const auto s = run_scene("dem_clump_impact_2d.yaml", "clump_impact_2d", set("time.dt_max", dt));
    const double ev = error(s, "clump_acceleration"), ew = error(s, "clump_spin_acceleration");
    std::printf("disc clump hit off centre, dt %.1e s: speed error %.2e, spin error %.2e, %.3f s\n", dt, ev, ew, s["wall_s"].get<double>());
    EXPECT_LT(ev, 2e-4);
    EXPECT_LT(ew, 2e-4);
    EXPECT_LT(ev, 0.5 * prev_v);
    EXPECT_LT(ew, 0.5 * prev_w);
    prev_v = ev, prev_w = ew;
  }
}

TEST(DemVerification, SettlingBedComesToRestInsideItsBoxAtARandomPacking) {
  const auto s = run_scene("dem_settle_bed.yaml", "settle_bed");
  const auto& m = s["metrics"];
  ASSERT_EQ(s["particles"]["total"], 2000);
  std::printf("settling bed: released %.4g J, kinetic left %.3g J (%.2e of it), packing %.4f over %.4f m of height, %g outside, %.1f s\n",
              m["bed_released_energy_J"].get<double>(), m["bed_kinetic_energy_J"].get<double>(), error(s, "bed_kinetic_energy"),
              m["bed_packing_fraction"].get<double>(), m["bed_sampled_height_m"].get<double>(), m["bed_outside"].get<double>(),
              s["wall_s"].get<double>());
  EXPECT_GT(m["bed_released_energy_J"].get<double>(), 0);
  // At rest: the kinetic energy left is a millionth of the potential energy the fall released.
  EXPECT_LT(error(s, "bed_kinetic_energy"), 1e-6);
  EXPECT_EQ(error(s, "bed_outside"), 0);
  EXPECT_GT(m["bed_sampled_height_m"].get<double>(), 4 * 3e-3) << "the bed is too shallow to measure";
  // Inside [0.55, 0.64].
  EXPECT_EQ(error(s, "bed_packing"), 0) << m["bed_packing_fraction"];
}

// A parallel bond pulled apart (dem_bond.yaml) breaks at δ_b = σ_c / k_n, where it has taken
// k_n A δ_b² / 2 of the relative motion's energy: the pair separates at sqrt(u0² − k_n A δ_b² / m_eff).
// The bond breaks within a step of δ_b, so the error is first order: C / (steps to the break), C
// from the measured 0.26 plus a margin, and it must fall as the step shrinks.
TEST(DemVerification, BondInTensionBreaksAtItsStrength) {
  const double t_break = 2.7536853181077523e-05;  // asin(δ_b ω / u0) / ω, ω = sqrt(k_n A / m_eff)
  double prev = 1;
  for (double n : {100.0, 200.0, 400.0}) {
    const auto s = run_scene("dem_bond.yaml", "bond", set("time.dt_max", t_break / n));
    const double err = error(s, "bond_speed_ratio");
    std::printf("bond: %.0f steps to the break: speed ratio %.6f (0.728869), error %.2e, %.3f s\n", n,
                s["metrics"]["bond_speed_ratio"].get<double>(), err, s["wall_s"].get<double>());
    EXPECT_LT(err, 0.35 / n) << n << " steps to the break";
    EXPECT_EQ(s["metrics"]["bonds_intact"].get<double>(), 0) << "the one bond broke";
    if (n > 100) {
      EXPECT_LT(err, 0.7 * prev) << "the error must fall as the step shrinks";
    }
    prev = err;
  }
}

// A soft bond pulled open far beyond the neighbour list (dem_bond_far.yaml: it breaks at 10 mm of
// opening, fifty times the skin) is held by its law alone: before the break the pair's opening is
// the spring's, (u0 / ω) sin(ω t), with the bond intact; after it the pair separates at 0.5 u0, as
// the energy the bond took says. A bond dropped when the pair left the list would have let it go at
// about u0 (ratio 1) once the opening passed the skin.
TEST(DemVerification, BondPulledFarBeyondTheListHoldsUntilItsStrength) {
  const double omega = 866.0254037844386, u0 = 10, t_break = 1.2091995761561451e-3;
  const auto before = run_scene("dem_bond_far.yaml", "bond_far_before", set("time.end", 0.8 * t_break));
  EXPECT_EQ(before["metrics"]["bonds_intact"].get<double>(), 1) << "the bond still holds at 0.8 t_b";
  const double opening = u0 / omega * std::sin(omega * 0.8 * t_break);  // 8.58 mm
  EXPECT_NEAR(before["metrics"]["bond_final_gap_m"].get<double>(), opening, 0.01 * opening);
  EXPECT_GT(before["metrics"]["bond_final_gap_m"].get<double>(), 40 * 0.2e-3) << "far beyond the 0.2 mm skin";
  // After the break: first order in the step, C / (steps to the break) with C from the measured
  // 0.453 plus a margin (larger than dem_bond.yaml's: the ratio is steeper in the opening at the
  // break here), falling as the step shrinks.
  double prev = 1;
  for (double n : {200.0, 400.0}) {
    const auto s = run_scene("dem_bond_far.yaml", "bond_far", set("time.dt_max", t_break / n));
    const double err = error(s, "bond_speed_ratio");
    std::printf("bond far: %.0f steps to the break: speed ratio %.6f (0.5)\n", n, s["metrics"]["bond_speed_ratio"].get<double>());
    EXPECT_LT(err, 0.55 / n) << n << " steps to the break";
    EXPECT_LT(err, 0.7 * prev) << "the error must fall as the step shrinks";
    EXPECT_EQ(s["metrics"]["bonds_intact"].get<double>(), 0) << "the bond broke";
    prev = err;
  }
}

// The same bond sheared (dem_bond_shear.yaml), twisted (dem_bond_twist.yaml) and bent
// (dem_bond_bending.yaml; between discs, PFC2D's rectangular section, dem_bond_bending_2d.yaml): each breaks at its strength (τ_c on the shear force, τ_c on the twisting
// moment, σ_c on the bending moment), and the pair keeps the relative motion the scene derives from
// the spring's energy at the break. The break lands within a step of its threshold: first order,
// tolerance C / (steps to the break) with C from the measured 0.10 (shear), 0.334 (twist), 0.326
// (bending) and 0.290 (bending, 2D) plus a margin; the error must fall as the step shrinks.
struct BondMode {
  const char* scene;
  double t_break;  // the scene's t_b
  double c;        // tolerance C of C / (steps to the break)
};
void expect_bond_breaks_at_its_strength(const BondMode& m) {
  double prev = 1;
  for (double n : {100.0, 200.0, 400.0}) {
    const auto s = run_scene(m.scene, std::string("bond_") + m.scene, set("time.dt_max", m.t_break / n));
    const double err = error(s, "bond_speed_ratio");
    std::printf("%s: %.0f steps to the break: ratio %.6f, error %.2e, %.3f s\n", m.scene, n,
                s["metrics"]["bond_speed_ratio"].get<double>(), err, s["wall_s"].get<double>());
    EXPECT_LT(err, m.c / n) << n << " steps to the break";
    EXPECT_EQ(s["metrics"]["bonds_intact"].get<double>(), 0) << "the one bond broke";
    if (n > 100) {
      EXPECT_LT(err, 0.7 * prev) << "the error must fall as the step shrinks";
    }
    prev = err;
  }
}

TEST(DemVerification, BondInShearBreaksAtItsStrength) {
  // t_b = asin(W d_b / u0) / W, W = sqrt(7 k_s A / m): the contact point's displacement also spins the spheres.
  expect_bond_breaks_at_its_strength({"dem_bond_shear.yaml", 1.710805216062592e-05, 0.15});
}

TEST(DemVerification, BondInTwistBreaksAtItsStrength) {
  // t_b = asin(W θ_b / w0) / W, W = sqrt(2 k_s J / I).
  expect_bond_breaks_at_its_strength({"dem_bond_twist.yaml", 2.847170942595292e-05, 0.4});
}

TEST(DemVerification, BondInBendingBreaksAtItsStrength) {
  // t_b = asin(W θ_b / w0) / W, W = sqrt(2 k_n I_b / I).
  expect_bond_breaks_at_its_strength({"dem_bond_bending.yaml", 3.9716719634036224e-05, 0.4});
}

TEST(DemVerification, DiscBondInBendingBreaksAtItsStrength) {
  // t_b = asin(W θ_b / w0) / W, W = sqrt(2 k_n I_b / I), I_b = 2 t r³ / 3, I = m r² / 2.
  expect_bond_breaks_at_its_strength({"dem_bond_bending_2d.yaml", 3.909024837329032e-05, 0.4});
}

}  // namespace
}  // namespace cf::test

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
  // The same pair as discs (2D): they turn about z alone, I_z = 2 (½ m r²) + 2 m r² = 3 m r².
  cf::RigidBody discs = cf::rigid_body({{0, 0, 0}, {2 * r, 0, 0}}, {m, m}, {r, r}, 2);
  EXPECT_NEAR(discs.centre[0], r, 1e-15);
  EXPECT_NEAR(discs.principal[2], 3 * m * r * r, 1e-14);
  EXPECT_EQ(discs.principal[0], 0);
  EXPECT_EQ(discs.axes[2][2], 1);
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
