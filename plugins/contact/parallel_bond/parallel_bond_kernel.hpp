// Parallel bond of Potyondy & Cundall (2004), dissertation (4-3..4-11): a disc of
// elastic springs of radius r̄ = λ min(r_i, r_j) glued across the contact of two particles,
// carrying force and moment in parallel with their linear contact, until it breaks.
//
// Per step, from the motion of particle j relative to particle i over Δt (n the unit normal from
// i to j, V the relative velocity of j at the contact point, Ω = ω_j − ω_i):
//   ΔU_n = (V·n) Δt          (positive when opening)   ΔF_n = −k_n A ΔU_n   (4-3)
//   ΔU_s = (V − (V·n) n) Δt                              ΔF_s = −k_s A ΔU_s   (4-4)
//   Δθ_n = (Ω·n) Δt          (twist)                     ΔM_n = −k_s J Δθ_n   (4-5)
//   Δθ_s = (Ω − (Ω·n) n) Δt  (bending)                   ΔM_s = −k_n I Δθ_s   (4-6)
// F_n is positive in compression. F_s, M_n n and M_s are the loads the bond puts on j; those on i
// are their negatives (the force acts at the contact point; the method adds its lever arms).
// Largest stresses on the bond's rim, beam theory (4-10, 4-11, sign corrected: the source prints +F_n/A):
//   σ = −F_n/A + |M_s| r̄ / I   (tension positive: compression never breaks a bond)
//   τ = |F_s|/A + |M_n| r̄ / J
// The bond breaks when σ ≥ σ_c or τ ≥ τ_c, and then carries nothing, for good: breakage is
// irreversible, a modelling choice (the source only says that "the bond breaks, and the contact
// forces disappear"; re-flocculation is its future work).
//
// Sections: 3D (spheres), a circle: A = π r̄², J = ½ π r̄⁴, I = ¼ π r̄⁴ (4-7..4-9). 2D (discs), the
// PFC2D convention, a rectangle of thickness t (1 m in PFC2D): A = 2 r̄ t, I = (2/3) t r̄³, no twist
// (J = 0: Ω is normal to the plane, so Δθ_n = 0 and the twist term drops out of τ).
//
// k_n, k_s are stiffnesses per unit area (N/m³), σ_c, τ_c strengths (Pa), all SI.
//
// The shear force and bending moment live in the contact plane: when the normal turns, each is
// projected onto the new plane and rescaled to its old length (as LAMMPS does for the shear
// history). A rigid spin of the pair about the normal is not followed (second order in Δt).
//
// Header-only and free of the engine: a contact plugin includes it and nothing else.
#pragma once

#include <array>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace cf::parallel_bond {

using Vec3 = std::array<double, 3>;

inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

struct Section {
  double radius = 0;   // r̄, m
  double area = 0;     // A, m² (2D: m² through the thickness t)
  double polar = 0;    // J, m⁴ (0 in 2D: no twist)
  double inertia = 0;  // I, m⁴
};

// r̄ = λ min(r_i, r_j). Throws on λ ≤ 0 or a radius ≤ 0 (checked once, not in the force loop).
inline double bond_radius(double lambda, double ri, double rj) {
  if (!(lambda > 0)) throw std::invalid_argument("parallel bond: radius multiplier must be > 0");
  if (!(ri > 0) || !(rj > 0)) throw std::invalid_argument("parallel bond: particle radii must be > 0");
  return lambda * std::min(ri, rj);
}

// A circle of radius r̄ (spheres, 3D).
inline Section section_3d(double r) {
  const double pi = std::numbers::pi;
  return {r, pi * r * r, 0.5 * pi * r * r * r * r, 0.25 * pi * r * r * r * r};
}

// A rectangle of half-width r̄ and thickness t (discs, 2D).
inline Section section_2d(double r, double thickness) {
  return {r, 2 * r * thickness, 0.0, 2.0 / 3.0 * thickness * r * r * r};
}

struct Params {
  double kn = 0, ks = 0;            // normal, shear stiffness per area, N/m³
  double sigma_c = 0, tau_c = 0;    // tensile, shear strength, Pa
};

// What one bond remembers between steps (the plugin's per-contact fields).
struct State {
  double fn = 0;    // normal force, N, positive in compression
  Vec3 fs{};        // shear force on j, N, in the contact plane
  double mn = 0;    // twisting moment on j about n, N·m
  Vec3 ms{};        // bending moment on j, N·m, in the contact plane
  bool broken = false;
};

struct Loads {
  Vec3 force_on_i{};   // at the contact point; on j: the negative
  Vec3 moment_on_i{};  // pure couple; on j: the negative
  double sigma = 0;    // Pa, after this step's increments: the breaking values in the step it
  double tau = 0;      // Pa  breaks, 0 on a bond broken before
  bool broke = false;  // broke in this step
};

inline double tensile_stress(const Section& s, const State& b) {
  return -b.fn / s.area + norm(b.ms) * s.radius / s.inertia;
}
inline double shear_stress(const Section& s, const State& b) {
  return norm(b.fs) / s.area + (s.polar > 0 ? std::abs(b.mn) * s.radius / s.polar : 0.0);
}

namespace detail {
// Keeps an in-plane vector in the plane of the (new) normal n, at its length.
inline void project_keep_length(Vec3& v, const Vec3& n) {
  const double before = norm(v);
  if (before == 0) return;
  const double vn = dot(v, n);
  for (int a = 0; a < 3; ++a) v[a] -= vn * n[a];
  const double after = norm(v);
  const double scale = after > 0 ? before / after : 0.0;
  for (int a = 0; a < 3; ++a) v[a] *= scale;
}
}  // namespace detail

// One step of one bond. n: unit normal from i to j; rel_velocity: of j relative to i at the
// contact point; rel_omega: ω_j − ω_i. Never throws (it runs in the force loop).
inline Loads update(const Params& p, const Section& s, State& b, const Vec3& n, const Vec3& rel_velocity,
                    const Vec3& rel_omega, double dt) {
  Loads out;
  if (b.broken) return out;
  detail::project_keep_length(b.fs, n);
  detail::project_keep_length(b.ms, n);

  const double vn = dot(rel_velocity, n), wn = dot(rel_omega, n);
  b.fn -= p.kn * s.area * vn * dt;
  b.mn -= p.ks * s.polar * wn * dt;
  for (int a = 0; a < 3; ++a) {
    b.fs[a] -= p.ks * s.area * (rel_velocity[a] - vn * n[a]) * dt;
    b.ms[a] -= p.kn * s.inertia * (rel_omega[a] - wn * n[a]) * dt;
  }

  out.sigma = tensile_stress(s, b);
  out.tau = shear_stress(s, b);
  if (out.sigma >= p.sigma_c || out.tau >= p.tau_c) {
    b = State{};
    b.broken = true;
    out.broke = true;
    return out;
  }
  for (int a = 0; a < 3; ++a) {
    out.force_on_i[a] = -(b.fn * n[a] + b.fs[a]);
    out.moment_on_i[a] = -(b.mn * n[a] + b.ms[a]);
  }
  return out;
}

}  // namespace cf::parallel_bond
