// cfsim conformance kit for contact-law plugins (DEM; GoogleTest, header-only). Installed as
// <prefix>/include/cfsim/testing/contact_conformance.hpp beside conformance.hpp (constitutive laws).
//
// Use it from ONE .cpp file of a test program linked with GTest::gtest_main and -ldl (other files
// may include it after #define CFSIM_CONTACT_CONFORMANCE_NO_SUITE, for the check functions alone):
//
//   #include "testing/contact_conformance.hpp"
//   INSTANTIATE_TEST_SUITE_P(MyLaws, ContactLawConformance,
//       ::testing::Values(cf::conformance::ContactCase{.plugin = "hertz", .params = {{"youngs_modulus", 1e7}},
//                                                      .restitution = 1}),
//       cf::conformance::contact_case_name);
//
// A case names a contact plugin (loaded as the constitutive kit does: ContactCase::dirs, then
// $CFSIM_PLUGIN_PATH, then CFSIM_PLUGIN_DIR) and the SI values to test it with. The checks run the
// law on two equal spheres (radius, density of the case) through a small two-body engine that keeps
// the engine's contract: the state is zeroed when a contact starts (`fresh`), a contact apart
// reaches the law only while bonded, velocity Verlet with the law's forces and torques.
//
// The checks (the names PluginInfo::conformance_exemptions may list):
//   action_reaction  the contact seen from j (normal, velocities and arms swapped, odd state negated)
//                    gives −force and the torques swapped, at every step of an oblique spinning impact
//   moment_balance   torque_i + torque_j = (a_i − a_j) × force: the pair's angular momentum is kept
//   restitution      a head-on impact rebounds at the case's `restitution` (within 1 %); skipped
//                    when the case gives none
//   apart_inert      a contact apart (overlap < 0) exerts nothing unless the law bonded it: a
//                    non-bonding law passed a bonded contact apart (a parallel bond's pair), or any
//                    law passed an unbonded one, writes zero force and torque
//   history_cleared  a contact that ends and starts again gives the force of a first contact: the
//                    law keeps no history outside its declared state fields
//   bond_strength    a bonding law (bond_gap() >= 0): a bonded pair pulled open slowly breaks at the
//                    case's `bond_breaking_force` (within 1 %), pulls with nothing afterwards and
//                    never bonds again; skipped for a law that makes no bonds
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "plugin/plugin_api.hpp"
#include "testing/plugin_loading.hpp"

