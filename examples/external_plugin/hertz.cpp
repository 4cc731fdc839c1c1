// hertz — a contact law built out of tree against an installed cfsim (DEM).
//
// Elastic spheres of one material (Hertz 1882; Mindlin 1949, the no-slip tangential stiffness, as
// in Thornton's and LIGGGHTS' hertz/history without damping). With the effective radius R (the
// engine's eff_radius: r_i r_j / (r_i + r_j), a wall: r_i) and overlap δ:
//     E* = E / (2 (1 − ν²)),  G* = G / (2 (2 − ν)),  G = E / (2 (1 + ν))   (wall: the same material)
//     F_n = (4/3) E* sqrt(R) δ^(3/2)                       (repulsive, no dashpot: restitution 1)
//     ξ ← ξ rotated into the tangent plane, then ξ += v_t Δt
//     F_t = −k_t ξ with k_t = 8 G* sqrt(R δ), |F_t| ≤ μ F_n (on slip ξ = −F_t / k_t)
//     force on i = −F_n n + F_t, torque_i = a_i × force, torque_j = a_j × (−force)
// The critical step uses the stiffness at an overlap of 1 % of `stiffness_radius` (the largest
// particle radius; the contact API gives a law no radii before the run): k_n = 2 E* sqrt(R δ).
//
// Arrays are structures of arrays (component c of contact k at [c * stride + k]); the loop over
// contacts has no branches, so the compiler vectorises it.
// YAML:   grains: {law: hertz, density: 2500, youngs_modulus: 1e7, poisson_ratio: 0.3, friction: 0.5}
#include <cmath>
#include <memory>

#include "plugin/plugin_api.hpp"

namespace {

class Hertz final : public cf::ContactLaw {
 public:
  Hertz(double E, double nu, double mu, double stiffness_radius)
      : e_star_(E / (2 * (1 - nu * nu))), g_star_(E / (2 * (1 + nu)) / (2 * (2 - nu))), mu_(mu), r_ref_(stiffness_radius) {}

  cf::ContactStiffness stiffness() const override {
    const double R = 0.5 * r_ref_, delta = 0.01 * r_ref_;
    return {2 * e_star_ * std::sqrt(R * delta), 8 * g_star_ * std::sqrt(R * delta)};
  }

  void evaluate(const cf::ContactBatch& b) const override {
    if (b.dim == 3) run<3, 3>(b);
    else run<2, 1>(b);
  }

 private:
  template <int D, int S>
  void run(const cf::ContactBatch& b) const {
    const std::size_t st = b.stride;
    const double e = e_star_, g = g_star_, mu = mu_, dt = b.dt;
    double* xi_all = b.state[0];
    for (std::size_t k = 0; k < b.n; ++k) {
      double n[D], v[D], xi[D];
      for (int a = 0; a < D; ++a) n[a] = b.normal[a * st + k], v[a] = b.rel_velocity[a * st + k], xi[a] = xi_all[a * st + k];
      const bool touching = b.overlap[k] > 0;
      const double delta = touching ? b.overlap[k] : 0.0, R = b.eff_radius[k];
      const double root = std::sqrt(R * delta);
      const double fn = 4.0 / 3.0 * e * root * delta, kt = 8 * g * root;
      double un = 0, xn = 0, x2 = 0;
      for (int a = 0; a < D; ++a) un += v[a] * n[a], xn += xi[a] * n[a], x2 += xi[a] * xi[a];
      double p2 = 0;
      for (int a = 0; a < D; ++a) xi[a] -= xn * n[a], p2 += xi[a] * xi[a];
      const double keep = p2 > 0 ? std::sqrt(x2 / (p2 > 0 ? p2 : 1.0)) : 1.0;  // the spring's length
      double ft[D], ft2 = 0;
      for (int a = 0; a < D; ++a) {
        xi[a] = xi[a] * keep + (v[a] - un * n[a]) * dt;
        ft[a] = -kt * xi[a];
        ft2 += ft[a] * ft[a];
      }
      const double limit = mu * fn;
      const bool slip = ft2 > limit * limit;
      const double scale = slip ? limit / std::sqrt(ft2) : 1.0;
      double f[3] = {0, 0, 0};
      for (int a = 0; a < D; ++a) {
        ft[a] *= scale;
        xi_all[a * st + k] = touching ? (slip ? -ft[a] / kt : xi[a]) : 0.0;
        f[a] = touching ? -fn * n[a] + ft[a] : 0.0;
        b.force[a * st + k] += f[a];
      }
      double ai[3] = {0, 0, 0}, aj[3] = {0, 0, 0};
      for (int a = 0; a < D; ++a) ai[a] = b.arm_i[a * st + k], aj[a] = b.arm_j[a * st + k];
      if constexpr (D == 3) {
        b.torque_i[k] += ai[1] * f[2] - ai[2] * f[1], b.torque_i[st + k] += ai[2] * f[0] - ai[0] * f[2];
        b.torque_i[2 * st + k] += ai[0] * f[1] - ai[1] * f[0];
        b.torque_j[k] -= aj[1] * f[2] - aj[2] * f[1], b.torque_j[st + k] -= aj[2] * f[0] - aj[0] * f[2];
        b.torque_j[2 * st + k] -= aj[0] * f[1] - aj[1] * f[0];
      } else {
        b.torque_i[k] += ai[0] * f[1] - ai[1] * f[0];
        b.torque_j[k] -= aj[0] * f[1] - aj[1] * f[0];
      }
    }
  }

  double e_star_, g_star_, mu_, r_ref_;
};

}  // namespace

CF_PLUGIN_ENTRY(registrar) {
  cf::PluginInfo info;
  info.kind = cf::PluginKind::contact;
  info.name = "hertz";
  info.version = "1.0";
  info.summary = "Hertz-Mindlin elastic spheres with Coulomb friction, no damping (example plugin)";
  info.formula = "F_n = 4/3 E* sqrt(R) delta^1.5, k_t = 8 G* sqrt(R delta), |F_t| <= mu F_n; "
                 "E* = E / (2 (1 - nu^2)), G* = G / (2 (2 - nu))";
  info.params = {cf::ParamSpec::number("youngs_modulus", "Pa", "E of the grains").above(0),
                 cf::ParamSpec::number("poisson_ratio", "", "nu of the grains").defaults_to(0.3).at_least(0).below(0.5),
                 cf::ParamSpec::number("friction", "", "mu, Coulomb friction coefficient").at_least(0).combined_by(cf::ParamSpec::Combine::min),
                 cf::ParamSpec::number("stiffness_radius", "m", "largest particle radius: sets the stiffness of the critical time step").above(0)};
  info.fields = {cf::FieldSpec{.name = "shear_spring",
                               .components = cf::FieldSpec::kVector,
                               .output = false,
                               .restart = true,
                               .description = "xi, incremental shear displacement, m"}};
  info.make_contact = [](const cf::ParamValues& p) -> std::unique_ptr<cf::ContactLaw> {
    return std::make_unique<Hertz>(p["youngs_modulus"], p["poisson_ratio"], p["friction"], p["stiffness_radius"]);
  };
  registrar.add(std::move(info));
}
