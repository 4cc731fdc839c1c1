// Shared by the stability tests of the suite (tests/verification/test_stability.cpp) and of the
// slow label (tests/slow/test_stability_sweeps.cpp): one run of a configs/stability scene and the
// checks every stiff plug-flow case must pass (docs/stability.md states the bounds and why).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support/support.hpp"

namespace cf::test::stability {

// The acoustic CFL step at rest, 0.3 H / c0 with H = 1.3 dx: what the implicit solve must keep.
inline double acoustic_step(double spacing, double c0) { return 0.3 * 1.3 * spacing / c0; }

// A resolved scene value as summary.json records it (NaN if absent, which fails any comparison).
inline double parameter(const nlohmann::json& summary, const std::string& key) {
  for (const auto& p : summary["parameters"])
    if (p["key"] == key) return p["value"].get<double>();
  ADD_FAILURE() << key << " is not in summary.json";
  return std::nan("");
}

struct Run {
  nlohmann::json summary;
  std::string dir, output;
};

// Runs a scene with --threads 1 and checks what every case needs: exit 0, status completed and
// the end time reached (no case may stop early).
inline Run run_case(const std::string& scene, const std::string& name, const std::string& extra = "") {
  Run r;
  r.dir = scratch_dir("stability_" + name);
  Result res = run_cfsim("run " + source_path(scene) + " -o " + r.dir + " -q --threads 1 --set output.vtk_interval=0 " + extra);
  r.output = res.output;
  EXPECT_EQ(res.exit_code, 0) << res.output;
  r.summary = read_json(r.dir + "/summary.json");
  EXPECT_EQ(r.summary["status"], "completed") << r.summary.value("diagnostic", "");
  EXPECT_NEAR(r.summary["simulated_time_s"].get<double>(), parameter(r.summary, "time.end"), 1e-9) << "the run must reach its end time";
  return r;
}

// Stiff Bingham plug flow (plug_flow_*.yaml, 10 particles across, c0 = 5 m/s): the implicit
// solve keeps every step acoustic (0.95 of the CFL step at rest as the floor, at most 1.2x the
// CFL-limited step count), every linear solve converges, the density stays within 1 % (measured
// 0.2-0.3 %), and the profile is within 11 % of the law's own steady flow (discretisation alone,
// 4.5-8.6 % measured) and, once the plug is stiff (`stiff`: beta >= 10 s, mu_y / eta_b >= 100), within
// 8.5 % of the ideal plug flow (7.7-8.0 % measured: the regularisation error is below the
// discretisation error there).
inline void check_plug_flow(const std::string& scene, const std::string& name, const std::string& key, double value,
                            bool stiff) {
  Run r = run_case(scene, name, "--set " + key + "=" + std::to_string(value));
  const auto& s = r.summary;
  const auto& m = s["metrics"];
  const double dt_acoustic = acoustic_step(0.01, 5);
  EXPECT_GE(s["dt_min_s"].get<double>(), 0.95 * dt_acoustic);
  EXPECT_LE(s["steps"].get<double>(), 1.2 * 1.0 / dt_acoustic);
  EXPECT_FALSE(s["dt_limiter_steps"].contains("viscous"));
  EXPECT_EQ(s["implicit_viscosity"]["unconverged_steps"], 0);
  EXPECT_LT(m["motion_max_density_deviation"].get<double>(), 0.01);
  EXPECT_LT(m["profile_error_vs_law"].get<double>(), 0.11);
  if (stiff) {
    EXPECT_LT(m["profile_error"].get<double>(), 0.085);
  }
}

// The same channel with vgm (plug_flow_vgm.yaml: phi = theta_f = 0, so tau_f = C_w1 = 40 Pa and the
// failed branch is Bingham with eta_b = 10 Pa.s) at pre-failure viscosity tau_f / gamma_dot_f =
// `mu_pre`: the same step and density bounds, and the plug, the fastest particle once steady
// (t >= 0.6 s), within 5 % of the ideal u_plug = 0.05 m/s (0.0495 measured at 1e3 and 1e6 Pa.s).
inline void check_vgm_plug_flow(double mu_pre, const std::string& name) {
  Run r = run_case("configs/stability/plug_flow_vgm.yaml", name, "--set materials.paste.gamma_dot_f=" + std::to_string(40 / mu_pre));
  const auto& s = r.summary;
  const auto& m = s["metrics"];
  const double dt_acoustic = acoustic_step(0.01, 5);
  EXPECT_GE(s["dt_min_s"].get<double>(), 0.95 * dt_acoustic);
  EXPECT_LE(s["steps"].get<double>(), 1.2 * 1.0 / dt_acoustic);
  EXPECT_EQ(s["implicit_viscosity"]["unconverged_steps"], 0);
  EXPECT_LT(m["motion_max_density_deviation"].get<double>(), 0.01);
  EXPECT_NEAR(m["motion_max_speed"].get<double>(), 0.05, 0.05 * 0.05);
}

}  // namespace cf::test::stability
