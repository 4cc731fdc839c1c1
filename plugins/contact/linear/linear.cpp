// linear — Hookean spring–dashpot contact with tangential history and Coulomb slip (SPEC §4).
// Per contact, with unit normal n (i towards j), overlap δ, relative contact velocity v of i:
//     u_n = v·n (> 0 approaching), v_t = v − u_n n
//     F_n = k_n δ + c_n u_n                     (repulsive when positive; `tension: clamp` floors it at 0)
//     ξ  ← ξ rotated into the current tangent plane, then ξ += v_t Δt
//     F_t = −k_s ξ − c_s v_t,  |F_t| ≤ f |F_n|  (on slip ξ = −(F_t + c_s v_t)/k_s)
//     force on i = −F_n n + F_t,  torque_i = a_i × force,  torque_j = a_j × (−force)
// Dashpots c = 2 C sqrt(m_eff k) from critical-damping ratios C_n, C_s (PFC's reading of Table 4.2),
// or C_n from a restitution coefficient e: C_n = −ln e / sqrt(π² + ln² e).
//
// YAML (per entity; combined per contact by dem.combine, or given per pair under contacts:):
//   materials: {grains: {density: 2088, law: linear, normal_stiffness: 500, shear_stiffness: 200,
//                        friction: 0.2, normal_damping: 0.3, shear_damping: 0.1}}
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "plugin/plugin_api.hpp"

namespace {

enum Damping { kRatio = 0, kRestitution = 1 };
enum Tension { kAllow = 0, kClamp = 1 };

class Linear final : public cf::ContactLaw {
 public:
  Linear(double kn, double ks, double friction, double cn, double cs, bool clamp)
      : kn_(kn), ks_(ks), mu_(friction), cn_(2 * cn * std::sqrt(kn)), cs_(2 * cs * std::sqrt(ks)), clamp_(clamp) {}

  cf::ContactStiffness stiffness() const override { return {kn_, ks_}; }

  void evaluate(const cf::ContactBatch& b) const override {
    if (b.dim == 3) run<3>(b);
    else run<2>(b);
  }

 private:
  template <int D>
  void run(const cf::ContactBatch& b) const {
    // The constants and arrays in locals: the stores below are doubles, which could alias the
    // members, and would make the compiler load them again for every contact.
    const double kn = kn_, ks = ks_, mu = mu_, cn = cn_, cs = cs_, dt = b.dt;
    const bool clamp = clamp_;
    const std::size_t count = b.n;
    const double *normal = b.normal, *rel_velocity = b.rel_velocity, *overlap = b.overlap, *eff_mass = b.eff_mass;
    const double *arm_i = b.arm_i, *arm_j = b.arm_j;
    double *xi_all = b.state[0], *force = b.force, *torque_i = b.torque_i, *torque_j = b.torque_j;
    for (std::size_t k = 0; k < count; ++k) {
      const double* n = normal + k * D;
      const double* v = rel_velocity + k * D;
      double* xi = xi_all + k * D;
      // Apart: no contact. A bonded pair that has opened reaches every law of its pair (the
      // parallel bond still pulls); the linear spring must not pull with it.
      if (overlap[k] < 0) {
        for (int a = 0; a < D; ++a) xi[a] = 0;
        continue;
      }
      const double sm = std::sqrt(eff_mass[k]);
      const double dn = cn * sm, ds = cs * sm;
      double un = 0;
      for (int a = 0; a < D; ++a) un += v[a] * n[a];
      double fn = kn * overlap[k] + dn * un;
      if (clamp && fn < 0) fn = 0;
      double vt[D], xn = 0, xi2 = 0;
      for (int a = 0; a < D; ++a) vt[a] = v[a] - un * n[a], xn += xi[a] * n[a], xi2 += xi[a] * xi[a];
      // Rotate the spring into the tangent plane of this step: drop its normal part, keep its length.
      double p2 = 0;
      for (int a = 0; a < D; ++a) xi[a] -= xn * n[a], p2 += xi[a] * xi[a];
      // A select, not a branch (a fresh spring has p2 = 0 and is left as it is): mispredicted
      // branches cost more than the square root.
      const double s = p2 > 0 ? std::sqrt(xi2 / (p2 > 0 ? p2 : 1.0)) : 1.0;
      for (int a = 0; a < D; ++a) xi[a] *= s;
      double ft[D], ft2 = 0;
      for (int a = 0; a < D; ++a) {
        xi[a] += vt[a] * dt;
        ft[a] = -ks * xi[a] - ds * vt[a];
        ft2 += ft[a] * ft[a];
      }
      const double limit = mu * std::abs(fn);
      if (ft2 > limit * limit) {
        const double s = limit / std::sqrt(ft2);
        for (int a = 0; a < D; ++a) {
          ft[a] *= s;
          xi[a] = ks > 0 ? -(ft[a] + ds * vt[a]) / ks : 0;
        }
      }
      double f[3] = {0, 0, 0};
      for (int a = 0; a < D; ++a) f[a] = -fn * n[a] + ft[a], force[k * D + a] += f[a];
      const double* ai = arm_i + k * D;
      const double* aj = arm_j + k * D;
      if constexpr (D == 3) {
        double* ti = torque_i + k * 3;
        double* tj = torque_j + k * 3;
        ti[0] += ai[1] * f[2] - ai[2] * f[1], ti[1] += ai[2] * f[0] - ai[0] * f[2], ti[2] += ai[0] * f[1] - ai[1] * f[0];
        tj[0] -= aj[1] * f[2] - aj[2] * f[1], tj[1] -= aj[2] * f[0] - aj[0] * f[2], tj[2] -= aj[0] * f[1] - aj[1] * f[0];
      } else {
        torque_i[k] += ai[0] * f[1] - ai[1] * f[0];
        torque_j[k] -= aj[0] * f[1] - aj[1] * f[0];
      }
    }
  }

