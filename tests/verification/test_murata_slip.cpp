// Murata slip walls (plugins/boundary/murata_slip) in a body-force-driven periodic channel of water,
// configs/verification/slip_channel.yaml, 10 particles across: the slip velocity and the profile
// against the analytic steady flow, a wall below its slip yield stress that must stick, and the same
// channel with free-slip and no-slip walls. Each run takes about 1 s with one thread.
//   tau_w = rho F L/2 = 5e-4 Pa; u_slip = (tau_w - tau_sy)/eta_s = 1.25e-4 m/s for tau_sy = 2e-4 Pa;
//   u = u_slip + F/(2 nu) y (L - y), parabola maximum 1.25e-4 m/s; the probe's scale is u_slip + that.
// Bounds are about 1.3x the measured values (docs/verification.md). The error is first order in Δx:
// the first fluid layer's viscous coupling to the second lacks the pairs across a free-slip wall.
#include <gtest/gtest.h>

#include <cmath>

#include "support/support.hpp"

namespace cf::test {
namespace {

constexpr double kForce = 1e-3, kEnd = 3.0;

nlohmann::json run_channel(const std::string& name, const std::string& extra = "") {
  const std::string out = scratch_dir("verification_slip_channel_" + name);
  Result r = run_cfsim("run " + source_path("configs/verification/slip_channel.yaml") + " -o " + out +
                       " -q --threads 1 --set output.vtk=false " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json s = read_json(out + "/summary.json");
  EXPECT_EQ(s["status"], "completed");
  EXPECT_FALSE(s["errors"].empty());
  for (const auto& e : s["errors"]) EXPECT_TRUE(e.contains("norm") && e.contains("value") && e.contains("reference"));
  return s;
}

// Above the slip yield stress: measured u_slip = 1.3054e-4 m/s (+2.2 % of the scale), profile RMS
// 2.5 %; the lattice of the sliding layer over the wall modulates u_slip by 0.4 % of the scale.
TEST(SlipChannel, SlipVelocityAboveTheSlipYieldStress) {
  auto s = run_channel("slip");
  const auto& m = s["metrics"];
  const double exact = m["profile_slip_velocity_exact"], scale = m["profile_scale"];
  EXPECT_DOUBLE_EQ(exact, 1.25e-4);  // (5e-4 - 2e-4) / 2.4
  EXPECT_NEAR(m["profile_slip_velocity"].get<double>(), exact, 0.03 * scale);
  EXPECT_LT(m["profile_error"].get<double>(), 0.033);
  EXPECT_LT(m["profile_slip_velocity_spread"].get<double>(), 0.01 * scale);
}

// Below it (tau_sy = 1e-3 Pa > tau_w) the wall sticks: the profile is the no-slip parabola, with a
// residual slip of 4.5 % of its maximum (measured; the mirrored no-slip wall of the same channel
// has 1.4 %), falling to 2.3 % at 20 across.
TEST(SlipChannel, WallBelowTheSlipYieldStressSticks) {
  auto s = run_channel("stick", "--set boundaries.plates.yield_stress=1e-3 --set probes.0.slip_yield_stress=1e-3");
  const auto& m = s["metrics"];
  EXPECT_EQ(m["profile_slip_velocity_exact"].get<double>(), 0.0);
  EXPECT_LT(std::abs(m["profile_slip_velocity"].get<double>()), 0.06 * m["profile_scale"].get<double>());
  EXPECT_LT(m["profile_error"].get<double>(), 0.065);
}

// The same channel three ways. Free slip: no wall stress at all, the fluid accelerates as a plug,
// mean u = F t (measured -0.03 %). No slip: the parabola, mean 2/3 of 1.25e-4 m/s (measured
// 8.53e-5, +2.4 %). Murata: the parabola plus u_slip, mean 2.083e-4 (measured 2.144e-4, +2.9 %).
TEST(SlipChannel, FreeSlipNoSlipAndMurata) {
  const double free_mean = run_channel("free", "--set 'boundaries.plates={viscous: free_slip}'")["metrics"]["profile_mean_velocity"];
  const double no_slip_mean = run_channel("noslip", "--set 'boundaries.plates={viscous: no_slip}'")["metrics"]["profile_mean_velocity"];
  const double murata_mean = run_channel("murata")["metrics"]["profile_mean_velocity"];
  const double parabola_mean = 2.0 / 3.0 * 1.25e-4;
  EXPECT_NEAR(free_mean, kForce * kEnd, 0.005 * kForce * kEnd);
  EXPECT_NEAR(no_slip_mean, parabola_mean, 0.035 * parabola_mean);
  EXPECT_NEAR(murata_mean, 1.25e-4 + parabola_mean, 0.04 * (1.25e-4 + parabola_mean));
  EXPECT_LT(no_slip_mean, murata_mean);
  EXPECT_LT(murata_mean, free_mean);
}

// With the implicit viscous solve (776 acoustic steps instead of 1421 viscous-limited ones) the
// slip traction is part of the solve, as a drag of its secant coefficient: slip +2.2 % above tau_sy,
// and below it the residual slip is 4.5 % of u_max, the same as with explicit viscosity (measured).
TEST(SlipChannel, ImplicitViscosity) {
  auto slip = run_channel("implicit_slip", "--set sph.viscosity=implicit");
  const auto& m = slip["metrics"];
  EXPECT_NEAR(m["profile_slip_velocity"].get<double>(), 1.25e-4, 0.03 * m["profile_scale"].get<double>());
  EXPECT_LT(m["profile_error"].get<double>(), 0.033);
  auto stick = run_channel("implicit_stick", "--set sph.viscosity=implicit --set boundaries.plates.yield_stress=1e-3 "
                                             "--set probes.0.slip_yield_stress=1e-3");
  EXPECT_LT(std::abs(stick["metrics"]["profile_slip_velocity"].get<double>()), 0.06 * 1.25e-4);
}

// A murata_slip wall needs the wall surface (normals and depths of a walls: region); a box of wall
// particles has none, and `viscous: no_slip` would count the wall shear twice: both are located
// input errors.
TEST(SlipChannel, InputErrors) {
  const std::string out = scratch_dir("verification_slip_channel_errors");
  const std::string scene = source_path("configs/verification/slip_channel.yaml");
  Result box = run_cfsim("run " + scene + " -o " + out + " -q --threads 1 --set 'regions.1={name: plates, boundary: plates, box: "
                         "{min: [0, -3.0e-4], max: [1.0e-3, 0]}, offset: [0.5, 0.5]}'");
  EXPECT_NE(box.exit_code, 0);
  EXPECT_NE(box.output.find("boundaries.plates.law: boundary 'plates': law 'murata_slip' needs the wall's surface, which a walls: "
                            "region gives (min, max, sides)"),
            std::string::npos)
      << box.output;
  Result no_slip = run_cfsim("run " + scene + " -o " + out + " -q --threads 1 --set boundaries.plates.viscous=no_slip");
  EXPECT_NE(no_slip.exit_code, 0);
  EXPECT_NE(no_slip.output.find("boundary 'plates': its law 'murata_slip' is the wall's tangential traction and replaces the "
                                "no-slip viscous coupling; write 'viscous: free_slip' or leave 'viscous' out"),
            std::string::npos)
      << no_slip.output;
}

}  // namespace
}  // namespace cf::test
