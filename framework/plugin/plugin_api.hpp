// The whole contract between the engine and a plugin library. Header-only on purpose: a plugin
// compiles against this file (and the C++ standard library) alone, links nothing of the engine,
// and never sees VTK, yaml-cpp or the particle store.
//
// ABI policy (docs/plugin_guide.md): kPluginAbiVersion is bumped whenever any type in this file
// changes layout or meaning, a virtual function is added, removed or reordered, or the entry-point
// signatures change. Adding a plugin, a parameter or a preset does not bump it. The engine refuses
// a library built for another version and names both versions.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace cf {

// 2: BoundaryLaw lost keeps_viscous_coupling().
// 3: BoundaryLaw gained input() and evaluate_particles(BoundaryParticleBatch) (per-particle wall
//    laws such as murata_slip); evaluate(BoundaryPairBatch) is no longer pure; BoundaryContext
//    gained fluid_density, max_time_step, explicit_viscosity and implicit_traction; PluginInfo gained
//    replaces_wall_viscosity and contact_role; the contact part redesigned (ContactBatch with
//    arms, spin, bonds and accumulated outputs; ContactLaw::stiffness(); ParamSpec::combine).
// 4: ContactBatch is a structure of arrays: every array with components holds them one after
//    another (component c of contact k at [c * stride + k]), with the new member `stride`, so that
//    a law's loop over contacts vectorises; the per-contact state arrays likewise.
inline constexpr int kPluginAbiVersion = 4;

enum class PluginKind { constitutive, contact, boundary };

inline const char* to_string(PluginKind k) {
  switch (k) {
    case PluginKind::constitutive: return "constitutive";
    case PluginKind::contact: return "contact";
    case PluginKind::boundary: return "boundary";
  }
  return "?";
}

// One numeric parameter of a plugin. Values reach the plugin in SI units; `unit` names the SI unit
// (it also decides which unit strings a scene may use for it, e.g. "Pa.s" accepts "800 mPa.s").
// A parameter with `choices` is an enumeration: the scene gives one of the strings and the plugin
// receives its index.
struct ParamSpec {
  std::string name;
  std::string unit;  // "" for dimensionless
  std::string description;
  double default_value = std::numeric_limits<double>::quiet_NaN();  // NaN: required
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_inclusive = true;
  bool max_inclusive = true;
  std::vector<std::string> choices;
  // Contact laws: how a DEM scene combines the values two entities (particle materials, walls)
  // give into the value of their contact (scene key dem.combine: series_min). `equal`: both must
  // give the same value, otherwise the scene has to give the pair's value under `contacts:`.
  enum class Combine { equal, series, min, max, mean } combine = Combine::equal;

  bool required() const { return std::isnan(default_value); }

  // Builder, so that a plugin states each parameter in one expression:
  //   ParamSpec::number("yield_stress", "Pa", "Bingham yield stress tau0").at_least(0)
  //   ParamSpec::number("restitution", "", "e").defaults_to(1).above(0).at_most(1)
  //   ParamSpec::choice("damping", {"ratio", "restitution"}, "how the dashpot is given")
  // A number is required until it gets a default; a choice defaults to its first word.
  static ParamSpec number(std::string name, std::string unit, std::string description) {
    ParamSpec p;
    p.name = std::move(name), p.unit = std::move(unit), p.description = std::move(description);
    return p;
  }
  static ParamSpec choice(std::string name, std::vector<std::string> words, std::string description) {
    ParamSpec p;
    p.name = std::move(name), p.description = std::move(description);
    p.default_value = 0, p.min = 0, p.max = static_cast<double>(words.size()) - 1;
    p.choices = std::move(words);
    return p;
  }
  ParamSpec defaults_to(double v) const { return with([&](ParamSpec& p) { p.default_value = v; }); }
  ParamSpec at_least(double v) const { return with([&](ParamSpec& p) { p.min = v, p.min_inclusive = true; }); }
  ParamSpec above(double v) const { return with([&](ParamSpec& p) { p.min = v, p.min_inclusive = false; }); }
  ParamSpec at_most(double v) const { return with([&](ParamSpec& p) { p.max = v, p.max_inclusive = true; }); }
  ParamSpec below(double v) const { return with([&](ParamSpec& p) { p.max = v, p.max_inclusive = false; }); }
  ParamSpec combined_by(Combine c) const { return with([&](ParamSpec& p) { p.combine = c; }); }

