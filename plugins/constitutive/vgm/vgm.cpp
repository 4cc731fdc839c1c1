// vgm — viscous granular material (Li), simplified as the dissertation uses it in the SPH (dissertation §5.3.2,
// 5-23..5-26, 2-14):
//     tau_f   = sigma_n tan(theta_f + phi) + C_w1                        failure stress (5-24)
//     pre-failure (5-25):   mu_app = tau_f / gamma_dot_f
//     post-failure (5-23):  tau = tau_f* + eta_t gamma_dot,  tau_f* = sigma_n tan(theta + phi) + C_w1,
//                           eta_t = eta / cos(theta),       theta = theta_f exp(-kappa Gamma)
// Gamma is the shear strain a particle accumulated on the failed branch (kept when it returns to
// the pre-failure branch). Choices (README): the branch rule (`stress`, the source's comparison of
// tau with tau_f, with hysteresis; `rate`, failed while gamma_dot >= gamma_dot_f), the theta form
// (`accumulated`, or the `literal` theta_f exp(-kappa gamma_dot (t - t_f)) of 2-14 with the current
// rate) and a rebuild rate of Gamma off the failed branch (default 0: no rebuild).
// Below gamma_dot_f the post-failure term tau_f*/gamma_dot is taken at gamma_dot_f, so a failed
// particle that slows down keeps a finite viscosity (the ideal 5-23 is singular at rest).
//
// YAML:   mortar: {law: vgm, density: 2100, preset: mortar_no6}
//         mortar: {law: vgm, density: 2100, preset: mortar_no5, kappa: 1.8, branch_rule: rate}
//         mortar: {law: vgm, density: 2100, preset: mortar_no7, normal_stress: hydrostatic}
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "plugin/plugin_api.hpp"

namespace {

// State fields, in declaration order (ConstitutiveBatch::state).
enum Field { kFailed, kStrain, kShearingTime, kTheta, kTauFStar, kEtaT };

// max_viscosity() is stated at this normal stress: mu_app grows without bound in sigma_n, and 100
// kPa is the hydrostatic stress under ~4.5 m of mortar, far deeper than any workability test.
// (The SPH step uses the per-particle mu_app; max_viscosity only has to be positive there.)
constexpr double kSigmaNForBound = 1e5;

class Vgm final : public cf::ConstitutiveLaw {
 public:
  explicit Vgm(const cf::ParamValues& p)
      : c_w1_(p["c_w1"]),
        phi_(p["phi"]),
        theta_f_(p["theta_f"]),
        kappa_(p["kappa"]),
        eta_(p["eta"]),
        rate_f_(p["gamma_dot_f"]),
        rebuild_(p["rebuild_rate"]),
        rate_rule_(p["branch_rule"] == 1),
        literal_(p["theta_update"] == 1) {
    if (!(theta_f_ + phi_ < 0.5 * std::numbers::pi))
      throw std::invalid_argument("theta_f + phi must be below pi/2 (tan(theta_f + phi) is the friction of the failure "
                                  "stress), got " + std::to_string(theta_f_ + phi_) + " rad");
    tan_f_ = std::tan(theta_f_ + phi_);
  }

  void evaluate(const cf::ConstitutiveBatch& b) const override {
    double* const* s = b.state;
    for (std::size_t i = 0; i < b.n; ++i) {
      const double g = b.shear_rate[i], sn = b.normal_stress[i];
      const bool was_failed = s[kFailed][i] != 0;
      const double theta = theta_f_ * std::exp(-kappa_ * (literal_ ? g * s[kShearingTime][i] : s[kStrain][i]));
      const double tau_f = sn * tan_f_ + c_w1_;
      const double tau_f_star = sn * std::tan(theta + phi_) + c_w1_;
      const double eta_t = eta_ / std::cos(theta);
      const double mu_post = tau_f_star / std::max(g, rate_f_) + eta_t;
      // On the pre-failure line tau >= tau_f exactly when gamma_dot >= gamma_dot_f: both rules fail
      // a particle there. The stress rule keeps a failed particle failed while its post-failure
      // stress is at least tau_f; it returns only where the pre-failure line is below tau_f too,
      // so a return is never undone by the next comparison (no chatter, README).
      const bool failed = g >= rate_f_ || (!rate_rule_ && was_failed && mu_post * g >= tau_f);
      b.mu_app[i] = failed ? mu_post : tau_f / rate_f_;
      b.yielded[i] = failed ? 1 : 0;
      if (!b.commit) continue;
      s[kFailed][i] = failed ? 1 : 0;
      if (failed) {
        s[kStrain][i] += g * b.dt;
        s[kShearingTime][i] += b.dt;
      } else if (rebuild_ > 0) {
        const double keep = std::exp(-rebuild_ * b.dt);
        s[kStrain][i] *= keep;
        s[kShearingTime][i] *= keep;
      }
      s[kTheta][i] = theta;
      s[kTauFStar][i] = tau_f_star;
      s[kEtaT][i] = eta_t;
    }
  }

  double max_viscosity() const override { return (kSigmaNForBound * tan_f_ + c_w1_) / rate_f_ + eta_ / std::cos(theta_f_); }

