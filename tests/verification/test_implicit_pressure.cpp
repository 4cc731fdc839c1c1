// The SPH verification scenes with the implicit pressure solver (sph.pressure: implicit,
// docs/scenes.md), each against its reference with tolerances of its own, and the steps it saves
// against WCSPH's acoustic step. The solver keeps Tait's equation of state (linearised in the
// step), so the still column's Tait-based density bound applies to it as well. Bounds are about
// 1.3x the measured values (docs/verification.md has the WCSPH ones).
#include <gtest/gtest.h>

#include "support/support.hpp"

namespace cf::test {
namespace {

nlohmann::json run_implicit(const std::string& scene, const std::string& name, const std::string& extra = "") {
  const std::string out = scratch_dir("implicit_pressure_" + name);
  Result r = run_cfsim("run " + source_path("configs/verification/" + scene) + " -o " + out +
                       " -q --threads 1 --set output.vtk=false --set sph.pressure=implicit " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json s = read_json(out + "/summary.json");
  EXPECT_EQ(s["status"], "completed");
  EXPECT_EQ(s["implicit_pressure"]["unconverged_steps"], 0);
  EXPECT_FALSE(s["dt_limiter_steps"].contains("acoustic")) << "no acoustic limit under implicit pressure";
  return s;
}

// Still water, 25 x 25 particles, 2 s: pressure RMS error 0.96 % of rho0 g H (WCSPH 0.93 %),
// density within 0.1 % of the hydrostatic Tait density, surface drift 0.003 spacings, in 171 steps
// (WCSPH 5 670), set by the artificial viscosity's explicit bound H / (alpha c0).
TEST(ImplicitPressure, StillWater2D) {
  auto s = run_implicit("still_water.yaml", "still_water_2d");
  const auto& m = s["metrics"];
  EXPECT_LT(m["pressure_error"].get<double>(), 0.0125);
  EXPECT_LT(m["max_density_error"].get<double>(), 0.01);
  EXPECT_LT(m["max_surface_drift_spacings"].get<double>(), 0.01);
  EXPECT_LT(s["steps"].get<int>(), 230);
  EXPECT_GT(s["dt_limiter_steps"]["artificial_viscosity"].get<int>(), 0);
}

// In 3D, 8 x 8 x 12 particles, 1 s: pressure 1.3 % (as WCSPH), density 0.03 %, drift 0.0065
// spacings, 53 steps (WCSPH 1 765).
TEST(ImplicitPressure, StillWater3D) {
  auto s = run_implicit("still_water_3d.yaml", "still_water_3d");
  const auto& m = s["metrics"];
  EXPECT_EQ(s["dimension"], 3);
  EXPECT_LT(m["pressure_error"].get<double>(), 0.018);
  EXPECT_LT(m["max_density_error"].get<double>(), 0.01);
  EXPECT_LT(m["max_surface_drift_spacings"].get<double>(), 0.02);
  EXPECT_LT(s["steps"].get<int>(), 70);
}

// The viscous channels: their step is the explicit viscous one under both solvers, and with no
// pressure gradient along a periodic channel the profiles are WCSPH's (Poiseuille 1.42 %, the
// Bingham laws 8.3-8.7 % against their own steady flow, the Murata slip channel 2.5 %).
TEST(ImplicitPressure, ViscousChannels) {
  auto p = run_implicit("poiseuille.yaml", "poiseuille");
  for (const char* t : {"0.0225", "0.045", "0.1125", "0.225", "1"})
    EXPECT_LT(p["metrics"][std::string("profile_error_t") + t].get<double>(), 0.02) << "t = " << t;
  for (const char* law : {"bingham", "regularized_bingham", "bi_viscosity"}) {
    auto b = run_implicit(std::string("bingham_poiseuille_") + law + ".yaml", std::string("bingham_") + law);
    EXPECT_LT(b["metrics"]["profile_error_vs_law"].get<double>(), 0.11) << law;
    EXPECT_LT(b["metrics"]["profile_error"].get<double>(), 0.12) << law;
  }
  auto slip = run_implicit("slip_channel.yaml", "slip_channel");
  EXPECT_LT(error_named(slip, "profile_vs_slip_poiseuille"), 0.033);
}

// The mu = 1000 Pa.s gravity current with implicit viscosity, to 10 s: front 14.6 % off Huppert's
// (WCSPH 13.6 %), exponent 4.1 % (WCSPH 2.6 %), in 1 768 steps (WCSPH 25 651), force-limited.
TEST(ImplicitPressure, GravityCurrentSpreadsAsHuppert) {
  auto s = run_implicit("gravity_current.yaml", "gravity_current");
  EXPECT_LT(error_named(s, "front_vs_huppert"), 0.19);
  EXPECT_LT(error_named(s, "front_exponent_vs_huppert"), 0.08);
  EXPECT_LT(s["steps"].get<int>(), 2300);
}

// The dam break at dx = 0.02: the surge front against Martin & Moyce at T = 1, 2, 3, +11.7, +11.5,
// +7.8 % (WCSPH +11.4, +11.0, +7.7 %), in 803 steps (WCSPH 9 266), mostly at the velocity limit.
TEST(ImplicitPressure, DamBreakFront) {
  auto s = run_implicit("dam_break.yaml", "dam_break", "--set output.vtk_interval=0");
  const auto& m = s["metrics"];
  for (int k = 1; k <= 3; ++k) EXPECT_LT(std::abs(m["front_error_T" + std::to_string(k)].get<double>()), 0.16) << "T = " << k;
  EXPECT_LT(s["steps"].get<int>(), 1050);
  EXPECT_GT(s["dt_limiter_steps"]["velocity"].get<int>(), s["steps"].get<int>() / 2);
}

// The quick L-flow of No.5 (vgm with Murata slip, implicit viscosity), with the gate of the scenes
// before it lost its adhesion (boundaries.gate.adhesion=true): the front stops at 116.8 mm (WCSPH
// 122.4) in 2 008 steps (WCSPH 20 373). With the shipped gate (adhesion: false) this solver goes
// unstable at 0.41 s (density error 0.2 beside the rising gate: its pressure solve does not know the
// clamp of the wall's tension; docs/scenes.md, "Implicit pressure"). The vgm L-flows of No.6 and
// No.7 are fragile under any solver (docs/lflow_results.md), so only No.5 is held here.
TEST(ImplicitPressure, QuickLFlowOfNo5StopsWhereWcsphDoes) {
  const std::string out = scratch_dir("implicit_pressure_lflow5");
  Result r = run_cfsim("run " + source_path("configs/lflow/series5_vgm_slip.yaml") + " --variant quick -o " + out +
                       " -q --threads 1 --set output.vtk=false --set sph.pressure=implicit --set boundaries.gate.adhesion=true");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_json(out + "/summary.json");
  EXPECT_TRUE(s["metrics"]["front_stopped"].get<bool>());
  EXPECT_NEAR(s["metrics"]["front_distance_mm"].get<double>(), 122.4, 12.0);
  EXPECT_LT(s["steps"].get<int>(), 2600);
}

}  // namespace
}  // namespace cf::test
