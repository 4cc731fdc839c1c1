// bi_viscosity — Bingham with a viscosity cap below yield (dissertation §2.3.1, Fig. 2.5):
//     mu_app = mu_y                      for gamma_dot <  gamma_c,
//     mu_app = eta_b + tau0 / gamma_dot  for gamma_dot >= gamma_c,
// with mu_y = ratio * eta_b and gamma_c = tau0 / (mu_y - eta_b), so the stress is continuous at
// gamma_c (both branches give mu_y * gamma_c there).
//
// YAML:   mortar: {law: bi_viscosity, density: 2100, yield_stress: 379, plastic_viscosity: 560,
//                  viscosity_ratio: 1000}
#include "../common_params.hpp"

namespace {

class BiViscosity final : public cf::ConstitutiveLaw {
 public:
  BiViscosity(double tau0, double eta, double ratio)
      : tau0_(tau0), eta_(eta), mu_y_(ratio * eta), rate_c_(tau0 / (ratio * eta - eta)) {}
  void evaluate(const cf::ConstitutiveBatch& b) const override {
    for (std::size_t i = 0; i < b.n; ++i) {
      const double g = b.shear_rate[i];
      const bool flowing = g >= rate_c_;  // with tau0 = 0, gamma_c = 0: Newtonian at every rate
      b.mu_app[i] = flowing ? eta_ + (g > 0 ? tau0_ / g : 0.0) : mu_y_;
      b.yielded[i] = flowing ? 1 : 0;
    }
  }
  double max_viscosity() const override { return tau0_ > 0 ? mu_y_ : eta_; }

 private:
  double tau0_, eta_, mu_y_, rate_c_;
};

}  // namespace

CF_PLUGIN_ENTRY(registrar) {
  cf::PluginInfo info;
  info.kind = cf::PluginKind::constitutive;
  info.name = "bi_viscosity";
  info.version = "1.0";
  info.summary = "Bingham plastic with a finite pre-yield viscosity (bi-viscosity model)";
  info.formula = "mu_app = mu_y below gamma_c = tau0/(mu_y - eta_b), else eta_b + tau0/gamma_dot; mu_y = ratio * eta_b";
  info.params = {cf::bingham_family::yield_stress(), cf::bingham_family::plastic_viscosity(),
                 cf::ParamSpec::number("viscosity_ratio", "",
                                       "mu_y / eta_b: pre-yield viscosity over plastic viscosity (mu_y must exceed eta_b)")
                     .defaults_to(1000)
                     .above(1)};
  info.make_constitutive = [](const cf::ParamValues& p) {
    return std::make_unique<BiViscosity>(p["yield_stress"], p["plastic_viscosity"], p["viscosity_ratio"]);
  };
  registrar.add(std::move(info));
}