 private:
  template <class F>
  ParamSpec with(F set) const {
    ParamSpec p = *this;
    set(p);
    return p;
  }
};

// A per-particle (or per-contact) array the plugin owns and the engine allocates, reorders,
// writes to VTK (if `output`) and checkpoints (if `restart`).
struct FieldSpec {
  // A contact law's vector state (a tangential spring) has dim components, an angular one (a bond
  // moment) 3 in 3D and 1 in 2D: declare those with components = kVector or kSpin. Such state is
  // of i relative to j (a displacement of i, a force or moment on i); when the engine swaps which
  // particle of a contact is i (after a reorder), it negates them. Other fields are kept as they are.
  static constexpr int kVector = -1, kSpin = -2;
  std::string name;
  int components = 1;
  bool output = true;
  bool restart = true;
  std::string description;
};

// A named set of parameter values a scene can pick with `preset:` (and override key by key).
struct Preset {
  std::string name;
  std::string description;
  std::map<std::string, double> values;
};

// Resolved parameter values, SI, defaults filled in, ranges checked by the engine.
class ParamValues {
 public:
  ParamValues() = default;
  explicit ParamValues(std::map<std::string, double> v) : values_(std::move(v)) {}
  double operator[](const std::string& name) const {
    auto it = values_.find(name);
    if (it == values_.end()) throw std::out_of_range("parameter '" + name + "' not declared");
    return it->second;
  }
  const std::map<std::string, double>& all() const { return values_; }

 private:
  std::map<std::string, double> values_;
};

// ------------------------------------------------------------------------------------------------
// Constitutive laws (SPH). One call per batch of particles of one material. evaluate() runs
// inside the engine's parallel regions, on several batches at once: it must not throw, and must
// not write anything but its outputs and its own state.
struct ConstitutiveBatch {
  std::size_t n = 0;
  double dt = 0;                       // step size the state advances by (when commit)
  bool commit = false;                 // false in the predictor: evaluate only, leave state alone
  const double* shear_rate = nullptr;  // γ̇ = sqrt(½ γ̇_ab γ̇_ab), deviatoric, 1/s
  const double* normal_stress = nullptr;  // σ_n, Pa (only if the law asked for it)
  double* mu_app = nullptr;            // out: apparent viscosity τ/γ̇, Pa·s, finite at γ̇ = 0
  std::uint8_t* yielded = nullptr;     // out: 1 where the material is past its yield/failure point
  double* const* state = nullptr;      // the law's FieldSpec arrays, in declaration order,
                                       // offset to this batch (component-interleaved)
};

class ConstitutiveLaw {
 public:
  virtual ~ConstitutiveLaw() = default;
  virtual void evaluate(const ConstitutiveBatch& batch) const = 0;
  // Largest μ_app the law can return for the given parameters (0: inviscid, and then, with
  // needs_shear_rate false, the engine skips the viscous pass).
  virtual double max_viscosity() const = 0;
  // Sets initial values of the declared state fields for n particles.
  virtual void init_state(std::size_t /*n*/, double* const* /*state*/) const {}
};

// ------------------------------------------------------------------------------------------------
// Boundary laws (SPH): extra forces on the fluid near the boundary particles of one wall group.
// A law takes one of two inputs (input()): batches of fluid–boundary particle PAIRS (a force
// between particles, e.g. Monaghan's repulsion), or batches of fluid PARTICLES near the wall
// surface (a traction on the wall-adjacent fluid, e.g. a slip law). One call per batch.
struct BoundaryPairBatch {
  int dim = 2;
  std::size_t n = 0;
  const double* offset = nullptr;        // x_fluid − x_boundary, dim per pair
  const double* distance = nullptr;      // |offset|
  const double* rel_velocity = nullptr;  // v_fluid − v_boundary, dim per pair
  const double* wall_normal = nullptr;   // unit normal of the wall into the fluid, dim per pair
  const double* fluid_density = nullptr;
  double* accel = nullptr;               // out: acceleration of the fluid particle, dim per pair
};

