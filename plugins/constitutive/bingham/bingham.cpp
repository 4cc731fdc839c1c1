// bingham — the ideal Bingham law tau = tau0 + eta_b * gamma_dot (dissertation §2.3.1, 2-3), made computable
// by the smooth algebraic regularisation of Bercovier & Engelman (1980):
//     mu_app = eta_b + tau0 / sqrt(gamma_dot^2 + eps^2),
// finite (eta_b + tau0/eps) at rest and within tau0 * eps^2 / (2 gamma_dot^2) of the ideal stress
// for gamma_dot >> eps. A different function from Papanastasiou's and from the bi-viscosity cap.
//
// YAML:   mortar: {law: bingham, density: 2100, yield_stress: 379, plastic_viscosity: 560,
//                  epsilon: 0.01}
#include <cmath>

#include "../common_params.hpp"

namespace {

class Bingham final : public cf::ConstitutiveLaw {
 public:
  Bingham(double tau0, double eta, double eps) : tau0_(tau0), eta_(eta), eps2_(eps * eps), eps_(eps) {}
  void evaluate(const cf::ConstitutiveBatch& b) const override {
    for (std::size_t i = 0; i < b.n; ++i) {
      const double g = b.shear_rate[i];
      b.mu_app[i] = eta_ + tau0_ / std::sqrt(g * g + eps2_);
      b.yielded[i] = cf::bingham_family::yielded(b.mu_app[i], g, tau0_);
    }
  }
  double max_viscosity() const override { return eta_ + tau0_ / eps_; }

 private:
  double tau0_, eta_, eps2_, eps_;
};

}  // namespace

CF_PLUGIN_ENTRY(registrar) {
  cf::PluginInfo info;
  info.kind = cf::PluginKind::constitutive;
  info.name = "bingham";
  info.version = "1.0";
  info.summary = "Bingham plastic, Bercovier-Engelman regularisation";
  info.formula = "mu_app = eta_b + tau0 / sqrt(gamma_dot^2 + epsilon^2)  (ideal: tau = tau0 + eta_b gamma_dot)";
  info.params = {cf::bingham_family::yield_stress(), cf::bingham_family::plastic_viscosity(),
                 cf::ParamSpec::number("epsilon", "1/s", "regularisation shear rate (smaller: closer to the ideal law, stiffer)")
                     .defaults_to(0.01)
                     .above(0)};
  info.make_constitutive = [](const cf::ParamValues& p) {
    return std::make_unique<Bingham>(p["yield_stress"], p["plastic_viscosity"], p["epsilon"]);
  };
  registrar.add(std::move(info));
}
