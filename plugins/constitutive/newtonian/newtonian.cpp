// newtonian — constant viscosity: tau = mu * gamma_dot.
//
// Parameters: viscosity mu (Pa.s, >= 0; 0 gives an inviscid fluid and skips the viscous pass).
// YAML:   water: {law: newtonian, density: 1000, viscosity: "1 mPa.s"}
#include "plugin/plugin_api.hpp"

namespace {

class Newtonian final : public cf::ConstitutiveLaw {
 public:
  explicit Newtonian(double mu) : mu_(mu) {}
  void evaluate(const cf::ConstitutiveBatch& b) const override {
    for (std::size_t i = 0; i < b.n; ++i) b.mu_app[i] = mu_, b.yielded[i] = 1;
  }
  double max_viscosity() const override { return mu_; }

 private:
  double mu_;
};

}  // namespace

CF_PLUGIN_ENTRY(registrar) {
  cf::PluginInfo info;
  info.kind = cf::PluginKind::constitutive;
  info.name = "newtonian";
  info.version = "1.0";
  info.summary = "Newtonian fluid, constant viscosity";
  info.formula = "tau = mu * gamma_dot; mu_app = mu";
  info.needs_shear_rate = false;
  info.params = {cf::ParamSpec::number("viscosity", "Pa.s", "dynamic viscosity mu").at_least(0)};
  info.make_constitutive = [](const cf::ParamValues& p) { return std::make_unique<Newtonian>(p["viscosity"]); };
  registrar.add(std::move(info));
}
