// The algebra of the `linear` contact (linear.cpp) and of `linear_rolling` (the same contact with
// rolling resistance, plugins/contact/linear_rolling/), on one batch. Per contact, with unit normal
// n (i towards j), overlap δ, relative contact velocity v of i:
//     u_n = v·n (> 0 approaching), v_t = v − u_n n
//     F_n = k_n δ + c_n u_n                     (repulsive when positive; `tension: clamp` floors it at 0)
//     ξ  ← ξ rotated into the current tangent plane, then ξ += v_t Δt
//     F_t = −k_s ξ − c_s v_t,  |F_t| ≤ f |F_n|  (on slip ξ = −(F_t + c_s v_t)/k_s)
//     force on i = −F_n n + F_t,  torque_i = a_i × force,  torque_j = a_j × (−force)
// Rolling resistance (EPSD2 of Iwashita & Oda 1998, as in Ai et al. 2011 and LIGGGHTS' epsd2),
// with ω_r = (ω_i − ω_j) less its twist part (ω_r·n) n and R the effective radius:
//     M_r ← M_r rotated into the tangent plane, then M_r −= k_r ω_r Δt,  k_r = k_s R²,
//     |M_r| ≤ μ_r R |F_n|;  torque_i += M_r, torque_j −= M_r (a couple: no force)
#pragma once

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "plugin/plugin_api.hpp"

namespace cf::linear {

struct Params {
  double kn = 0, ks = 0, mu = 0;
  double cn = 0, cs = 0;  // 2 C sqrt(k) of each dashpot: c = cn sqrt(m_eff)
  bool clamp = false;
  double rolling_friction = 0;  // μ_r; read only by the Rolling kernel
};

// Rotates a history vector into the plane normal to n, keeping its length. Selects, not branches
// (a fresh spring has zero length and is left as it is): the contact loop vectorises.
template <int D>
inline void rotate_into_tangent_plane(double (&x)[D], const double (&n)[D]) {
  double xn = 0, x2 = 0;
  for (int a = 0; a < D; ++a) xn += x[a] * n[a], x2 += x[a] * x[a];
  double p2 = 0;
  for (int a = 0; a < D; ++a) x[a] -= xn * n[a], p2 += x[a] * x[a];
  const double s = p2 > 0 ? std::sqrt(x2 / (p2 > 0 ? p2 : 1.0)) : 1.0;
  for (int a = 0; a < D; ++a) x[a] *= s;
}

// State arrays: b.state[0] the shear spring ξ (D components); with Rolling, b.state[1] the rolling
// moment M_r (3 in 3D, 1 about z in 2D). One loop over the contacts, its components unrolled and
// its conditions selects: the compiler vectorises it across contacts (ContactBatch is a structure
// of arrays, component c of contact k at [c * stride + k]).
template <int D, bool Rolling>
void evaluate(const Params& p, const ContactBatch& b) {
  constexpr int S = D == 3 ? 3 : 1;
  // The constants and arrays in locals: the stores below are doubles, which could alias the
  // parameters, and would make the compiler load them again for every contact.
  const double kn = p.kn, ks = p.ks, mu = p.mu, cn = p.cn, cs = p.cs, mu_r = p.rolling_friction, dt = b.dt;
  const bool clamp = p.clamp;
  const std::size_t count = b.n, st = b.stride;
  const double* __restrict normal = b.normal;
  const double* __restrict rel_velocity = b.rel_velocity;
  const double* __restrict overlap = b.overlap;
  const double* __restrict eff_mass = b.eff_mass;
  const double* __restrict arm_i = b.arm_i;
  const double* __restrict arm_j = b.arm_j;
  const double* __restrict rel_omega = b.rel_omega;
  const double* __restrict eff_radius = b.eff_radius;
  double* __restrict xi_all = b.state[0];
  double* __restrict roll_all = Rolling ? b.state[1] : nullptr;
  double* __restrict force = b.force;
  double* __restrict torque_i = b.torque_i;
  double* __restrict torque_j = b.torque_j;
  // The arrays never overlap (ContactBatch); GCC honours __restrict on parameters only, and would
  // otherwise give up on the dozens of run-time alias checks.
#pragma GCC ivdep
  for (std::size_t k = 0; k < count; ++k) {
    double n[D], v[D], xi[D];
    for (int a = 0; a < D; ++a) n[a] = normal[a * st + k], v[a] = rel_velocity[a * st + k], xi[a] = xi_all[a * st + k];
    // Apart: no contact. A bonded pair that has opened reaches every law of its pair (the parallel
    // bond still pulls); the linear spring must not pull with it, and its history goes.
    const bool touching = overlap[k] >= 0;
    const double sm = std::sqrt(eff_mass[k]);
    const double dn = cn * sm, ds = cs * sm;
    double un = 0;
    for (int a = 0; a < D; ++a) un += v[a] * n[a];
    double fn = kn * overlap[k] + dn * un;
    fn = clamp && fn < 0 ? 0.0 : fn;
    rotate_into_tangent_plane<D>(xi, n);
    double ft[D], vt[D], ft2 = 0;
    for (int a = 0; a < D; ++a) {
      vt[a] = v[a] - un * n[a];
      xi[a] += vt[a] * dt;
      ft[a] = -ks * xi[a] - ds * vt[a];
      ft2 += ft[a] * ft[a];
    }
    const double limit = mu * std::abs(fn);
    const bool slip = ft2 > limit * limit;
    const double scale = slip ? limit / std::sqrt(ft2) : 1.0;
    double f[3] = {0, 0, 0};
    for (int a = 0; a < D; ++a) {
      ft[a] *= scale;
      const double xi_slip = ks > 0 ? -(ft[a] + ds * vt[a]) / ks : 0.0;
      xi_all[a * st + k] = touching ? (slip ? xi_slip : xi[a]) : 0.0;
      f[a] = touching ? -fn * n[a] + ft[a] : 0.0;
      force[a * st + k] += f[a];
    }
    double ai[3] = {0, 0, 0}, aj[3] = {0, 0, 0};
    for (int a = 0; a < D; ++a) ai[a] = arm_i[a * st + k], aj[a] = arm_j[a * st + k];
    double ti[S], tj[S];
    if constexpr (D == 3) {
      ti[0] = ai[1] * f[2] - ai[2] * f[1], ti[1] = ai[2] * f[0] - ai[0] * f[2], ti[2] = ai[0] * f[1] - ai[1] * f[0];
      tj[0] = -(aj[1] * f[2] - aj[2] * f[1]), tj[1] = -(aj[2] * f[0] - aj[0] * f[2]), tj[2] = -(aj[0] * f[1] - aj[1] * f[0]);
    } else {
      ti[0] = ai[0] * f[1] - ai[1] * f[0];
      tj[0] = -(aj[0] * f[1] - aj[1] * f[0]);
    }
    if constexpr (Rolling) {
      const double reff = eff_radius[k];
      const double kr = ks * reff * reff, limit_r = mu_r * reff * std::abs(fn);
      double w[S], m[S];
      for (int a = 0; a < S; ++a) w[a] = rel_omega[a * st + k], m[a] = roll_all[a * st + k];
      double m2 = 0;
      if constexpr (D == 3) {
        rotate_into_tangent_plane<3>(m, n);
        const double wn = w[0] * n[0] + w[1] * n[1] + w[2] * n[2];
        for (int a = 0; a < 3; ++a) m[a] -= kr * (w[a] - wn * n[a]) * dt, m2 += m[a] * m[a];
      } else {
        // Discs spin about z, which is always in the tangent plane of an in-plane normal.
        m[0] -= kr * w[0] * dt, m2 = m[0] * m[0];
      }
      const double sr = m2 > limit_r * limit_r ? limit_r / std::sqrt(m2) : 1.0;
      for (int a = 0; a < S; ++a) {
        m[a] = touching ? m[a] * sr : 0.0;
        roll_all[a * st + k] = m[a];
        ti[a] += m[a], tj[a] -= m[a];
      }
    }
    for (int a = 0; a < S; ++a) torque_i[a * st + k] += ti[a], torque_j[a * st + k] += tj[a];
  }
}

// The law of both plugins: `linear` is Law<false>, `linear_rolling` Law<true>.
template <bool Rolling>
class Law final : public ContactLaw {
 public:
  explicit Law(Params p) : p_(p) {}