// One entry per fluid particle whose distance to the wall group's surface is below range(). The
// wall is represented by the particle's nearest boundary particle of the group: its normal, its
// velocity, and the distance estimate offset·n − (that particle's depth behind the surface).
struct BoundaryParticleBatch {
  int dim = 2;
  std::size_t n = 0;
  const double* wall_distance = nullptr;  // distance from the fluid particle to the wall surface, m
                                          // (≤ 0: at or behind the surface)
  const double* wall_normal = nullptr;    // unit normal of the wall into the fluid, dim per particle
  const double* rel_velocity = nullptr;   // v_fluid − v_wall, dim per particle
  const double* mass = nullptr;           // kg
  const double* density = nullptr;        // kg/m³
  const double* viscosity = nullptr;      // μ_app of the fluid particle, Pa·s; nullptr: inviscid fluid
  double* accel = nullptr;                // out: acceleration of the fluid particle, dim per particle
};

enum class BoundaryInput { pairs, particles };

// What the method tells a boundary law about the scene once, before the run.
struct BoundaryContext {
  int dim = 2;
  double spacing = 0;          // initial particle spacing Δx, m
  double smoothing_length = 0; // H, m
  double gravity = 0;          // |g|, m/s²
  double fluid_height = 0;     // tallest fluid region, m
  double fluid_density = 0;    // smallest reference density of the scene's materials, kg/m³
  double max_time_step = 0;    // no SPH step is longer (cfl·H/c0, or time.dt_max if smaller), s
  // true: viscosity is explicit, so every step also obeys Morris's Δt ≤ 0.125 H² ρ0 / max μ_app,
  // which bounds a wall stress ∝ μ; false (implicit viscosity, or none): only max_time_step holds.
  bool explicit_viscosity = false;
  // true: implicit viscosity, and a per-particle law's traction is integrated implicitly, as a drag
  // f (I − n nᵀ)(v − v_wall) with f = |a| / |v_t| from the law's own answer: the law need not bound
  // the stiffness of its stick branch for the step.
  bool implicit_traction = false;
};

class BoundaryLaw {
 public:
  virtual ~BoundaryLaw() = default;
  virtual void prepare(const BoundaryContext&) {}
  virtual BoundaryInput input() const { return BoundaryInput::pairs; }
  // Pairs: largest pair distance at which the law acts. Particles: largest distance from the wall
  // surface. Entries beyond it are never passed.
  virtual double range() const = 0;
  virtual void evaluate(const BoundaryPairBatch& /*batch*/) const {}
  virtual void evaluate_particles(const BoundaryParticleBatch& /*batch*/) const {}
};

// ------------------------------------------------------------------------------------------------
// Contact laws (DEM). One call per batch of contacts of one pair type (two particle materials, or a
// material and a wall), never per contact. The engine finds the contacts, keeps their state, and
// applies the outputs; a law is algebra on the batch. Called concurrently on different batches:
// evaluate() must not throw and must write only its outputs, its state and `bonded`.
//
// Geometry: i is a particle, j a particle or a wall. In 3D vectors have 3 components and angular
// quantities (`spin`) 3; in 2D (discs in the x–y plane) vectors have 2 and angular quantities 1
// (about z). Arrays are structures of arrays: component c of contact k is at [c * stride + k]
// (x0 x1 ... then y0 y1 ...), so that a loop over k with the components unrolled vectorises; the
// state arrays of FieldSpec with several components alike.
enum class ContactPair : std::uint8_t { particle_particle = 0, particle_wall = 1 };

struct ContactBatch {
  int dim = 3;
  int spin = 3;                         // components of angular quantities: 3 (3D) or 1 (2D)
  std::size_t n = 0;
  std::size_t stride = 0;               // between the components of an array, ≥ n
  ContactPair pair = ContactPair::particle_particle;
  double dt = 0;                        // step the state advances by
  const double* normal = nullptr;       // unit normal from the centre of i towards j (the wall), dim
  const double* overlap = nullptr;      // δ = r_i + r_j − |x_j − x_i| (wall: r_i − distance), m;
                                        // ≤ 0 (a gap) only for bonded contacts
  const double* rel_velocity = nullptr; // at the contact point, (v_i + ω_i × a_i) − (v_j + ω_j × a_j), dim
  const double* rel_omega = nullptr;    // ω_i − ω_j, spin (a wall does not rotate)
  const double* arm_i = nullptr;        // a_i: contact point − centre of i, dim
  const double* arm_j = nullptr;        // a_j: contact point − centre of j (0 for a wall), dim
  const double* eff_mass = nullptr;     // m_i m_j / (m_i + m_j), wall: m_i; kg (a clump member: its clump's mass)
  const double* eff_radius = nullptr;   // r_i r_j / (r_i + r_j), wall: r_i; m
  const double* min_radius = nullptr;   // min(r_i, r_j), wall: r_i; m (a parallel bond's r̄ = λ min(r_i, r_j))
  const std::uint8_t* fresh = nullptr;  // 1 on the first step of a contact (its state is all zero)
  std::uint8_t* bonded = nullptr;       // in/out: 1 while the contact carries a bond; a law sets 0 to
                                        // break it, irreversibly (the engine never bonds it again)
  double* const* state = nullptr;       // the law's per-contact FieldSpec arrays, declaration order
                                        // (component c of contact k at [c * stride + k])
  // Outputs, accumulated (+=) over the laws of the pair type; the engine zeroes them first.
  double* force = nullptr;              // on i, dim; j (a particle) receives −force at the contact point
  double* torque_i = nullptr;           // on i about its centre, spin: a_i × force plus any couple
  double* torque_j = nullptr;           // on j about its centre, spin: a_j × (−force) plus any couple
};

