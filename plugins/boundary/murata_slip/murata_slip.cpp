// murata_slip — Murata's visco-plastic slip resistance at a wall (dissertation §5.2.5, 5-13):
//     τ_s = η_s |u_s| + τ_sy      (slip, wall shear stress above τ_sy)
//     u_s = 0                     (stick, below τ_sy)
// u_s: the fluid's slip velocity relative to the wall, tangential. η_s is a stress per velocity
// (Pa·s/m): either given as such (`slip_viscosity`), or as a slip layer's plastic viscosity over its
// thickness, η_s = η_layer / δ (`layer_viscosity` in Pa·s, `layer_thickness`; Table 5.1 prints η_s in
// Pa·s and calls it a plastic viscosity, which the layer reading takes literally; README). The two
// add. The stick branch is regularised (Bercovier–Engelman, as the `bingham` law):
//     τ_s(u) = η_s u + τ_sy u / sqrt(u² + ε²),   ε = stick_velocity,
// continuous and monotone, ≈ Murata's law for u ≫ ε, a creep u ≈ ε τ/sqrt(τ_sy² − τ²) below τ_sy.
//
// Acts on the wall-adjacent fluid particles (BoundaryParticleBatch), as a traction on their
// wall-facing area Δx^(d−1), against the tangential velocity relative to the wall:
//     a = −w(s) τ Δx^(d−1) / m · t̂.
// Wall-adjacent: the particle's distance s to the wall surface is below Δx, the thickness of one
// particle layer, so one layer of particles tiles the wall with one area each. The weight w is 1
// for s ≤ 0.75 Δx and falls linearly to 0 at 1.25 Δx, so the force is continuous in space while a
// layered lattice (s = Δx/2, 3Δx/2, ...) still counts its first layer exactly once.
// The slip velocity is the fluid's velocity AT the wall: the particle's velocity v_t minus the
// shear across the fluid between the wall and the particle, u = v_t − s' τ/μ (s' = max(s, Δx/4),
// the no-slip mirror's cap; μ the particle's μ_app), so τ solves τ = τ_s(v_t − s' τ/μ). Without it
// the law would be applied Δx/2 inside the fluid, a first-order error in u_s. The same term keeps
// the stick branch as stiff as a no-slip wall and no stiffer (slope ≤ μ/s'), which the explicit
// viscous time-step limit integrates. With implicit viscosity the engine integrates the traction
// implicitly (BoundaryContext::implicit_traction), so the law is used as it is. Without viscosity
// the slope is capped at k = ρ Δx / (2 Δt_max): τ ≤ k v_t, the stiffest the explicit
// predictor–corrector integrates without overshoot (the traction is then an explicit force).
//
// YAML:   boundaries: {channel: {law: murata_slip, preset: mortar_no6}}
//         boundaries: {plates: {law: murata_slip, yield_stress: 1.5, slip_viscosity: 40}}
//         boundaries: {plates: {law: murata_slip, yield_stress: 1.5, layer_viscosity: 40, layer_thickness: 1 mm}}
// A murata_slip wall is free slip in the viscous sums (PluginInfo::replaces_wall_viscosity).
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "plugin/plugin_api.hpp"

namespace {

class MurataSlip final : public cf::BoundaryLaw {
 public:
  MurataSlip(double tau_sy, double eta_s, double eps) : tau_sy_(tau_sy), eta_s_(eta_s), eps_(eps) {}
  void prepare(const cf::BoundaryContext& ctx) override {
    dx_ = ctx.spacing;
    area_ = ctx.dim == 2 ? dx_ : dx_ * dx_;
    k_max_ = ctx.fluid_density * dx_ / (2 * ctx.max_time_step);
    viscous_limit_ = ctx.explicit_viscosity || ctx.implicit_traction;
  }
  cf::BoundaryInput input() const override { return cf::BoundaryInput::particles; }
  double range() const override { return 1.25 * dx_; }

  // τ_s(u), the regularised Murata law.
  double traction(double u) const { return eta_s_ * u + tau_sy_ * u / std::sqrt(u * u + eps_ * eps_); }

  // Wall shear stress of a particle moving at v (≥ 0) tangentially, at s from the wall, viscosity mu.
  double wall_stress(double v, double s, double mu) const {
    if (v == 0) return 0;
    const double tau = mu > 0 ? extrapolated_stress(v, s, mu) : traction(v);
    return mu > 0 && viscous_limit_ ? tau : std::min(tau, k_max_ * v);
  }
  // τ = τ_s(v − r τ), r = max(s, Δx/4)/μ: the law at the wall, below a sheared fluid layer.
  double extrapolated_stress(double v, double s, double mu) const {
    const double r = std::max(s, 0.25 * dx_) / mu;  // u = v − r τ
    // g(u) = u + r τ_s(u) − v rises from −v at u = 0 to r τ_s(v) ≥ 0 at u = v: safeguarded Newton.
    double lo = 0, hi = v, u = v / (1 + r * (eta_s_ + tau_sy_ / eps_));  // the root of the linearised law
    for (int it = 0; it < 100; ++it) {
      const double q = std::sqrt(u * u + eps_ * eps_);
      const double g = u + r * traction(u) - v;
      if (g > 0) hi = u;
      else lo = u;
      if (std::abs(g) <= 1e-15 * v || hi - lo <= 1e-15 * v) break;
      const double slope = 1 + r * (eta_s_ + tau_sy_ * eps_ * eps_ / (q * q * q));
      double next = u - g / slope;
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      u = next;
    }
    return (v - u) / r;
  }