  double kn_, ks_, mu_;
  double cn_, cs_;  // 2 C sqrt(k) of each dashpot: c = cn_ sqrt(m_eff)
  bool clamp_;
};

}  // namespace

CF_PLUGIN_ENTRY(registrar) {
  using C = cf::ParamSpec::Combine;
  cf::PluginInfo info;
  info.kind = cf::PluginKind::contact;
  info.name = "linear";
  info.version = "1.0";
  info.summary = "linear spring-dashpot contact with tangential history and Coulomb slip";
  info.formula =
      "F_n = k_n delta + c_n u_n; F_t = -k_s xi - c_s v_t, |F_t| <= f |F_n|, xi the incremental shear "
      "displacement rotated into the tangent plane; c = 2 C sqrt(m_eff k), or C_n from a restitution e: "
      "C_n = -ln e / sqrt(pi^2 + ln^2 e)";
  const double inf = INFINITY;
  auto param = [](const char* name, const char* unit, const char* what, double def, double min, bool min_incl, double max,
                  C combine) {
    cf::ParamSpec p;
    p.name = name, p.unit = unit, p.description = what, p.default_value = def;
    p.min = min, p.min_inclusive = min_incl, p.max = max, p.combine = combine;
    return p;
  };
  const double required = NAN;
  info.params = {
      param("normal_stiffness", "N/m", "k_n, normal spring", required, 0, false, inf, C::series),
      param("shear_stiffness", "N/m", "k_s, shear spring", required, 0, true, inf, C::series),
      param("friction", "", "f, Coulomb friction coefficient", required, 0, true, inf, C::min),
      param("normal_damping", "", "C_n, critical-damping ratio of the normal dashpot (damping: ratio)", 0, 0, true, 1, C::equal),
      param("shear_damping", "", "C_s, critical-damping ratio of the shear dashpot", 0, 0, true, 1, C::equal),
      param("restitution", "", "e, normal restitution coefficient (damping: restitution)", 1, 0, false, 1, C::equal),
  };
  cf::ParamSpec damping = param("damping", "", "how the normal dashpot is given: a ratio C_n or a restitution e", kRatio, 0,
                                true, 1, C::equal);
  damping.choices = {"ratio", "restitution"};
  cf::ParamSpec tension = param("tension", "", "allow: the dashpot may pull at the end of a contact; clamp: F_n >= 0",
                                kAllow, 0, true, 1, C::equal);
  tension.choices = {"allow", "clamp"};
  info.params.push_back(damping);
  info.params.push_back(tension);
  info.fields = {cf::FieldSpec{.name = "shear_spring",
                               .components = cf::FieldSpec::kVector,
                               .output = false,
                               .restart = true,
                               .description = "xi, incremental shear displacement, m"}};
  info.make_contact = [](const cf::ParamValues& p) -> std::unique_ptr<cf::ContactLaw> {
    double cn = p["normal_damping"];
    if (static_cast<int>(p["damping"]) == kRestitution) {
      const double le = std::log(p["restitution"]);
      cn = -le / std::sqrt(M_PI * M_PI + le * le);
    } else if (p["restitution"] != 1) {
      throw std::invalid_argument("restitution is given but damping is 'ratio'; set damping: restitution to use it");
    }
    return std::make_unique<Linear>(p["normal_stiffness"], p["shear_stiffness"], p["friction"], cn, p["shear_damping"],
                                    static_cast<int>(p["tension"]) == kClamp);
  };
  registrar.add(std::move(info));
}
