// regularized_bingham — Papanastasiou (1987) (dissertation 2-4, 5-21, sign of the exponent corrected):
//     mu_app = eta_b + tau0 * (1 - exp(-beta * gamma_dot)) / gamma_dot,
// limit eta_b + tau0 * beta at rest. (1 - e^-x)/x is evaluated as -expm1(-x)/x, which keeps full
// precision down to x -> 0 (no cancellation), and as 1 - x/2 below x = 1e-8.
// The source gives no beta; the default 1000 s keeps the stress within 1 % of the ideal law above
// gamma_dot = 0.0046 1/s (e^-4.6 = 0.01).
//
// YAML:   mortar: {law: regularized_bingham, density: 2100, yield_stress: 379,
//                  plastic_viscosity: 560, beta: "1000 s"}
#include <cmath>

#include "../common_params.hpp"

namespace {

double one_minus_exp_over_x(double x) { return x < 1e-8 ? 1 - 0.5 * x : -std::expm1(-x) / x; }

class Papanastasiou final : public cf::ConstitutiveLaw {
 public:
  Papanastasiou(double tau0, double eta, double beta) : tau0_(tau0), eta_(eta), beta_(beta) {}
  void evaluate(const cf::ConstitutiveBatch& b) const override {
    for (std::size_t i = 0; i < b.n; ++i) {
      const double g = b.shear_rate[i];
      b.mu_app[i] = eta_ + tau0_ * beta_ * one_minus_exp_over_x(beta_ * g);
      b.yielded[i] = cf::bingham_family::yielded(b.mu_app[i], g, tau0_);
    }
  }
  double max_viscosity() const override { return eta_ + tau0_ * beta_; }

 private:
  double tau0_, eta_, beta_;
};

}  // namespace

CF_PLUGIN_ENTRY(registrar) {
  cf::PluginInfo info;
  info.kind = cf::PluginKind::constitutive;
  info.name = "regularized_bingham";
  info.version = "1.0";
  info.summary = "Bingham plastic, Papanastasiou exponential regularisation";
  info.formula = "mu_app = eta_b + tau0 (1 - exp(-beta gamma_dot)) / gamma_dot; eta_b + tau0 beta at rest";
  info.params = {cf::bingham_family::yield_stress(), cf::bingham_family::plastic_viscosity(),
                 cf::ParamSpec::number("beta", "s", "regularisation time (larger: closer to the ideal law, stiffer)")
                     .defaults_to(1000)
                     .above(0)};
  info.make_constitutive = [](const cf::ParamValues& p) {
    return std::make_unique<Papanastasiou>(p["yield_stress"], p["plastic_viscosity"], p["beta"]);
  };
  registrar.add(std::move(info));
}
