// repulsive — Monaghan (1994) boundary force (dissertation §5.2.5): on a fluid particle at distance r from a
// boundary particle, per unit mass along the line between them,
//     f = D [(r0/r)^p1 - (r0/r)^p2] / r   for r < r0, else 0.
// Added to the wall's dynamic boundary particles to stop penetration.
//
// YAML:   boundaries: {tank: {law: repulsive, strength: 20, p1: 12, p2: 4}}
#include <cmath>
#include <stdexcept>

#include "plugin/plugin_api.hpp"

namespace {

class Repulsive final : public cf::BoundaryLaw {
 public:
  Repulsive(double D, double r0, double p1, double p2) : D_(D), r0_(r0), p1_(p1), p2_(p2) {
    if (!(p1 > p2)) throw std::invalid_argument("p1 must exceed p2 (the force must repel at short range)");
  }
  void prepare(const cf::BoundaryContext& ctx) override {
    if (D_ == 0) D_ = ctx.gravity * ctx.fluid_height;
    if (r0_ == 0) r0_ = ctx.spacing;
  }
  double range() const override { return r0_; }
  void evaluate(const cf::BoundaryPairBatch& b) const override {
    for (std::size_t k = 0; k < b.n; ++k) {
      const double r = b.distance[k];
      double f = 0;
      if (r < r0_) {
        const double q = r0_ / r;
        f = D_ * (std::pow(q, p1_) - std::pow(q, p2_)) / (r * r);
      }
      for (int a = 0; a < b.dim; ++a) b.accel[k * b.dim + a] = f * b.offset[k * b.dim + a];
    }
  }

 private:
  double D_, r0_, p1_, p2_;
};

}  // namespace

CF_PLUGIN_ENTRY(registrar) {
  cf::PluginInfo info;
  info.kind = cf::PluginKind::boundary;
  info.name = "repulsive";
  info.version = "1.0";
  info.summary = "Monaghan (1994) repulsive force from boundary particles";
  info.formula = "f = D [(r0/r)^p1 - (r0/r)^p2] / r along the pair, for r < r0";
  info.params = {cf::ParamSpec::number("strength", "m^2/s^2", "D; 0: g times the fluid height").defaults_to(0).at_least(0),
                 cf::ParamSpec::number("cutoff", "m", "r0; 0: the initial particle spacing").defaults_to(0).at_least(0),
                 cf::ParamSpec::number("p1", "", "short-range exponent").defaults_to(12).above(0), cf::ParamSpec::number("p2", "", "long-range exponent").defaults_to(4).above(0)};
  info.make_boundary = [](const cf::ParamValues& p) {
    return std::make_unique<Repulsive>(p["strength"], p["cutoff"], p["p1"], p["p2"]);
  };
  registrar.add(std::move(info));
}
