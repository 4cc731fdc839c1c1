// parallel_bond — Potyondy & Cundall (2004) parallel bond between flocculated particles
// (dissertation 4-3..4-11), in parallel with the pair's linear contact. The algebra is
// parallel_bond_kernel.hpp; this file maps the engine's contact batches onto it.
//
// Bonds are made by the engine at the start of the run, for every pair of particles within
// `bond_gap` (bond_gap()); a bond that breaks is released (bonded = 0) and never comes back.
// A wall contact is never bonded: the law releases it at its first evaluation.
//
// YAML (per pair of materials, or per entity with equal values):
//   contacts: [{between: [paste, paste], law: parallel_bond, preset: cao2018}]
//   # or: radius_multiplier: 0.5, normal_stiffness: 5500, shear_stiffness: 600,
//   #     tensile_strength: 550, shear_strength: 22, bond_gap: 0, stiffness_radius: 2 mm
//   # 2D (discs): section: rectangle, thickness: 1
#include <cmath>
#include <memory>

#include "parallel_bond_kernel.hpp"
#include "plugin/plugin_api.hpp"

namespace {

namespace pb = cf::parallel_bond;

// Per-contact fields, in declaration order (ContactBatch::state).
enum Field { kNormalForce = 0, kShearForce = 1, kTwist = 2, kBending = 3 };
enum Section { kCircle = 0, kRectangle = 1 };

class ParallelBond final : public cf::ContactLaw {
 public:
  ParallelBond(pb::Params p, double lambda, double gap, bool rectangle, double thickness, double stiffness_radius)
      : p_(p), lambda_(lambda), gap_(gap), rectangle_(rectangle), thickness_(thickness),
        stiffness_radius_(stiffness_radius) {}

  // k A of the largest bond, r̄ = λ · stiffness_radius.
  cf::ContactStiffness stiffness() const override {
    const double area = section(lambda_ * stiffness_radius_).area;
    return {p_.kn * area, p_.ks * area};
  }

  double bond_gap() const override { return gap_; }

  void evaluate(const cf::ContactBatch& b) const override {
    if (b.dim == 3) run<3, 3>(b);
    else run<2, 1>(b);
  }

 private:
  pb::Section section(double r) const { return rectangle_ ? pb::section_2d(r, thickness_) : pb::section_3d(r); }

  // D: components of a vector, S: of an angular quantity (3 in 3D, 1 about z in 2D).
  template <int D, int S>
  void run(const cf::ContactBatch& b) const {
    double* fn_all = b.state[kNormalForce];
    double* fs_all = b.state[kShearForce];
    double* mn_all = b.state[kTwist];
    double* ms_all = b.state[kBending];
    const std::size_t st = b.stride;  // component c of contact k at [c * st + k]
    for (std::size_t k = 0; k < b.n; ++k) {
      if (!b.bonded[k]) continue;
      if (b.pair == cf::ContactPair::particle_wall) {
        b.bonded[k] = 0;
        continue;
      }
      const pb::Section sec = section(lambda_ * b.min_radius[k]);
      // The engine's relative motion is that of i against j; the kernel's that of j against i.
      pb::Vec3 n{0, 0, 0}, v{0, 0, 0}, w{0, 0, 0};
      for (int a = 0; a < D; ++a) n[a] = b.normal[a * st + k], v[a] = -b.rel_velocity[a * st + k];
      if constexpr (S == 3) {
        for (int a = 0; a < 3; ++a) w[a] = -b.rel_omega[a * st + k];
      } else {
        w[2] = -b.rel_omega[k];
      }
      pb::State bond;
      bond.fn = fn_all[k];
      for (int a = 0; a < D; ++a) bond.fs[a] = fs_all[a * st + k];
      bond.mn = mn_all[k];
      if constexpr (S == 3) {
        for (int a = 0; a < 3; ++a) bond.ms[a] = ms_all[a * st + k];
      } else {
        bond.ms[2] = ms_all[k];
      }

      const pb::Loads l = pb::update(p_, sec, bond, n, v, w, b.dt);
      if (l.broke) b.bonded[k] = 0;  // bond is all zero now: the entry holds nothing for a later contact

      fn_all[k] = bond.fn;
      for (int a = 0; a < D; ++a) fs_all[a * st + k] = bond.fs[a];
      mn_all[k] = bond.mn;
      if constexpr (S == 3) {
        for (int a = 0; a < 3; ++a) ms_all[a * st + k] = bond.ms[a];
      } else {
        ms_all[k] = bond.ms[2];
      }

      const double* f = l.force_on_i.data();
      const double* c = l.moment_on_i.data();
      for (int a = 0; a < D; ++a) b.force[a * st + k] += f[a];
      double ai[3] = {0, 0, 0}, aj[3] = {0, 0, 0};
      for (int a = 0; a < D; ++a) ai[a] = b.arm_i[a * st + k], aj[a] = b.arm_j[a * st + k];
      if constexpr (D == 3) {
        double* ti = b.torque_i + k;
        double* tj = b.torque_j + k;
        ti[0] += ai[1] * f[2] - ai[2] * f[1] + c[0];
        ti[st] += ai[2] * f[0] - ai[0] * f[2] + c[1];
        ti[2 * st] += ai[0] * f[1] - ai[1] * f[0] + c[2];
        tj[0] -= aj[1] * f[2] - aj[2] * f[1] + c[0];
        tj[st] -= aj[2] * f[0] - aj[0] * f[2] + c[1];
        tj[2 * st] -= aj[0] * f[1] - aj[1] * f[0] + c[2];
      } else {
        b.torque_i[k] += ai[0] * f[1] - ai[1] * f[0] + c[2];
        b.torque_j[k] -= aj[0] * f[1] - aj[1] * f[0] + c[2];
      }
    }
  }