// Largest stiffnesses a contact of the law can have, N/m, for the critical time step.
struct ContactStiffness {
  double normal = 0;
  double shear = 0;
};

class ContactLaw {
 public:
  virtual ~ContactLaw() = default;
  virtual void evaluate(const ContactBatch& batch) const = 0;
  virtual ContactStiffness stiffness() const = 0;
  // A bonding law (a parallel bond) returns the largest gap, m, at which it bonds two particles at
  // the start of the run (0: touching only); a law that makes no bonds returns a negative value.
  // Bonded contacts are passed while bonded, gap or not.
  virtual double bond_gap() const { return -1; }
};

// What a contact plugin is to the method. `force`: a law evaluated on batches. `rigid_link`: the
// law of a rigid, unbreakable link (a clump): the method merges the linked particles into one rigid
// body and never evaluates the law on their internal contacts.
enum class ContactRole { force, rigid_link };

// ------------------------------------------------------------------------------------------------
// What a library registers: one description per plugin, with a factory.
struct PluginInfo {
  PluginKind kind = PluginKind::constitutive;
  std::string name;     // lowercase snake_case, unique per kind
  std::string version;  // the plugin's own version
  std::string summary;  // one line
  std::string formula;  // the law, in words and symbols, for `cfsim plugins NAME`
  std::vector<ParamSpec> params;
  std::vector<FieldSpec> fields;  // per particle; for a contact plugin, per contact
  std::vector<Preset> presets;
  bool needs_normal_stress = false;  // constitutive: fill ConstitutiveBatch::normal_stress
  // constitutive: false when μ_app does not depend on γ̇ (Newtonian); with zero viscosity too, the
  // engine then skips the velocity-gradient pass and allocates no γ̇/μ_app fields.
  bool needs_shear_rate = true;
  // boundary: the law is the wall's tangential traction and replaces its no-slip viscous coupling.
  // Its walls are free slip in the viscous sums (the default for them); `viscous: no_slip` on such
  // a wall is an input error, since the wall shear would be counted twice.
  bool replaces_wall_viscosity = false;
  ContactRole contact_role = ContactRole::force;  // contact plugins only
  // Conformance-kit checks the law is exempt from, each with its reason: e.g.
  // {"monotone", "VGM drops its stress at failure by design"}.
  std::map<std::string, std::string> conformance_exemptions;

  std::function<std::unique_ptr<ConstitutiveLaw>(const ParamValues&)> make_constitutive;
  std::function<std::unique_ptr<BoundaryLaw>(const ParamValues&)> make_boundary;
  std::function<std::unique_ptr<ContactLaw>(const ParamValues&)> make_contact;
};

// Handed to the library's entry point; the engine's implementation records each plugin.
class Registrar {
 public:
  virtual ~Registrar() = default;
  virtual void add(PluginInfo info) = 0;
};

}  // namespace cf

// Every plugin library defines exactly these two functions, with C linkage so that the loader can
// find them by name; CF_PLUGIN_ENTRY writes both.
#define CF_PLUGIN_ENTRY(registrar_param)                                                  \
  extern "C" __attribute__((visibility("default"))) int cf_plugin_abi_version() {         \
    return ::cf::kPluginAbiVersion;                                                        \
  }                                                                                        \
  extern "C" __attribute__((visibility("default"))) void cf_register_plugins(             \
      ::cf::Registrar& registrar_param)
