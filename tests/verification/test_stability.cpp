// The stiff and extreme SPH cases at coarse size (docs/stability.md has the table, made by
// tools/stability_report.py). Each case: the run reaches its end time without NaN or blow-up, the
// adaptive step stays above the floor stated with it, the density error stays within its bound,
// and the physical answer is right. Bounds are ~1.1-1.5x the measured value or a physical limit,
// stated beside each.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "verification/stability_cases.hpp"

namespace cf::test {
namespace {

using stability::acoustic_step;
using stability::check_plug_flow;
using stability::run_case;

const std::string kPapanastasiou = "configs/stability/plug_flow_papanastasiou.yaml";
const std::string kBiViscosity = "configs/stability/plug_flow_bi_viscosity.yaml";

// Papanastasiou beta = 1, 1e3 and 1e5 s (mu_max = 50 Pa.s to 4e6 Pa.s); the decades between run
// in tests/slow (StabilitySweeps).
class StiffPapanastasiou : public ::testing::TestWithParam<double> {};
TEST_P(StiffPapanastasiou, PlugFlowAtTheAcousticStep) {
  const double beta = GetParam();
  check_plug_flow(kPapanastasiou, "papanastasiou_" + std::to_string(static_cast<long>(beta)), "materials.paste.beta", beta,
                  beta >= 10);
}
INSTANTIATE_TEST_SUITE_P(Beta, StiffPapanastasiou, ::testing::Values(1.0, 1e3, 1e5));

// Bi-viscosity mu_y / eta_b = 10, 1e3 and 1e6 (mu_y up to 1e7 Pa.s).
class StiffBiViscosity : public ::testing::TestWithParam<double> {};
TEST_P(StiffBiViscosity, PlugFlowAtTheAcousticStep) {
  const double ratio = GetParam();
  check_plug_flow(kBiViscosity, "bi_viscosity_" + std::to_string(static_cast<long>(ratio)), "materials.paste.viscosity_ratio",
                  ratio, ratio >= 100);
}
INSTANTIATE_TEST_SUITE_P(Ratio, StiffBiViscosity, ::testing::Values(10.0, 1e3, 1e6));

// VGM pre-failure viscosity tau_f / gamma_dot_f = 1e3 and 1e6 Pa.s (1e4, 1e5 in tests/slow).
class StiffVgm : public ::testing::TestWithParam<double> {};
TEST_P(StiffVgm, PlugFlowAtTheAcousticStep) {
  stability::check_vgm_plug_flow(GetParam(), "vgm_" + std::to_string(static_cast<long>(GetParam())));
}
INSTANTIATE_TEST_SUITE_P(PreFailureViscosity, StiffVgm, ::testing::Values(1e3, 1e6));

// tau0 = 0: Papanastasiou, bi-viscosity and Bercovier-Engelman give mu_app = eta_b exactly, so each
// run ends bit for bit in the Newtonian run's state; that run is within 2 % of the parabola
// u = G (h^2 - y^2) / (2 eta) (1.3 % measured, 10 particles across).
TEST(Stability, ZeroYieldStressIsNewtonian) {
  auto newtonian = run_case("configs/stability/plug_flow_newtonian.yaml", "tau0_newtonian");
  const auto& m = newtonian.summary["metrics"];
  EXPECT_LT(m["profile_error"].get<double>(), 0.02);
  EXPECT_DOUBLE_EQ(m["profile_law_centre_velocity"].get<double>(), 0.2);
  const std::string zero = "--set materials.paste.yield_stress=0 --set probes.0.yield_stress=0";
  const std::string hash = newtonian.summary["state_hash"];
  EXPECT_EQ(run_case(kPapanastasiou, "tau0_papanastasiou", zero).summary["state_hash"], hash);
  EXPECT_EQ(run_case(kBiViscosity, "tau0_bi_viscosity", zero).summary["state_hash"], hash);
  EXPECT_EQ(run_case("configs/verification/bingham_poiseuille_bingham.yaml", "tau0_bingham",
                     zero + " --set sph.viscosity=implicit --set time.end=1.0")
                .summary["state_hash"],
            hash);
}

// A column of yield stress 2.5 rho g H (Papanastasiou, mu_max = eta_b + tau0 beta = 5e6 Pa.s)
// from the hydrostatic density. From t = 0.1 s to 2.1 s: the fastest particle's speed integrated
// over time (a bound on any particle's displacement) and the motion of the front and the top stay
// below 0.1 spacing (the bound) and below the creep a Newtonian fluid of mu_max has by the
// estimate rho g H^2 t / mu_max = 0.016 spacings (0.005 measured); and within 1.5x of the creep
// the same column actually shows as a Newtonian fluid of mu_max (1.24x measured: mu_app is a
// little below mu_max where the column shears). The density stays within 1.2 % (its hydrostatic
// g L / c0^2 is 0.83 %); the step stays acoustic (floor 0.95 of the CFL step at rest).
TEST(Stability, YieldStressColumnDoesNotCreep) {
  const std::string scene = "configs/stability/yield_column.yaml";
  auto bingham = run_case(scene, "column");
  auto newtonian = run_case(scene, "column_newtonian_mu_max",
                            "--set materials.paste.yield_stress=0 --set materials.paste.plastic_viscosity=5e6");
  const auto& m = bingham.summary["metrics"];
  const double estimate = 2000 * 9.81 * 0.2 * 0.2 * 2.0 / 5e6 / 0.02;
  const double bound = m["motion_displacement_bound_spacings"].get<double>();
  EXPECT_LT(bound, 0.1);
  EXPECT_LT(bound, estimate);
  EXPECT_LT(m["motion_max_x_change_spacings"].get<double>(), 0.1);
  EXPECT_LT(m["motion_max_y_change_spacings"].get<double>(), 0.1);
  const double creep = newtonian.summary["metrics"]["motion_displacement_bound_spacings"].get<double>();
  EXPECT_GT(creep, 0) << "the Newtonian column at mu_max creeps, however little";
  EXPECT_LT(bound, 1.5 * creep);
  EXPECT_LT(m["motion_max_density_deviation"].get<double>(), 0.012);
  EXPECT_GE(bingham.summary["dt_min_s"].get<double>(), 0.95 * acoustic_step(0.02, 15));
  EXPECT_EQ(bingham.summary["implicit_viscosity"]["unconverged_steps"], 0);
}

// The 0.25 m column at c0 = 16 m/s (Morris et al., delta = 1 %), 10x and 0.3x. Each keeps its
// acoustic step (floor 0.95 of it). The density deviation |rho/rho0 - 1| is the hydrostatic
// g L / c0^2 (L = 0.2375 m, the deepest particle): within 10 % of it at 1x and 0.3x, below 1.2x
// of it at 10x (9.1e-5 against 9.2e-5). Only 0.3x is warned about, naming the expected error.
double morris_estimate(double c0) { return 9.81 * 0.2375 / (c0 * c0); }

TEST(Stability, SoundSpeedAtTheMorrisChoiceIsNotWarnedAbout) {
  auto r = run_case("configs/stability/still_column.yaml", "c0_1x");
  const auto& m = r.summary["metrics"];
  EXPECT_TRUE(r.summary["warnings"].empty()) << r.summary["warnings"];
  EXPECT_NEAR(m["max_density_deviation"].get<double>(), morris_estimate(16), 0.1 * morris_estimate(16));
  EXPECT_LT(m["pressure_error"].get<double>(), 0.01);
  EXPECT_GE(r.summary["dt_min_s"].get<double>(), 0.95 * acoustic_step(0.025, 16));
}

TEST(Stability, SoundSpeedTenTimesTheDefault) {
  // 0.5 s: 8200 steps at the 10x smaller step.
  auto r = run_case("configs/stability/still_column.yaml", "c0_10x", "--set sph.sound_speed=160 --set time.end=0.5");
  const auto& m = r.summary["metrics"];
  EXPECT_TRUE(r.summary["warnings"].empty()) << r.summary["warnings"];
  EXPECT_LT(m["max_density_deviation"].get<double>(), 1.2 * morris_estimate(160));
  EXPECT_LT(m["pressure_error"].get<double>(), 0.01);
  EXPECT_LT(m["max_surface_drift_spacings"].get<double>(), 0.01);
  EXPECT_GE(r.summary["dt_min_s"].get<double>(), 0.95 * acoustic_step(0.025, 160));
}

TEST(Stability, SoundSpeedBelowTheCriterionIsWarnedAboutWithItsDensityError) {
  auto r = run_case("configs/stability/still_column.yaml", "c0_0.3x", "--set sph.sound_speed=4.8");
  const auto& s = r.summary;
  ASSERT_EQ(s["warnings"].size(), 1u) << s["warnings"];
  const std::string w = s["warnings"][0];
  EXPECT_NE(w.find("sph.sound_speed (--set): c0 = 4.8 m/s is below the Morris et al. criterion"), std::string::npos) << w;
  EXPECT_NE(w.find("needs c0 >= 15.3 m/s"), std::string::npos) << w;
  EXPECT_NE(w.find("about 10 %"), std::string::npos) << w;
  EXPECT_NE(r.output.find("cfsim: warning: " + w), std::string::npos) << r.output;
  Result explain = run_cfsim("run --explain " + source_path("configs/stability/still_column.yaml") + " --set sph.sound_speed=4.8");
  EXPECT_NE(explain.output.find("\nwarning: " + w + "\n"), std::string::npos) << explain.output;
  // What the warning predicts is what the run shows.
  EXPECT_NEAR(s["metrics"]["max_density_deviation"].get<double>(), morris_estimate(4.8), 0.1 * morris_estimate(4.8));
  EXPECT_GE(s["dt_min_s"].get<double>(), 0.95 * acoustic_step(0.025, 4.8));
}

// The gate starts at once at V = 1 m/s into a water block (c0 = 20 m/s) and stops after 0.1 s. No
// fluid particle reaches the gate's first layer, x = 0.31 m - V min(t, 0.1 s), at any sample. The
// impulsive start sends a pressure wave rho c0 V that the wall and the gate reflect: the density
// stays below 4 V / c0 = 0.2 (0.164 measured, at t = 0.075 s). The wave, ten times rho g H, puts the
// free surface in tension, where particles pair up; the close pairs shrink the CFL step through
// H |v.r| / r^2, to 0.16 of the step at rest: the floor is 0.1 of it.
TEST(Stability, GatePushesAtFullSpeed) {
  auto r = run_case("configs/stability/gate_push.yaml", "gate_push");
  const auto& m = r.summary["metrics"];
  EXPECT_LT(m["motion_max_density_deviation"].get<double>(), 4 * 1.0 / 20);
  EXPECT_GE(r.summary["dt_min_s"].get<double>(), 0.1 * acoustic_step(0.02, 20));
  std::istringstream csv(read_text(r.dir + "/motion.csv"));
  std::string line;
  std::getline(csv, line);
  ASSERT_EQ(line, "t,max_speed,density_deviation,centroid_x,centroid_y,mean_vx,mean_vy,max_x,max_y");
  int samples = 0;
  while (std::getline(csv, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    ASSERT_EQ(row.size(), 9u) << line;
    const double gate = 0.31 - std::min(row[0], 0.1);
    EXPECT_LT(row[7], gate) << "a fluid particle reached the gate at t = " << row[0];
    ++samples;
  }
  EXPECT_GE(samples, 100);
}

// One particle, no neighbour, stiff paste with implicit viscosity: it falls freely (the
// predictor-corrector is exact for a constant acceleration: 1.7e-14 of g t^2 / 2 measured; bound
// 1e-12), keeps rho0 exactly and its step is the acoustic one.
TEST(Stability, SingleIsolatedParticleFallsFreely) {
  auto r = run_case("configs/stability/single_particle.yaml", "single_particle");
  const auto& s = r.summary;
  EXPECT_EQ(s["particles"]["total"], 1);
  EXPECT_LT(s["metrics"]["motion_free_fall_error"].get<double>(), 1e-12);
  EXPECT_EQ(s["metrics"]["motion_max_density_deviation"].get<double>(), 0.0);
  EXPECT_NEAR(s["dt_min_s"].get<double>(), acoustic_step(0.01, 10), 1e-15);
  EXPECT_EQ(s["implicit_viscosity"]["unconverged_steps"], 0);
}

// A region smaller than the spacing holds no particle: cfsim refuses the scene (exit 2) naming the
// region, its place in the file and the spacing, for `validate` and for `run`.
TEST(Stability, EmptyRegionIsAClearInputError) {
  const std::string scene = source_path("configs/stability/single_particle.yaml");
  const std::string expected = scene + ":21:5: regions.0: region 'drop' holds no particle at spacing 0.01 m: it is empty or "
                                       "smaller than the spacing";
  for (const std::string& command : {"validate " + scene, "run " + scene + " -o " + scratch_dir("stability_empty") + " -q"}) {
    Result r = run_cfsim(command + " --set regions.0.box.max.0=0.004");
    EXPECT_EQ(r.exit_code, 2) << command;
    EXPECT_NE(r.output.find(expected), std::string::npos) << r.output;
  }
}

}  // namespace
}  // namespace cf::test