  pb::Params p_;
  double lambda_, gap_;
  bool rectangle_;
  double thickness_, stiffness_radius_;
};

}  // namespace

CF_PLUGIN_ENTRY(registrar) {
  cf::PluginInfo info;
  info.kind = cf::PluginKind::contact;
  info.name = "parallel_bond";
  info.version = "1.0";
  info.summary = "Potyondy-Cundall parallel bond: force and moment springs over a disc, irreversible breakage";
  info.formula =
      "r = lambda min(r_i, r_j); A = pi r^2, J = pi r^4/2, I = pi r^4/4 (2D: A = 2 r t, I = 2 t r^3/3, no twist); "
      "dF_n = -k_n A dU_n, dF_s = -k_s A dU_s, dM_n = -k_s J dtheta_n, dM_s = -k_n I dtheta_s; "
      "sigma = -F_n/A + |M_s| r/I (F_n > 0 in compression), tau = |F_s|/A + |M_n| r/J; "
      "breaks for good when sigma >= sigma_c or tau >= tau_c";
  info.params = {
      cf::ParamSpec::number("radius_multiplier", "", "lambda: bond radius r = lambda min(r_i, r_j)").above(0),
      cf::ParamSpec::number("normal_stiffness", "N/m^3", "k_n, normal stiffness per unit bond area").above(0),
      cf::ParamSpec::number("shear_stiffness", "N/m^3", "k_s, shear stiffness per unit bond area").at_least(0),
      cf::ParamSpec::number("tensile_strength", "Pa", "sigma_c: the bond breaks when sigma >= sigma_c").above(0),
      cf::ParamSpec::number("shear_strength", "Pa", "tau_c: the bond breaks when tau >= tau_c").above(0),
      cf::ParamSpec::number("bond_gap", "m", "pairs of particles this close or touching are bonded at the start").defaults_to(0).at_least(0),
      cf::ParamSpec::number("thickness", "m", "t of the rectangular section (PFC2D: 1 m)").defaults_to(1).above(0),
      cf::ParamSpec::number("stiffness_radius", "m", "largest particle radius of the bonded materials: sets the bond's k A in the critical time step "
            "(the contact API gives a law no radii before the run)").above(0),
  };
  // The words in the order of kCircle, kRectangle; circle is the default.
  info.params.push_back(cf::ParamSpec::choice("section", {"circle", "rectangle"},
                                              "circle (spheres, 3D) or rectangle (discs, 2D: A = 2 r t, no twist)"));
  info.presets = {cf::Preset{"cao2018",
                             "Table 4.2 of the dissertation, read as SI (needs 0.1 m of opening to break)",
                             {{"radius_multiplier", 0.5},
                              {"normal_stiffness", 5500},
                              {"shear_stiffness", 600},
                              {"tensile_strength", 550},
                              {"shear_strength", 22}}}};
  auto field = [](const char* name, int comps, const char* what) {
    return cf::FieldSpec{.name = name, .components = comps, .output = false, .restart = true, .description = what};
  };
  info.fields = {field("normal_force", 1, "F_n, N, positive in compression"),
                 field("shear_force", cf::FieldSpec::kVector, "F_s on j, N, in the contact plane"),
                 field("twisting_moment", 1, "M_n on j about the normal, N m (0 in 2D)"),
                 field("bending_moment", cf::FieldSpec::kSpin, "M_s on j, N m, in the contact plane")};
  info.make_contact = [](const cf::ParamValues& p) -> std::unique_ptr<cf::ContactLaw> {
    const pb::Params k{p["normal_stiffness"], p["shear_stiffness"], p["tensile_strength"], p["shear_strength"]};
    return std::make_unique<ParallelBond>(k, p["radius_multiplier"], p["bond_gap"],
                                          static_cast<int>(p["section"]) == kRectangle, p["thickness"],
                                          p["stiffness_radius"]);
  };
  registrar.add(std::move(info));
}