  void evaluate_particles(const cf::BoundaryParticleBatch& b) const override {
    const int D = b.dim;
    for (std::size_t k = 0; k < b.n; ++k) {
      double* a = b.accel + k * D;
      const double* n = b.wall_normal + k * D;
      const double* v = b.rel_velocity + k * D;
      double vn = 0;
      for (int c = 0; c < D; ++c) vn += v[c] * n[c];
      double vt[3] = {0, 0, 0}, speed2 = 0;
      for (int c = 0; c < D; ++c) vt[c] = v[c] - vn * n[c], speed2 += vt[c] * vt[c];
      const double s = b.wall_distance[k];
      const double w = std::clamp((1.25 * dx_ - s) / (0.5 * dx_), 0.0, 1.0);
      const double speed = std::sqrt(speed2);
      const double mu = b.viscosity ? b.viscosity[k] : 0.0;
      const double f = speed > 0 ? w * wall_stress(speed, s, mu) * area_ / (b.mass[k] * speed) : 0.0;
      for (int c = 0; c < D; ++c) a[c] = -f * vt[c];
    }
  }

 private:
  double tau_sy_, eta_s_, eps_;
  double dx_ = 0, area_ = 0, k_max_ = 0;
  // explicit viscosity: the step already bounds a stress ∝ μ; implicit: the solve integrates it
  bool viscous_limit_ = false;
};

}  // namespace

CF_PLUGIN_ENTRY(registrar) {
  cf::PluginInfo info;
  info.kind = cf::PluginKind::boundary;
  info.name = "murata_slip";
  info.version = "1.0";
  info.summary = "Murata's visco-plastic wall slip resistance (dissertation 5-13), per wall";
  info.formula =
      "tau_s = eta_s |u_s| + tau_sy on slip (stick below tau_sy), regularised tau_s = eta_s u + tau_sy u / sqrt(u^2 + eps^2), "
      "eta_s = slip_viscosity + layer_viscosity / layer_thickness; "
      "traction times dx^(d-1) on the fluid particles within dx of the wall surface (weight 1 to 0.75 dx, 0 from 1.25 dx), "
      "against their tangential velocity; u_s = v_t - max(s, dx/4) tau / mu_app, the velocity at the wall";
  info.params = {cf::ParamSpec::number("yield_stress", "Pa", "tau_sy, slip yield stress").at_least(0),
                 cf::ParamSpec::number("slip_viscosity", "Pa.s/m", "eta_s, slip viscosity (stress per slip velocity)").defaults_to(0).at_least(0),
                 cf::ParamSpec::number("layer_viscosity", "Pa.s", "plastic viscosity of a slip layer: adds layer_viscosity / layer_thickness to eta_s")
                     .defaults_to(0)
                     .at_least(0),
                 cf::ParamSpec::number("layer_thickness", "m", "thickness of that slip layer").defaults_to(0.002).above(0),
                 cf::ParamSpec::number("stick_velocity", "m/s", "eps, creep velocity scale of the regularised stick branch").defaults_to(1e-6).above(0)};
  // Table 5.1, its η_s read two ways (README): as a stress per velocity (Pa·s/m; the default), and
  // as printed, a slip layer's plastic viscosity in Pa·s over layer_thickness (default 2 mm) (`_layer`).
  info.presets = {
      {"mortar_no5", "Table 5.1, mortar No.5 (W/C 0.40), eta_s read as Pa.s/m", {{"yield_stress", 2.0}, {"slip_viscosity", 100}}},
      {"mortar_no6", "Table 5.1, mortar No.6 (W/C 0.45), eta_s read as Pa.s/m", {{"yield_stress", 1.0}, {"slip_viscosity", 40}}},
      {"mortar_no7", "Table 5.1, mortar No.7 (W/C 0.55), eta_s read as Pa.s/m", {{"yield_stress", 0.2}, {"slip_viscosity", 5}}},
      {"mortar_no5_layer", "Table 5.1, mortar No.5, eta_s as the slip layer's viscosity (Pa.s)", {{"yield_stress", 2.0}, {"layer_viscosity", 100}}},
      {"mortar_no6_layer", "Table 5.1, mortar No.6, eta_s as the slip layer's viscosity (Pa.s)", {{"yield_stress", 1.0}, {"layer_viscosity", 40}}},
      {"mortar_no7_layer", "Table 5.1, mortar No.7, eta_s as the slip layer's viscosity (Pa.s)", {{"yield_stress", 0.2}, {"layer_viscosity", 5}}},
  };
  info.replaces_wall_viscosity = true;
  info.make_boundary = [](const cf::ParamValues& p) {
    return std::make_unique<MurataSlip>(p["yield_stress"], p["slip_viscosity"] + p["layer_viscosity"] / p["layer_thickness"],
                                        p["stick_velocity"]);
  };
  registrar.add(std::move(info));
}
