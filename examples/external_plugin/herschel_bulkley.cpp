// herschel_bulkley — a constitutive law built out of tree against an installed cfsim.
//
// Herschel–Bulkley (dissertation §2.3.1, 2-6):   tau = tau0 + K gamma_dot^n.
// Both terms of mu_app = tau/gamma_dot are unbounded at rest (tau0/gamma_dot always, K gamma_dot^(n-1)
// for n < 1), so the law is regularised:
//   * the yield term the Papanastasiou way: tau0 (1 - exp(-m gamma_dot)) / gamma_dot, which tends
//     to tau0 m at rest (m: regularization_time, s);
//   * the power-law term with a small-rate floor: K max(gamma_dot, gamma_min)^(n-1), i.e. Newtonian
//     with viscosity K gamma_min^(n-1) below gamma_min (min_shear_rate, 1/s).
//     mu_app = K max(gamma_dot, gamma_min)^(n-1) + tau0 (1 - exp(-m gamma_dot)) / gamma_dot
// At rest: K gamma_min^(n-1) + tau0 m. Above gamma_min and for m gamma_dot >> 1 the stress is the
// ideal tau0 + K gamma_dot^n to within tau0 exp(-m gamma_dot). The stress is continuous and
// increasing in gamma_dot for every n > 0. (1 - e^-x)/x is computed as -expm1(-x)/x (no
// cancellation), and as 1 - x/2 below x = 1e-8.
//
// Parameters: yield_stress tau0 (Pa, >= 0), consistency K (Pa.s^n, > 0; give it as a plain SI
// number), flow_index n (-, in (0, 2]), regularization_time m (s, > 0, default 1000),
// min_shear_rate gamma_min (1/s, > 0, default 1e-3).
// YAML:   paste: {law: herschel_bulkley, density: 2000, yield_stress: 20, consistency: 5,
//                 flow_index: 0.6}
// Reference: W. H. Herschel, R. Bulkley, Kolloid-Zeitschrift 39 (1926) 291-300; regularisation:
// T. C. Papanastasiou, J. Rheol. 31 (1987) 385-404.
#include <algorithm>
#include <cmath>
#include <limits>

#include "plugin/plugin_api.hpp"

namespace {

double one_minus_exp_over_x(double x) { return x < 1e-8 ? 1 - 0.5 * x : -std::expm1(-x) / x; }

class HerschelBulkley final : public cf::ConstitutiveLaw {
 public:
  HerschelBulkley(double tau0, double k, double n, double m, double rate_min)
      : tau0_(tau0), k_(k), n_(n), m_(m), rate_min_(rate_min) {}

  void evaluate(const cf::ConstitutiveBatch& b) const override {
    for (std::size_t i = 0; i < b.n; ++i) {
      const double g = b.shear_rate[i];
      const double power = k_ * std::pow(std::max(g, rate_min_), n_ - 1);
      b.mu_app[i] = power + tau0_ * m_ * one_minus_exp_over_x(m_ * g);
      b.yielded[i] = b.mu_app[i] * g >= tau0_ ? 1 : 0;
    }
  }

  // The largest mu_app: at rest for n <= 1; unbounded for a shear-thickening n > 1.
  double max_viscosity() const override {
    if (n_ > 1) return std::numeric_limits<double>::infinity();
    return k_ * std::pow(rate_min_, n_ - 1) + tau0_ * m_;
  }

 private:
  double tau0_, k_, n_, m_, rate_min_;
};

}  // namespace

CF_PLUGIN_ENTRY(registrar) {
  cf::PluginInfo info;
  info.kind = cf::PluginKind::constitutive;
  info.name = "herschel_bulkley";
  info.version = "1.0";
  info.summary = "Herschel-Bulkley, Papanastasiou-regularised yield term, rate floor on the power law (example plugin)";
  info.formula = "mu_app = K max(gamma_dot, gamma_min)^(n-1) + tau0 (1 - exp(-m gamma_dot)) / gamma_dot; "
                 "ideal: tau = tau0 + K gamma_dot^n";
  info.params = {cf::ParamSpec::number("yield_stress", "Pa", "yield stress tau0").at_least(0),
                 cf::ParamSpec::number("consistency", "Pa.s^n", "consistency K (a plain SI number)").above(0),
                 cf::ParamSpec::number("flow_index", "", "flow index n (< 1 shear-thinning, > 1 shear-thickening)").above(0).at_most(2),
                 cf::ParamSpec::number("regularization_time", "s", "m of the exponential yield regularisation (larger: closer to ideal)").defaults_to(1000).above(0),
                 cf::ParamSpec::number("min_shear_rate", "1/s", "gamma_min: the power-law term is Newtonian below it").defaults_to(1e-3).above(0)};
  cf::Preset demo;
  demo.name = "demo_paste";
  demo.description = "illustrative shear-thinning paste, not a measured material";
  demo.values = {{"yield_stress", 20}, {"consistency", 5}, {"flow_index", 0.6}};
  info.presets = {demo};
  info.make_constitutive = [](const cf::ParamValues& p) {
    return std::make_unique<HerschelBulkley>(p["yield_stress"], p["consistency"], p["flow_index"], p["regularization_time"],
                                             p["min_shear_rate"]);
  };
  registrar.add(std::move(info));
}
