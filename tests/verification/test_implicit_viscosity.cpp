// Implicit viscosity (sph.viscosity: implicit): the backward-Euler viscous solve gives the explicit
// scheme's answer with the step held at the acoustic/CFL limit instead of 0.125 H^2 rho / mu_max.
// "CFL-limited count" below is end / (cfl H / c0), the step count of (5-18) without its velocity
// term; the issue allows 1.2 times it.
#include <gtest/gtest.h>

#include "support/support.hpp"

namespace cf::test {
namespace {

nlohmann::json run_scene(const std::string& scene, const std::string& name, const std::string& extra) {
  const std::string out = scratch_dir("implicit_" + name);
  Result r = run_cfsim("run " + source_path("configs/verification/" + scene) + " -o " + out + " -q --threads 1 " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json s = read_json(out + "/summary.json");
  EXPECT_EQ(s["status"], "completed");
  return s;
}

double parameter(const nlohmann::json& s, const std::string& key) {
  for (const auto& p : s["parameters"])
    if (p["key"] == key) return p["value"].get<double>();
  ADD_FAILURE() << "no resolved parameter " << key;
  return 0;
}

double cfl_limited_steps(const nlohmann::json& s) {
  const double h = parameter(s, "sph.spacing") * parameter(s, "sph.smoothing_ratio");
  return parameter(s, "time.end") / (parameter(s, "sph.cfl") * h / parameter(s, "sph.sound_speed"));
}

void expect_acoustic_steps(const nlohmann::json& s) {
  EXPECT_LE(s["steps"].get<double>(), 1.2 * cfl_limited_steps(s));
  EXPECT_FALSE(s["dt_limiter_steps"].contains("viscous")) << s["dt_limiter_steps"];
  const auto& iv = s["implicit_viscosity"];
  EXPECT_EQ(iv["unconverged_steps"], 0);
  EXPECT_EQ(iv["steps"], s["steps"]);
}

// Newtonian start-up Poiseuille, 10 particles across: the same 2 % bound as the explicit scheme
// (1.42 % measured with either), at about half the explicit step count.
TEST(ImplicitViscosity, PoiseuilleStartUpMatchesTheSeries) {
  auto s = run_scene("poiseuille.yaml", "poiseuille", "--set sph.viscosity=implicit");
  for (const char* t : {"0.0225", "0.045", "0.1125", "0.225", "1"})
    EXPECT_LT(s["metrics"][std::string("profile_error_t") + t].get<double>(), 0.02) << "t = " << t;
  expect_acoustic_steps(s);
}

// Papanastasiou plug flow with beta = 250 s: mu_max = eta_b + tau0 beta = 1000 eta_b, so the
// explicit step would be 1000 times smaller than for eta_b alone (about 0.7 M steps to 1.5 s).
// Implicit: the acoustic step, and the law's own steady profile within the 10 % that the explicit
// scheme reaches at 10 particles across (7.9 % measured).
TEST(ImplicitViscosity, StiffPapanastasiouPlugFlowAtTheAcousticStep) {
  auto s = run_scene("bingham_poiseuille_regularized_bingham.yaml", "stiff_papanastasiou",
                     "--set sph.viscosity=implicit --set materials.paste.beta=250");
  EXPECT_LT(error_named(s, "profile_vs_law_steady_flow"), 0.10);
  EXPECT_LT(error_named(s, "profile_vs_bingham_plug_flow"), 0.10);
  expect_acoustic_steps(s);
}

// Picard iterations re-evaluate the shear-thinning law at the new velocities: with a tight
// tolerance more than one runs per step, and the answer agrees with the lagged-viscosity one.
TEST(ImplicitViscosity, PicardIterationsRunAndAgreeWithLaggedViscosity) {
  auto lagged = run_scene("bingham_poiseuille_bingham.yaml", "picard_1", "--set sph.viscosity=implicit");
  auto picard = run_scene("bingham_poiseuille_bingham.yaml", "picard_4",
                          "--set sph.viscosity=implicit --set sph.implicit.picard_iterations=4 "
                          "--set sph.implicit.picard_tolerance=1e-9");
  EXPECT_GT(picard["implicit_viscosity"]["picard_iterations_mean"].get<double>(), 1.5);
  EXPECT_EQ(lagged["implicit_viscosity"]["picard_iterations_mean"].get<double>(), 1.0);
  EXPECT_NEAR(error_named(picard, "profile_vs_law_steady_flow"), error_named(lagged, "profile_vs_law_steady_flow"), 0.005);
}

// A 0.2 m x 0.1 m block of mu = 1000 Pa.s fluid spreading on a no-slip floor (configs/verification/
// gravity_current.yaml, 10 mm spacing), to 10 s: the explicit step would be 18 times the implicit
// one. Over 5-10 s the front grows as t^0.205 (Huppert: 1/5; 0.198 at 5 mm spacing) and the slope
// of x_N^5 gives eta_N = 1.60 against 1.411 (1.58 at 5 mm): the current starts 0.2 m long and has
// not forgotten its release by 10 s (x_N/L0 = 1.5), which the resolution does not change. The
// exponent depends on the window at this spacing (0.22 over 4-8 s; 0.25 over 10-20 s, when the
// layer is 5 particles thick), so the window is fixed here.
TEST(ImplicitViscosity, GravityCurrentSpreadsAsHuppert) {
  auto s = run_scene("gravity_current.yaml", "gravity_current", "");
  EXPECT_LT(error_named(s, "front_exponent_vs_huppert"), 0.08);
  EXPECT_LT(error_named(s, "front_vs_huppert"), 0.16);
  expect_acoustic_steps(s);
}

}  // namespace
}  // namespace cf::test
