// The SPH verification scenes at their coarse (CI) resolution, each against its reference.
// Tolerances are set from what the scheme must reach at that resolution (and does, with a margin
// of about 1.3x over the measured value, docs/verification.md): a coarser result, or one that
// stops converging, fails. The finer resolutions run in tests/slow and tools/verification_report.py.
#include <gtest/gtest.h>

#include "support/support.hpp"

namespace cf::test {
namespace {

nlohmann::json run_scene(const std::string& scene, const std::string& name, const std::string& extra = "") {
  const std::string out = scratch_dir("verification_" + name);
  Result r = run_cfsim("run " + source_path("configs/verification/" + scene) + " -o " + out + " -q --threads 1 " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json s = read_json(out + "/summary.json");
  EXPECT_EQ(s["status"], "completed");
  EXPECT_GT(s["wall_s"].get<double>(), 0);
  EXPECT_GT(s["particle_steps_per_second"].get<double>(), 0);
  EXPECT_FALSE(s["errors"].empty()) << "a verification scene reports its error with the norm named";
  for (const auto& e : s["errors"]) EXPECT_TRUE(e.contains("norm") && e.contains("value") && e.contains("reference"));
  return s;
}

// Still water, 2D, 25 x 25 particles, 2 s, fluid and wall particles starting hydrostatic: the
// pressure RMS error is 0.93 % of rho0 g H here, the density within 0.1 % of the hydrostatic Tait
// density (the bound is 1 %), the surface drift 0.003 spacings.
TEST(Verification, StillWater2D) {
  auto s = run_scene("still_water.yaml", "still_water_2d");
  const auto& m = s["metrics"];
  EXPECT_LT(m["max_density_error"].get<double>(), 0.01);
  EXPECT_LT(m["pressure_error"].get<double>(), 0.0125);
  EXPECT_LT(m["max_surface_drift_spacings"].get<double>(), 0.01);
}

// Left longer, the weakly compressible column builds up a steady pressure scatter (density noise of
// the continuity equation: docs/still_water_error.md). Over 4-6 s, 25 x 25 particles: 4.2 % of
// rho0 g H without density diffusion, 1.1 % with delta = 0.1 (hydrostatic part taken out, Fourtakas
// et al. 2019), the surface drifting 0.011 spacings in 6 s; bounds 1.3x those.
TEST(Verification, StillWater2DDensityDiffusionRemovesTheLateScatter) {
  const std::string late = "--set time.end=6 --set probes.0.settle=4 --set output.vtk=false";
  const double without = run_scene("still_water.yaml", "still_water_2d_late", late)["metrics"]["pressure_error"].get<double>();
  auto s = run_scene("still_water.yaml", "still_water_2d_late_diffusion", late + " --set sph.density_diffusion=0.1");
  const auto& m = s["metrics"];
  EXPECT_GT(without, 0.03) << "the scatter the term is for";
  EXPECT_LT(without, 0.055);
  EXPECT_LT(m["pressure_error"].get<double>(), 0.0146);
  EXPECT_LT(m["max_density_error"].get<double>(), 0.01);
  EXPECT_LT(m["max_surface_drift_spacings"].get<double>(), 0.015);
}

// The same in 3D, 8 x 8 x 12 particles, 1 s: pressure 1.3 %, density 0.05 %, drift 0.007 spacings.
TEST(Verification, StillWater3D) {
  auto s = run_scene("still_water_3d.yaml", "still_water_3d");
  const auto& m = s["metrics"];
  EXPECT_EQ(s["dimension"], 3);
  EXPECT_LT(m["max_density_error"].get<double>(), 0.01);
  EXPECT_LT(m["pressure_error"].get<double>(), 0.018);
  EXPECT_LT(m["max_surface_drift_spacings"].get<double>(), 0.02);
}

// Newtonian Poiseuille start-up, 10 particles across: with the mirrored no-slip wall the scheme is
// second order (1.4 % at 10 across, 0.36 % at 20); every listed time must be within 2 %.
TEST(Verification, PoiseuilleNewtonian) {
  auto s = run_scene("poiseuille.yaml", "poiseuille");
  const auto& m = s["metrics"];
  for (const char* t : {"0.0225", "0.045", "0.1125", "0.225", "1"})
    EXPECT_LT(m[std::string("profile_error_t") + t].get<double>(), 0.02) << "t = " << t;
  EXPECT_GT(m["profile_error_t1"].get<double>(), m["profile_error_t0.0225"].get<double>())
      << "the error should grow towards the steady state, where the profile is largest";
}

// Bingham plug flow, 10 particles across, each regularisation at a moderate parameter
// (mu_max = 11 eta_b): against the law's own steady solution the SPH error is discretisation
// alone (8.4-8.6 % here, 3 % at 20 across); against the ideal plug flow the regularisation adds
// its own part, which depends on the law.
class BinghamPoiseuille : public ::testing::TestWithParam<const char*> {};

TEST_P(BinghamPoiseuille, SteadyProfile) {
  const std::string law = GetParam();
  auto s = run_scene("bingham_poiseuille_" + law + ".yaml", "bingham_" + law);
  const auto& m = s["metrics"];
  EXPECT_LT(m["profile_error_vs_law"].get<double>(), 0.11);
  EXPECT_LT(m["profile_error"].get<double>(), 0.12);
  // The regularised laws flow faster than the ideal plug (finite plug viscosity).
  EXPECT_GT(m["profile_law_centre_velocity"].get<double>(), m["profile_plug_velocity"].get<double>());
}

INSTANTIATE_TEST_SUITE_P(Laws, BinghamPoiseuille, ::testing::Values("bingham", "regularized_bingham", "bi_viscosity"));

// Dam break (shared/bench/peers/sph/SCENE.md) at dx = 0.02: the surge front against Martin & Moyce
// at T = 1, 2, 3. SPH runs ahead of the experiment (finite gate opening, rough bed in the
// experiment): PySPH +14 %, DualSPHysics +7..13 % on this scene; here +11, +11, +8 %. Bound 20 %.
TEST(Verification, DamBreakFront) {
  auto s = run_scene("dam_break.yaml", "dam_break", "--set output.vtk_interval=0");
  const auto& m = s["metrics"];
  for (int k = 1; k <= 3; ++k) {
    const double err = m["front_error_T" + std::to_string(k)].get<double>();
    EXPECT_LT(std::abs(err), 0.20) << "T = " << k;
  }
}

}  // namespace
}  // namespace cf::test