  ContactStiffness stiffness() const override { return {p_.kn, p_.ks}; }

  void evaluate(const ContactBatch& b) const override {
    if (b.dim == 3) linear::evaluate<3, Rolling>(p_, b);
    else linear::evaluate<2, Rolling>(p_, b);
  }

 private:
  Params p_;
};

// The schema both plugins share (per entity; combined per contact by dem.combine, or given per
// pair under contacts:).
enum Damping { kRatio = 0, kRestitution = 1 };
enum Tension { kAllow = 0, kClamp = 1 };

inline std::vector<ParamSpec> schema() {
  using C = ParamSpec::Combine;
  std::vector<ParamSpec> params = {
      ParamSpec::number("normal_stiffness", "N/m", "k_n, normal spring").above(0).combined_by(C::series),
      ParamSpec::number("shear_stiffness", "N/m", "k_s, shear spring").at_least(0).combined_by(C::series),
      ParamSpec::number("friction", "", "f, Coulomb friction coefficient").at_least(0).combined_by(C::min),
      ParamSpec::number("normal_damping", "", "C_n, critical-damping ratio of the normal dashpot (damping: ratio)").defaults_to(0).at_least(0).at_most(1).combined_by(C::equal),
      ParamSpec::number("shear_damping", "", "C_s, critical-damping ratio of the shear dashpot").defaults_to(0).at_least(0).at_most(1).combined_by(C::equal),
      ParamSpec::number("restitution", "", "e, normal restitution coefficient (damping: restitution)").defaults_to(1).above(0).at_most(1).combined_by(C::equal),
  };
  // Their words in the order of Damping and Tension: the first (kRatio, kAllow) is the default.
  params.push_back(ParamSpec::choice("damping", {"ratio", "restitution"}, "how the normal dashpot is given: a ratio C_n or a restitution e"));
  params.push_back(ParamSpec::choice("tension", {"allow", "clamp"}, "allow: the dashpot may pull at the end of a contact; clamp: F_n >= 0"));
  return params;
}

inline FieldSpec shear_spring_field() {
  return FieldSpec{.name = "shear_spring",
                   .components = FieldSpec::kVector,
                   .output = false,
                   .restart = true,
                   .description = "xi, incremental shear displacement, m"};
}

// The kernel's constants from the schema's values; throws for a restitution given with damping: ratio.
inline Params params_from(const ParamValues& v) {
  double cn = v["normal_damping"];
  if (static_cast<int>(v["damping"]) == kRestitution) {
    const double le = std::log(v["restitution"]);
    cn = -le / std::sqrt(M_PI * M_PI + le * le);
  } else if (v["restitution"] != 1) {
    throw std::invalid_argument("restitution is given but damping is 'ratio'; set damping: restitution to use it");
  }
  Params p;
  p.kn = v["normal_stiffness"], p.ks = v["shear_stiffness"], p.mu = v["friction"];
  p.cn = 2 * cn * std::sqrt(p.kn), p.cs = 2 * v["shear_damping"] * std::sqrt(p.ks);
  p.clamp = static_cast<int>(v["tension"]) == kClamp;
  return p;
}

}  // namespace cf::linear