namespace cf::conformance {

inline const std::vector<std::string>& contact_check_names() {
  static const std::vector<std::string> names = {"action_reaction", "moment_balance",  "restitution",
                                                 "apart_inert",     "history_cleared", "bond_strength"};
  return names;
}

// One contact law under test.
struct ContactCase {
  std::string plugin;                    // contact plugin name
  std::map<std::string, double> params;  // SI values; undeclared names are an error
  std::string label;                     // test-name suffix (default: the plugin name)
  std::vector<std::string> dirs;         // searched first for cfplugin_contact_<plugin>.so
  double restitution = std::numeric_limits<double>::quiet_NaN();          // of a head-on impact
  double bond_breaking_force = std::numeric_limits<double>::quiet_NaN();  // N, in pure tension
  double radius = 1e-3;                  // of the two test spheres, m
  double density = 2500;                 // kg/m^3
  double impact_speed = 0.1;             // relative speed of the impacts, m/s
  std::function<PluginInfo()> in_process;  // instead of a library (tests of the kit itself)
};

inline std::string contact_case_name(const ::testing::TestParamInfo<ContactCase>& info) {
  return detail::test_name(info.param.label, info.param.plugin);
}

inline void PrintTo(const ContactCase& c, std::ostream* os) {
  *os << c.plugin;
  for (const auto& [k, v] : c.params) *os << " " << k << "=" << v;
}

using LoadedContactLaw = Loaded<ContactLaw>;

inline LoadedContactLaw load_contact(const ContactCase& c) {
  return detail::load_law<ContactLaw>(
      PluginKind::contact, c, [](const PluginInfo& i) -> const auto& { return i.make_contact; },
      [&c](const PluginInfo& i) {
        return i.contact_role == ContactRole::force ? std::string()
                                                     : "'" + c.plugin + "' is a rigid link, never evaluated: nothing to check";
      });
}

using V3 = std::array<double, 3>;
inline V3 cross(const V3& a, const V3& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
inline double norm3(const V3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

// The inputs and outputs of one contact, as a batch of one (3D).
struct OneContact {
  V3 normal{}, rel_velocity{}, rel_omega{}, arm_i{}, arm_j{};
  double overlap = 0, eff_mass = 0, eff_radius = 0, min_radius = 0;
  std::uint8_t fresh = 0, bonded = 0;
  V3 force{}, torque_i{}, torque_j{};
};

// The law's per-contact state of one contact: a vector per declared field (3 components for
// kVector and kSpin), and whether each is odd (negated when the pair is seen from j).
struct ContactState {
  std::vector<std::vector<double>> fields;
  std::vector<bool> odd;
  explicit ContactState(const PluginInfo& info) {
    for (const auto& f : info.fields) {
      const bool vec = f.components == FieldSpec::kVector || f.components == FieldSpec::kSpin;
      fields.emplace_back(vec ? 3 : static_cast<std::size_t>(f.components), 0.0);
      odd.push_back(vec);
    }
  }
  void clear() {
    for (auto& f : fields) std::fill(f.begin(), f.end(), 0.0);
  }
  ContactState swapped() const {
    ContactState s = *this;
    for (std::size_t f = 0; f < fields.size(); ++f)
      if (odd[f])
        for (double& x : s.fields[f]) x = -x;
    return s;
  }
};

// One call of the law on the contact c with state s (both updated).
inline void evaluate_one(const ContactLaw& law, OneContact& c, ContactState& s, double dt) {
  std::vector<double*> ptr;
  for (auto& f : s.fields) ptr.push_back(f.data());
  c.force = c.torque_i = c.torque_j = V3{0, 0, 0};
  ContactBatch b;
  b.dim = 3, b.spin = 3, b.n = 1, b.stride = 1, b.pair = ContactPair::particle_particle, b.dt = dt;
  b.normal = c.normal.data(), b.overlap = &c.overlap, b.rel_velocity = c.rel_velocity.data(), b.rel_omega = c.rel_omega.data();
  b.arm_i = c.arm_i.data(), b.arm_j = c.arm_j.data(), b.eff_mass = &c.eff_mass, b.eff_radius = &c.eff_radius;
  b.min_radius = &c.min_radius, b.fresh = &c.fresh, b.bonded = &c.bonded, b.state = ptr.data();
  b.force = c.force.data(), b.torque_i = c.torque_i.data(), b.torque_j = c.torque_j.data();
  law.evaluate(b);
}

// The same contact seen from j: i and j swap.
inline OneContact seen_from_j(const OneContact& c) {
  OneContact o = c;
  for (int a = 0; a < 3; ++a)
    o.normal[a] = -c.normal[a], o.rel_velocity[a] = -c.rel_velocity[a], o.rel_omega[a] = -c.rel_omega[a];
  o.arm_i = c.arm_j, o.arm_j = c.arm_i;
  return o;
}

// Two equal spheres and their contact, kept as the engine keeps it.
class TwoSpheres {
 public:
  TwoSpheres(const LoadedContactLaw& L, const ContactCase& c)
      : law_(L.law.get()), r_(c.radius), m_(c.density * 4.0 / 3.0 * std::numbers::pi * r_ * r_ * r_), state_(L.info) {}
  V3 x[2]{}, v[2]{}, w[2]{};
  // A contact step: the engine's geometry, the law, the forces of the step (f, t of each sphere).
  // `on_contact` sees the contact after the law (for the checks). Returns whether it was evaluated.
  bool forces(double dt, const std::function<void(const OneContact&, const ContactState& before)>& on_contact = {}) {
    f_[0] = f_[1] = t_[0] = t_[1] = V3{0, 0, 0};
    V3 d{};
    for (int a = 0; a < 3; ++a) d[a] = x[1][a] - x[0][a];
    const double dist = norm3(d);
    OneContact c;
    c.overlap = 2 * r_ - dist;
    if (c.overlap < 0 && !bonded_) {
      in_contact_ = false;
      return false;
    }
    c.fresh = !in_contact_;
    if (c.fresh) state_.clear();
    in_contact_ = true;
    const double l = r_ - 0.5 * c.overlap;
    for (int a = 0; a < 3; ++a) c.normal[a] = d[a] / dist, c.arm_i[a] = l * c.normal[a], c.arm_j[a] = -l * c.normal[a];
    const V3 vi = cross(w[0], c.arm_i), vj = cross(w[1], c.arm_j);
    for (int a = 0; a < 3; ++a) c.rel_velocity[a] = v[0][a] + vi[a] - v[1][a] - vj[a], c.rel_omega[a] = w[0][a] - w[1][a];
    c.eff_mass = 0.5 * m_, c.eff_radius = 0.5 * r_, c.min_radius = r_, c.bonded = bonded_;
    const ContactState before = state_;
    evaluate_one(*law_, c, state_, dt);
    bonded_ = c.bonded;
    for (int a = 0; a < 3; ++a) f_[0][a] = c.force[a], f_[1][a] = -c.force[a], t_[0][a] = c.torque_i[a], t_[1][a] = c.torque_j[a];
    if (on_contact) on_contact(c, before);
    return true;
  }
  // Velocity Verlet, as the engine steps.
  void step(double dt, const std::function<void(const OneContact&, const ContactState&)>& on_contact = {}) {
    const double I = 0.4 * m_ * r_ * r_;
    for (int p = 0; p < 2; ++p)
      for (int a = 0; a < 3; ++a) v[p][a] += 0.5 * dt * f_[p][a] / m_, x[p][a] += dt * v[p][a], w[p][a] += 0.5 * dt * t_[p][a] / I;
    forces(dt, on_contact);
    for (int p = 0; p < 2; ++p)
      for (int a = 0; a < 3; ++a) v[p][a] += 0.5 * dt * f_[p][a] / m_, w[p][a] += 0.5 * dt * t_[p][a] / I;
  }
  void bond() { bonded_ = 1, in_contact_ = false; }
  bool bonded() const { return bonded_ != 0; }
  double mass() const { return m_; }
  double radius() const { return r_; }

 private:
  const ContactLaw* law_;
  double r_, m_;
  ContactState state_;
  std::uint8_t bonded_ = 0;
  bool in_contact_ = false;
  V3 f_[2]{}, t_[2]{};
};

// A step that resolves the law's stiffest contact: 1/200 of pi sqrt(m_eff / k_n).
inline double contact_step(const LoadedContactLaw& L, const TwoSpheres& s) {
  const double k = std::max(L.law->stiffness().normal, 1e-300);
  return std::numbers::pi * std::sqrt(0.5 * s.mass() / k) / 200;
}

// An oblique impact with spin: the spheres meet off-centre, turning, and part again. For a bonding
// law they start touching and bonded (as the engine's bond pass leaves them), and the same motion
// loads the bond until it breaks or the pair stops.
inline void oblique_impact(TwoSpheres& s, const ContactCase& c, bool bonding) {
  const double r = c.radius, u = c.impact_speed;
  s.x[0] = {0, 0, 0}, s.x[1] = {2.05 * r, 0.6 * r, 0.1 * r};
  if (bonding) {
    const double len = norm3(s.x[1]);
    for (double& x : s.x[1]) x *= 2 * r / len;
    s.bond();
  }
  s.v[0] = {0.5 * u, 0.1 * u, 0}, s.v[1] = {-0.5 * u, -0.1 * u, 0.05 * u};
  s.w[0] = {0.3 * u / r, -0.2 * u / r, 0.5 * u / r}, s.w[1] = {-0.1 * u / r, 0.4 * u / r, 0.2 * u / r};
}

// ---- the checks, usable on their own ---------------------------------------------------------

inline ::testing::AssertionResult check_action_reaction(const LoadedContactLaw& L, const ContactCase& c) {
  TwoSpheres s(L, c);
  oblique_impact(s, c, L.law->bond_gap() >= 0);
  const double dt = contact_step(L, s);
  bool fresh_seen = false, failed = false;
  int steps = 0;
  std::string why;
  double fmax = 0;
  for (int k = 0; k < 20000 && !failed; ++k) {
    bool touched = false;
    s.step(dt, [&](const OneContact& ci, const ContactState& before) {
      touched = true;
      fresh_seen |= ci.fresh != 0;
      OneContact cj = seen_from_j(ci);
      ContactState sj = before.swapped();
      evaluate_one(*L.law, cj, sj, dt);
      fmax = std::max(fmax, norm3(ci.force));
      const double tol = 1e-9 * (fmax + 1e-300), ttol = tol * c.radius;
      for (int a = 0; a < 3 && !failed; ++a)
        if (std::abs(cj.force[a] + ci.force[a]) > tol || std::abs(cj.torque_i[a] - ci.torque_j[a]) > ttol ||
            std::abs(cj.torque_j[a] - ci.torque_i[a]) > ttol) {
          failed = true;
          why = "step " + std::to_string(k) + ": seen from j the force is (" + std::to_string(cj.force[0]) + ", " +
                std::to_string(cj.force[1]) + ", " + std::to_string(cj.force[2]) + ") N against -(" + std::to_string(ci.force[0]) +
                ", " + std::to_string(ci.force[1]) + ", " + std::to_string(ci.force[2]) + ") N, or its torques do not swap";
        }
      ++steps;
    });
    if (fresh_seen && !touched) break;
  }
  if (!fresh_seen) return ::testing::AssertionFailure() << "the impact never made a contact";
  if (failed) return ::testing::AssertionFailure() << why;
  return ::testing::AssertionSuccess() << steps << " contact steps";
}

inline ::testing::AssertionResult check_moment_balance(const LoadedContactLaw& L, const ContactCase& c) {
  TwoSpheres s(L, c);
  oblique_impact(s, c, L.law->bond_gap() >= 0);
  const double dt = contact_step(L, s);
  bool seen = false;
  double worst = 0;
  for (int k = 0; k < 20000; ++k) {
    bool touched = false;
    s.step(dt, [&](const OneContact& ci, const ContactState&) {
      touched = seen = true;
      V3 lever{};
      for (int a = 0; a < 3; ++a) lever[a] = ci.arm_i[a] - ci.arm_j[a];
      const V3 m = cross(lever, ci.force);
      const double scale = norm3(ci.force) * norm3(lever) + norm3(ci.torque_i) + norm3(ci.torque_j) + 1e-300;
      for (int a = 0; a < 3; ++a) worst = std::max(worst, std::abs(ci.torque_i[a] + ci.torque_j[a] - m[a]) / scale);
    });
    if (seen && !touched) break;
  }
  if (!seen) return ::testing::AssertionFailure() << "the impact never made a contact";
  if (worst > 1e-10)
    return ::testing::AssertionFailure() << "torque_i + torque_j differs from (a_i - a_j) x force by " << worst
                                         << " of the moments: the pair's angular momentum is not kept";
  return ::testing::AssertionSuccess();
}

// The rebound of a head-on impact: relative speed after over before.
inline double head_on_restitution(const LoadedContactLaw& L, const ContactCase& c) {
  TwoSpheres s(L, c);
  const double u = c.impact_speed, r = c.radius;
  s.x[0] = {0, 0, 0}, s.x[1] = {2 * r + 1e-9 * r, 0, 0};
  s.v[0] = {0.5 * u, 0, 0}, s.v[1] = {-0.5 * u, 0, 0};
  const double dt = contact_step(L, s) / 5;
  bool seen = false;
  for (int k = 0; k < 2000000; ++k) {
    bool touched = false;
    s.step(dt, [&](const OneContact&, const ContactState&) { touched = seen = true; });
    if (seen && !touched) return (s.v[1][0] - s.v[0][0]) / u;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

inline ::testing::AssertionResult check_restitution(const LoadedContactLaw& L, const ContactCase& c) {
  const double e = head_on_restitution(L, c);
  if (!(std::abs(e - c.restitution) <= 0.01 * c.restitution + 1e-3))
    return ::testing::AssertionFailure() << "a head-on impact at " << c.impact_speed << " m/s rebounds at e = " << e
                                         << ", the case expects " << c.restitution << " (1 %)";
  return ::testing::AssertionSuccess() << "e = " << e;
}

inline ::testing::AssertionResult check_apart_inert(const LoadedContactLaw& L, const ContactCase& c) {
  const bool bonding = L.law->bond_gap() >= 0;
  // Apart by a tenth of the radius, moving and turning: bonded for a law that never bonds (the flag
  // another law of the pair set), unbonded for one that does.
  for (double gap : {1e-6, 0.1}) {
    OneContact k;
    k.overlap = -gap * c.radius;
    const double l = c.radius - 0.5 * k.overlap;
    k.normal = {0.6, 0.8, 0}, k.arm_i = {0.6 * l, 0.8 * l, 0}, k.arm_j = {-0.6 * l, -0.8 * l, 0};
    k.rel_velocity = {0.3 * c.impact_speed, -0.1 * c.impact_speed, 0.2 * c.impact_speed};
    k.rel_omega = {1, -2, 3};
    const double m = c.density * 4.0 / 3.0 * std::numbers::pi * std::pow(c.radius, 3);
    k.eff_mass = 0.5 * m, k.eff_radius = 0.5 * c.radius, k.min_radius = c.radius, k.bonded = bonding ? 0 : 1;
    ContactState st(L.info);
    evaluate_one(*L.law, k, st, 1e-6);
    for (int a = 0; a < 3; ++a)
      if (k.force[a] != 0 || k.torque_i[a] != 0 || k.torque_j[a] != 0)
        return ::testing::AssertionFailure() << "a contact " << gap << " r apart, " << (bonding ? "unbonded" : "bonded by another law")
                                             << ", got force component " << k.force[a] << " N, torques " << k.torque_i[a]
                                             << ", " << k.torque_j[a] << " N m: it must exert nothing";
    if (!bonding && k.bonded != 1) return ::testing::AssertionFailure() << "a law that makes no bonds cleared another law's bond";
  }
  return ::testing::AssertionSuccess();
}

inline ::testing::AssertionResult check_history_cleared(const LoadedContactLaw& L, const ContactCase& c) {
  // The first step of the oblique impact on a brand-new law, and the same first step after the law
  // has carried the whole impact and the pair came round for a second one.
  auto first_force = [&](std::shared_ptr<ContactLaw> law, int impacts) {
    LoadedContactLaw with = L;
    with.law = std::move(law);
    TwoSpheres s(with, c);
    const double dt = contact_step(L, s);
    OneContact first;
    for (int n = 0; n < impacts; ++n) {
      oblique_impact(s, c, L.law->bond_gap() >= 0);
      bool seen = false, got = false;
      for (int k = 0; k < 20000; ++k) {
        bool touched = false;
        s.step(dt, [&](const OneContact& ci, const ContactState&) {
          touched = seen = true;
          if (ci.fresh && !got) first = ci, got = true;
        });
        if (seen && !touched) break;
      }
    }
    return first;
  };
  const OneContact once = first_force(L.info.make_contact(L.values), 1), again = first_force(L.law, 2);
  for (int a = 0; a < 3; ++a)
    if (once.force[a] != again.force[a] || once.torque_i[a] != again.torque_i[a])
      return ::testing::AssertionFailure() << "the first step of a contact gives force component " << again.force[a]
                                           << " N after an earlier contact, " << once.force[a]
                                           << " N on a new law: the law keeps history outside its state fields";
  return ::testing::AssertionSuccess();
}

inline ::testing::AssertionResult check_bond_strength(const LoadedContactLaw& L, const ContactCase& c) {
  TwoSpheres s(L, c);
  const double r = c.radius;
  s.x[0] = {0, 0, 0}, s.x[1] = {2 * r, 0, 0};
  s.bond();
  // Pulled open at a prescribed slow rate (no dynamics): each step opens the bond by 1e-4 of the
  // opening at which its stiffness would reach the breaking force.
  const double k = std::max(L.law->stiffness().normal, 1e-300), opening = c.bond_breaking_force / k, dt = 1e-6;
  const double u = 1e-4 * opening / dt;
  s.v[0] = {-0.5 * u, 0, 0}, s.v[1] = {0.5 * u, 0, 0};
  double peak = 0;
  int steps = 0;
  for (; steps < 10000000 && s.bonded(); ++steps) {
    for (int a = 0; a < 3; ++a) s.x[0][a] += dt * s.v[0][a], s.x[1][a] += dt * s.v[1][a];
    // The pull on i, towards j.
    s.forces(dt, [&](const OneContact& ci, const ContactState&) {
      peak = std::max(peak, ci.force[0] * ci.normal[0] + ci.force[1] * ci.normal[1] + ci.force[2] * ci.normal[2]);
    });
  }
  if (s.bonded()) return ::testing::AssertionFailure() << "the bond did not break after " << steps << " steps of opening";
  if (!(std::abs(peak - c.bond_breaking_force) <= 0.01 * c.bond_breaking_force))
    return ::testing::AssertionFailure() << "the bond broke at a pull of " << peak << " N, the case expects "
                                         << c.bond_breaking_force << " N (1 %)";
  // Broken for good: apart, the pair reaches the law no more; pushed back into contact it meets the
  // law as a fresh, unbonded contact.
  s.x[1] = {2 * r - 1e-3 * r, 0, 0};
  bool rebonded = false;
  s.forces(dt, [&](const OneContact& ci, const ContactState&) { rebonded = ci.bonded != 0; });
  if (rebonded) return ::testing::AssertionFailure() << "a broken bond came back";
  return ::testing::AssertionSuccess() << "broke at " << peak << " N";
}

}  // namespace cf::conformance

#ifndef CFSIM_CONTACT_CONFORMANCE_NO_SUITE

class ContactLawConformance : public ::testing::TestWithParam<cf::conformance::ContactCase> {
 protected:
  void SetUp() override {
    law_ = cf::conformance::load_contact(GetParam());
    ASSERT_TRUE(law_.ok()) << law_.error;
  }
  cf::conformance::LoadedContactLaw law_;
};

#define CFSIM_CONTACT_SKIP_IF_EXEMPT(check)                                                                    \
  if (auto why_ = cf::conformance::exemption(law_.info, check))                                                \
    GTEST_SKIP() << "'" << law_.info.name << "' declares an exemption from '" << check << "': " << *why_;

TEST_P(ContactLawConformance, DeclaredExemptionsAreKnown) {
  const auto& names = cf::conformance::contact_check_names();
  for (const auto& [check, why] : law_.info.conformance_exemptions) {
    EXPECT_NE(std::find(names.begin(), names.end(), check), names.end()) << "exemption from unknown check '" << check << "'";
    EXPECT_FALSE(why.empty()) << "the exemption from '" << check << "' gives no reason";
  }
}

TEST_P(ContactLawConformance, ForceOnJIsMinusForceOnI) {
  CFSIM_CONTACT_SKIP_IF_EXEMPT("action_reaction");
  EXPECT_TRUE(cf::conformance::check_action_reaction(law_, GetParam()));
}

TEST_P(ContactLawConformance, TorquesBalanceTheForceMoment) {
  CFSIM_CONTACT_SKIP_IF_EXEMPT("moment_balance");
  EXPECT_TRUE(cf::conformance::check_moment_balance(law_, GetParam()));
}

TEST_P(ContactLawConformance, HeadOnImpactReboundsAtTheRestitution) {
  CFSIM_CONTACT_SKIP_IF_EXEMPT("restitution");
  if (std::isnan(GetParam().restitution)) GTEST_SKIP() << "the case gives no restitution to expect";
  EXPECT_TRUE(cf::conformance::check_restitution(law_, GetParam()));
}

TEST_P(ContactLawConformance, ContactApartExertsNothing) {
  CFSIM_CONTACT_SKIP_IF_EXEMPT("apart_inert");
  EXPECT_TRUE(cf::conformance::check_apart_inert(law_, GetParam()));
}

TEST_P(ContactLawConformance, HistoryIsClearedWhenAContactEnds) {
  CFSIM_CONTACT_SKIP_IF_EXEMPT("history_cleared");
  EXPECT_TRUE(cf::conformance::check_history_cleared(law_, GetParam()));
}

TEST_P(ContactLawConformance, BondBreaksAtItsStrength) {
  CFSIM_CONTACT_SKIP_IF_EXEMPT("bond_strength");
  if (law_.law->bond_gap() < 0) GTEST_SKIP() << "'" << law_.info.name << "' makes no bonds";
  ASSERT_FALSE(std::isnan(GetParam().bond_breaking_force)) << "a bonding law's case must give bond_breaking_force";
  EXPECT_TRUE(cf::conformance::check_bond_strength(law_, GetParam()));
}

#endif  // CFSIM_CONTACT_CONFORMANCE_NO_SUITE