  void init_state(std::size_t n, double* const* s) const override {
    std::fill_n(s[kFailed], n, 0.0);
    std::fill_n(s[kStrain], n, 0.0);
    std::fill_n(s[kShearingTime], n, 0.0);
    std::fill_n(s[kTheta], n, theta_f_);
    // tau_f* needs sigma_n, which the first step brings: not a number until then.
    std::fill_n(s[kTauFStar], n, std::nan(""));
    std::fill_n(s[kEtaT], n, eta_ / std::cos(theta_f_));
  }

 private:
  double c_w1_, phi_, theta_f_, kappa_, eta_, rate_f_, rebuild_;
  bool rate_rule_, literal_;
  double tan_f_ = 0;
};

// Table 5.1 of the dissertation; tau_f is the value of (5-24) at the sigma_n of the test.
cf::Preset mortar(const char* name, const char* what, double tau_f, double sigma_n, double rate_f, double eta, double c_w1,
                  double phi, double theta_f, double kappa) {
  return {name,
          std::string(what) + " (Table 5.1): tau_f = " + std::to_string(static_cast<int>(tau_f)) + " Pa at sigma_n = " +
              std::to_string(static_cast<int>(sigma_n)) + " Pa",
          {{"gamma_dot_f", rate_f}, {"eta", eta}, {"c_w1", c_w1}, {"phi", phi}, {"theta_f", theta_f}, {"kappa", kappa}}};
}

}  // namespace

CF_PLUGIN_ENTRY(registrar) {
  cf::PluginInfo info;
  info.kind = cf::PluginKind::constitutive;
  info.name = "vgm";
  info.version = "1.0";
  info.summary = "viscous granular material (Li), simplified as in the SPH of Cao (2018), shearing-time dependent";
  info.formula =
      "tau_f = sigma_n tan(theta_f + phi) + C_w1; before failure mu_app = tau_f / gamma_dot_f; failed: tau = tau_f* + "
      "eta_t gamma_dot, tau_f* = sigma_n tan(theta + phi) + C_w1, eta_t = eta / cos(theta), theta = theta_f exp(-kappa "
      "Gamma), Gamma = shear strain since failure (tau_f*/gamma_dot taken at gamma_dot_f below it); sigma_n = max(p, 0) or, "
      "with the material's normal_stress: hydrostatic, rho0 g (z_free - z)";
  const double half_pi = 0.5 * std::numbers::pi;
  info.params = {
      cf::ParamSpec::number("c_w1", "Pa", "shear resistance of surface tension and suction C_w1").above(0),
      cf::ParamSpec::number("phi", "rad", "mean inter-particle friction angle").at_least(0).below(half_pi),
      cf::ParamSpec::number("theta_f", "rad", "mean particle contact angle at failure").at_least(0).below(half_pi),
      cf::ParamSpec::number("kappa", "", "decay of the contact angle per unit shear strain").at_least(0),
      cf::ParamSpec::number("eta", "Pa.s", "essential viscosity eta (eta_t = eta / cos theta)").above(0),
      cf::ParamSpec::number("gamma_dot_f", "1/s", "shear rate at the failure point (pre-failure viscosity tau_f / gamma_dot_f)").above(0),
      cf::ParamSpec::choice("branch_rule", {"stress", "rate"}, "failed or not: stress = compare tau with tau_f, with hysteresis (source); rate = failed while "
                            "gamma_dot >= gamma_dot_f"),
      cf::ParamSpec::choice("theta_update", {"accumulated", "literal"}, "theta = theta_f exp(-kappa Gamma) (accumulated) or theta_f exp(-kappa gamma_dot (t - t_f)) "
                             "with the current rate (literal, 2-14)"),
      cf::ParamSpec::number("rebuild_rate", "1/s", "relaxation rate of Gamma (and t - t_f) towards 0 off the failed branch")
          .defaults_to(0)
          .at_least(0),
  };
  info.fields = {
      {"failed", 1, true, true, "1 on the post-failure branch (5-23), 0 on the pre-failure line (5-25)"},
      {"shear_strain", 1, true, true, "Gamma, shear strain accumulated on the failed branch"},
      {"shearing_time", 1, true, true, "t - t_f, time spent on the failed branch, s"},
      {"theta", 1, true, true, "mean contact angle theta used in the last step, rad"},
      {"tau_f_star", 1, true, true, "tau_f* used in the last step, Pa"},
      {"eta_t", 1, true, true, "eta_t used in the last step, Pa.s"},
  };
  info.presets = {
      mortar("mortar_no5", "mortar No.5, W/C 0.40", 1538, 2412, 0.20, 772, 400, 0.157, 0.284, 2.2),
      mortar("mortar_no6", "mortar No.6, W/C 0.45", 569, 2372, 0.18, 558, 150, 0.054, 0.121, 1.5),
      mortar("mortar_no7", "mortar No.7, W/C 0.55", 302, 2300, 0.16, 455, 90, 0.030, 0.062, 0.7),
  };
  info.needs_normal_stress = true;
  info.conformance_exemptions = {
      {"continuous", "the stress jumps at failure (gamma_dot_f) from tau_f to tau_f* + eta_t gamma_dot_f, by design of "
                     "(5-25)/(5-23)"},
      {"monotone", "VGM drops its stress at failure by design: once theta has decayed, tau_f* + eta_t gamma_dot_f < tau_f"},
  };
  info.make_constitutive = [](const cf::ParamValues& p) { return std::make_unique<Vgm>(p); };
  registrar.add(std::move(info));
}
