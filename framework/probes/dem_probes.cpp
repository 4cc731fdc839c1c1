#include "probes/probe_args.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>

#include <fmt/format.h>


namespace cf {
namespace {

// ---- DEM verification probes. They read what every DEM scene has (positions, velocities, spins,
// masses, radii, the walls' shapes) and know no contact law: the analytic value a scene is checked
// against is written in the probe's spec (the scene's comments derive it for its law), or is a
// conservation law or a bound that holds whatever the law.

void require_dem(const Scene& s, const ProbeSpec& spec) {
  if (s.method != "dem") throw InputError(spec.where, fmt::format("a {} probe measures DEM particles: it needs method: dem", spec.type));
}

// A particle id (ids count the particles from 0 in region order, as the regions create them).
std::int64_t particle_id(const ProbeArgs& a, const std::string& k) {
  const double v = a.number(k);
  if (!(v >= 0) || v != std::floor(v)) throw InputError(a.where(k), fmt::format("{} is a particle id, a whole number >= 0, got {:g}", k, v));
  return static_cast<std::int64_t>(v);
}
// A list of particle ids; empty when not given.
std::vector<std::int64_t> particle_ids(const ProbeArgs& a, const std::string& k) {
  std::vector<std::int64_t> ids;
  for (double v : a.list(k, "")) {
    if (!(v >= 0) || v != std::floor(v))
      throw InputError(a.where(k), fmt::format("{} lists particle ids, whole numbers >= 0, got {:g}", k, v));
    ids.push_back(static_cast<std::int64_t>(v));
  }
  return ids;
}
// Every id must name a particle of the run (checked once the store is filled).
void check_ids(const ParticleStore& store, const std::vector<std::int64_t>& ids, const SourceLocation& where) {
  std::set<std::int64_t> have(store.ids(), store.ids() + store.size());
  for (auto id : ids)
    if (!have.count(id))
      throw InputError(where, have.empty() ? fmt::format("no particle with id {}: the run has no particles", id)
                                           : fmt::format("no particle with id {} in this run (its ids run from {} to {})", id, *have.begin(),
                                                         *have.rbegin()));
}
std::size_t index_of(const ParticleStore& store, std::int64_t id) {
  const std::int64_t* ids = store.ids();
  return static_cast<std::size_t>(std::find(ids, ids + store.size(), id) - ids);
}
// Store indices of the listed particles, or of all when the list is empty (the store reorders).
std::vector<std::size_t> indices_of(const ParticleStore& store, const std::set<std::int64_t>& ids) {
  std::vector<std::size_t> at;
  for (std::size_t i = 0; i < store.size(); ++i)
    if (ids.empty() || ids.count(store.ids()[i])) at.push_back(i);
  return at;
}
const WallSpec& named_wall(const Scene& s, const ProbeArgs& a, const std::string& name) {
  std::vector<std::string> names;
  for (const auto& w : s.dem.walls) {
    if (w.name == name) return w;
    names.push_back(w.name);
  }
  const std::string near = nearest(name, names);
  throw InputError(a.where("wall"), fmt::format("no wall '{}' under dem.walls{}; walls: {}", name,
                                                near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near),
                                                names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", "))));
}
// A particle's position, velocity and spin as 3-vectors (2D: z = 0, the spin about z).
struct Kinematics {
  Vec3 x{0, 0, 0}, v{0, 0, 0}, w{0, 0, 0};
  double m = 0, r = 0;
};
Kinematics kinematics(const ParticleStore& store, std::size_t i, int dim) {
  Kinematics k;
  const double *x = store.f64("position"), *v = store.f64("velocity"), *w = store.f64("angular_velocity");
  for (int a = 0; a < dim; ++a) k.x[a] = x[i * dim + a], k.v[a] = v[i * dim + a];
  if (dim == 3) k.w = {w[i * 3], w[i * 3 + 1], w[i * 3 + 2]};
  else k.w[2] = w[i];
  k.m = store.f64("mass")[i], k.r = store.f64("radius")[i];
  return k;
}
Vec3 cross(const Vec3& a, const Vec3& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
// I = c m r²: a solid sphere (3D), a disc (2D) — geometry, not a contact law.
double inertia_factor(int dim) { return dim == 3 ? 0.4 : 0.5; }

// Where a wall is at time t and how fast it moves: its shape is placed at t = 0, then follows its
// velocity program.
struct WallFrame {
  std::shared_ptr<Shape> shape;
  VelocityProgram motion;
  bool inside = false;  // the particles are inside the solid (a container)
  // Surface gap of a sphere (negative: overlap) and the rate at which it opens.
  std::pair<double, double> gap(const Kinematics& k, double t) const {
    const Vec3 d = motion.empty() ? Vec3{0, 0, 0} : motion.displacement(t);
    const Vec3 vw = motion.empty() ? Vec3{0, 0, 0} : motion.at(t);
    const Vec3 p{k.x[0] - d[0], k.x[1] - d[1], k.x[2] - d[2]};
    Vec3 on, n;
    shape->closest_point(p, on, n);
    const double side = inside ? -1 : 1;  // the particles' side of the surface
    const Vec3 rel{k.v[0] - vw[0], k.v[1] - vw[1], k.v[2] - vw[2]};
    return {side * shape->signed_distance(p) - k.r, side * dot(rel, n)};
  }
  // Unit normal from the surface towards the particles' side.
  Vec3 normal(const Vec3& x, double t) const {
    const Vec3 d = motion.empty() ? Vec3{0, 0, 0} : motion.displacement(t);
    Vec3 on, n;
    shape->closest_point({x[0] - d[0], x[1] - d[1], x[2] - d[2]}, on, n);
    if (inside) n = {-n[0], -n[1], -n[2]};
    return n;
  }
};
WallFrame wall_frame(const WallSpec& w) { return {w.shape, w.motion, w.inside}; }

// Surface gap of two spheres (negative: overlap) and the rate at which it opens.
std::pair<double, double> pair_gap(const Kinematics& p, const Kinematics& q) {
  const Vec3 d{q.x[0] - p.x[0], q.x[1] - p.x[1], q.x[2] - p.x[2]};
  const double dist = std::sqrt(dot(d, d));
  const Vec3 dv{q.v[0] - p.v[0], q.v[1] - p.v[1], q.v[2] - p.v[2]};
  return {dist - p.r - q.r, dot(dv, d) / dist};
}

// The first impact of particle `particle` on particle `other`, or on wall `wall`: per step the
// surface gap (negative: overlap) and the rate at which it opens (along the line of centres, or
// the wall's normal, relative to the wall). The contact lasts while the gap is negative; its
// start and end are interpolated linearly within the step, so the probe samples every step
// (output.probe_interval: 0). The restitution coefficient is the opening rate at the first sample
// after the contact over the closing rate at the last sample before it: the speeds before and
// after the impact when nothing else acts (a field like gravity adds O(g dt)). Errors against
// reference_restitution (absolute) and reference_duration (relative), given by the scene.
class ImpactProbe final : public Probe {
 public:
  ImpactProbe(const Scene& s, const ProbeSpec& spec) : dim_(s.domain.dim), where_(spec.where) {
    using P = ParamSpec;
    ProbeArgs a(s, spec,
                {P::number("particle", "", "the id of the impacting particle"), P::number("other", "", "the id of the particle it hits"),
                 P::number("reference_restitution", "", "the expected restitution coefficient").at_least(0).at_most(1),
                 P::number("reference_duration", "s", "the expected contact duration").above(0)},
                {"wall"}, {});
    require_dem(s, spec);
    name_ = spec.name;
    particle_ = particle_id(a, "particle");
    const bool pair = a.has("other"), wall = a.has("wall");
    if (pair == wall)
      throw InputError(spec.where, "an impact probe needs one partner for 'particle': 'other' (a particle id) or 'wall' (a wall's name)");
    if (pair) {
      other_ = particle_id(a, "other");
      if (other_ == particle_) throw InputError(a.where("other"), fmt::format("other is the particle itself ({})", other_));
    } else {
      wall_ = wall_frame(named_wall(s, a, spec.words.at("wall")));
    }
    if (s.output.probe_interval > 0)
      throw InputError(spec.where, fmt::format("an impact probe times the contact within a step: it needs output.probe_interval: 0 "
                                               "(every step), not {:g} s", s.output.probe_interval));
    if (a.has("reference_restitution")) e_ref_ = a.number("reference_restitution");
    if (a.has("reference_duration")) tc_ref_ = a.number("reference_duration");
  }
  void check_fields(const ParticleStore& store) const override {
    std::vector<std::int64_t> ids = {particle_};
    if (!wall_.shape) ids.push_back(other_);
    check_ids(store, ids, where_);
  }
  std::vector<std::string> columns() const override { return {"t", "gap", "opening_rate"}; }
  void sample(const ParticleStore& store, std::size_t, double t) override {
    const Kinematics p = kinematics(store, index_of(store, particle_), dim_);
    if (wall_.shape) {
      const auto [gap, rate] = wall_.gap(p, t);
      rows_.push_back({t, gap, rate});
      return;
    }
    const auto [gap, rate] = pair_gap(p, kinematics(store, index_of(store, other_), dim_));
    rows_.push_back({t, gap, rate});
  }
  void finish(nlohmann::json& metrics, nlohmann::json& errors) const override {
    const Hit h = first_contact();
    const bool done = !std::isnan(h.end);
    metrics[name_ + "_contact_start_s"] = h.start;
    metrics[name_ + "_duration_s"] = h.end - h.start;
    metrics[name_ + "_restitution"] = h.e;
    const std::string when = done ? "" : std::isnan(h.start) ? " (no contact in the run: null)" : " (the contact did not end in the run: null)";
    if (e_ref_)
      errors.push_back({{"name", name_ + "_restitution"},
                        {"norm", "|e - e_ref|, e = opening over closing speed, normal, at the samples either side of the first contact" + when},
                        {"value", done ? nlohmann::json(std::abs(h.e - *e_ref_)) : nlohmann::json(nullptr)},
                        {"reference", fmt::format("reference_restitution = {:.6g}, the scene's analytic value", *e_ref_)}});
    if (tc_ref_)
      errors.push_back({{"name", name_ + "_duration"},
                        {"norm", "|t_c / t_c_ref - 1|, t_c between the gap's sign changes, interpolated within the step" + when},
                        {"value", done ? nlohmann::json(std::abs((h.end - h.start) / *tc_ref_ - 1)) : nlohmann::json(nullptr)},
                        {"reference", fmt::format("reference_duration = {:.6g} s, the scene's analytic value", *tc_ref_)}});
  }
  std::string final_line() const override {
    const Hit h = first_contact();
    if (std::isnan(h.end)) return fmt::format("{}: {}", name_, std::isnan(h.start) ? "no contact" : "the contact did not end");
    return fmt::format("{}: restitution {:.6g}, contact duration {:.6g} s", name_, h.e, h.end - h.start);
  }

 private:
  // The first contact: the gap turns negative, then back (NaN where it did not).
  struct Hit {
    double start = NAN, end = NAN, e = NAN;
  };
  Hit first_contact() const {
    Hit h;
    for (std::size_t k = 1; k < rows_.size(); ++k) {
      const double t0 = rows_[k - 1][0], t1 = rows_[k][0], g0 = rows_[k - 1][1], g1 = rows_[k][1];
      if (std::isnan(h.start) && g0 >= 0 && g1 < 0) {
        h.start = t0 + (t1 - t0) * g0 / (g0 - g1);
        h.e = -1 / rows_[k - 1][2];
      } else if (!std::isnan(h.start) && g0 < 0 && g1 >= 0) {
        h.end = t0 + (t1 - t0) * -g0 / (g1 - g0);
        h.e *= rows_[k][2];
        return h;
      }
    }
    h.e = NAN;
    return h;
  }
  int dim_;
  SourceLocation where_;
  std::int64_t particle_ = 0, other_ = -1;
  WallFrame wall_;
  std::optional<double> e_ref_, tc_ref_;
};

// Two particles `particle` and `other` moving apart (a bonded pair pulled open, sheared, twisted or
// bent): per sample the surface gap and the relative rate of the chosen `motion`, with n the unit
// vector from `particle` to `other`, dv and dω their relative velocity and spin:
//   opening (default): dv·n, m/s;   sliding: |dv − (dv·n) n|, m/s;
//   twisting: dω·n, rad/s (3D);     bending: |dω − (dω·n) n|, rad/s (2D: |dω_z|).
// The speed ratio is the rate at the last sample over that at the first: what is left of the
// relative motion once whatever held the pair together (a bond that broke) has taken its energy.
// Error against reference_speed_ratio, absolute.
class SeparationProbe final : public Probe {
 public:
  enum class Motion { opening, sliding, twisting, bending };

  SeparationProbe(const Scene& s, const ProbeSpec& spec) : dim_(s.domain.dim), where_(spec.where) {
    using P = ParamSpec;
    ProbeArgs a(s, spec,
                {P::number("particle", "", "the id of one particle of the pair"), P::number("other", "", "the id of the other"),
                 P::number("reference_speed_ratio", "", "the expected ratio of the separation speed to the approach speed").at_least(0)},
                {"motion"}, {});
    require_dem(s, spec);
    name_ = spec.name;
    particle_ = particle_id(a, "particle");
    other_ = particle_id(a, "other");
    if (other_ == particle_) throw InputError(a.where("other"), fmt::format("other is the particle itself ({})", other_));
    const std::string motion = a.word("motion", {"opening", "sliding", "twisting", "bending"}, "opening");
    motion_ = motion == "sliding" ? Motion::sliding : motion == "twisting" ? Motion::twisting : motion == "bending" ? Motion::bending : Motion::opening;
    if (motion_ == Motion::twisting && dim_ == 2)
      throw InputError(a.where("motion"), "discs (2D) spin about z alone and cannot twist about their line of centres; use bending");
    if (a.has("reference_speed_ratio")) ref_ = a.number("reference_speed_ratio");
  }
  void check_fields(const ParticleStore& store) const override { check_ids(store, {particle_, other_}, where_); }
  std::vector<std::string> columns() const override { return {"t", "gap", rate_name()}; }
  void sample(const ParticleStore& store, std::size_t, double t) override {
    const Kinematics p = kinematics(store, index_of(store, particle_), dim_), q = kinematics(store, index_of(store, other_), dim_);
    const auto [gap, opening] = pair_gap(p, q);
    rows_.push_back({t, gap, motion_ == Motion::opening ? opening : rate(p, q)});
  }
  void finish(nlohmann::json& metrics, nlohmann::json& errors) const override {
    if (rows_.empty()) return;
    const double u0 = rows_.front()[2], u1 = rows_.back()[2], ratio = u0 != 0 ? u1 / u0 : NAN;
    const std::string unit = motion_ == Motion::opening || motion_ == Motion::sliding ? "m_per_s" : "rad_per_s";
    metrics[name_ + "_initial_" + rate_name() + "_" + unit] = u0;
    metrics[name_ + "_final_" + rate_name() + "_" + unit] = u1;
    metrics[name_ + "_speed_ratio"] = ratio;
    metrics[name_ + "_final_gap_m"] = rows_.back()[1];
    if (ref_)
      errors.push_back({{"name", name_ + "_speed_ratio"},
                        {"norm", fmt::format("|u_end / u_0 - ratio_ref|, u the pair's {} at the last and the first sample{}", rate_name(),
                                             u0 != 0 ? "" : " (the pair was not moving so at the start: null)")},
                        {"value", u0 != 0 ? nlohmann::json(std::abs(ratio - *ref_)) : nlohmann::json(nullptr)},
                        {"reference", fmt::format("reference_speed_ratio = {:.6g}, the scene's analytic value", *ref_)}});
  }

 private:
  std::string rate_name() const {
    switch (motion_) {
      case Motion::sliding: return "sliding_rate";
      case Motion::twisting: return "twisting_rate";
      case Motion::bending: return "bending_rate";
      default: return "opening_rate";
    }
  }
  // The relative sliding velocity or spin of `q` against `p`, split along and across n.
  double rate(const Kinematics& p, const Kinematics& q) const {
    Vec3 n{q.x[0] - p.x[0], q.x[1] - p.x[1], q.x[2] - p.x[2]};
    const double len = std::sqrt(dot(n, n));
    for (double& c : n) c /= len;
    const bool spin = motion_ != Motion::sliding;
    Vec3 d{0, 0, 0};
    for (int a = 0; a < 3; ++a) d[a] = spin ? q.w[a] - p.w[a] : q.v[a] - p.v[a];
    const double along = dot(d, n);
    if (motion_ == Motion::twisting) return along;
    for (int a = 0; a < 3; ++a) d[a] -= along * n[a];
    return std::sqrt(dot(d, d));
  }

  int dim_;
  SourceLocation where_;
  std::int64_t particle_ = 0, other_ = 1;
  Motion motion_ = Motion::opening;
  std::optional<double> ref_;
};

// The mean acceleration of a body along `axis` over the window [from, to]: the change of the
// centre-of-mass velocity of the listed particles (one sphere, or a clump's members, whose
// mass-weighted mean velocity is the clump's) between the first sample at or after `from` and the
// last at or before `to`, over the time between them. With `spin_axis`, the same for the mean
// angular velocity about that axis (a clump's members share one). With `wall` (one particle): the
// slip of its contact point on that wall, the tangential part of v + ω × (−r n), at the window's
// end, as a fraction of the particle's speed (0: rolling without slipping). Errors against
// `reference` (m/s²) and `reference_spin` (rad/s²), relative; against a reference of 0 (a body
// that sticks) the acceleration over |g|, the spin's in rad/s².
class AccelerationProbe final : public Probe {
 public:
  AccelerationProbe(const Scene& s, const ProbeSpec& spec) : dim_(s.domain.dim), where_(spec.where), g_(gravity_magnitude(s)) {
    using P = ParamSpec;
    ProbeArgs a(s, spec,
                {P::number("from", "s", "the window starts").defaults_to(0).at_least(0),
                 P::number("to", "s", "the window ends (default: the run's end)"),
                 P::number("reference", "m/s^2", "the expected acceleration along the axis"),
                 P::number("reference_spin", "1/s^2", "the expected angular acceleration about spin_axis")},
                {"axis", "spin_axis", "wall"}, {"particles"});
    require_dem(s, spec);
    name_ = spec.name;
    const auto ids = particle_ids(a, "particles");
    ids_.insert(ids.begin(), ids.end());
    axis_ = a.axis("axis", 0, dim_);
    from_ = a.number("from");
    to_ = a.number("to", s.time.end);
    if (!(to_ > from_)) throw InputError(a.where("to"), fmt::format("to must be after from = {:g} s, got {:g}", from_, to_));
    if (a.has("spin_axis")) {
      // A disc spins about z alone.
      spin_ = dim_ == 3 ? a.axis("spin_axis", 2, 3) : a.word("spin_axis", {"z"}, "z")[0] - 'x';
      has_spin_ = true;
    }
    if (a.has("reference")) ref_ = a.number("reference");
    if (a.has("reference_spin")) {
      if (!has_spin_) throw InputError(a.where("reference_spin"), "reference_spin needs spin_axis (the axis the spin is about)");
      spin_ref_ = a.number("reference_spin");
    }
    if (ref_ && *ref_ == 0 && g_ == 0)
      throw InputError(a.where("reference"), "a reference acceleration of 0 is measured against |g|, and this scene has no gravity");
    if (a.has("wall")) {
      if (ids_.size() != 1) throw InputError(a.where("wall"), "the slip on a wall is of one particle: list one id under particles");
      wall_ = wall_frame(named_wall(s, a, spec.words.at("wall")));
    }
  }
  void check_fields(const ParticleStore& store) const override { check_ids(store, {ids_.begin(), ids_.end()}, where_); }
  std::vector<std::string> columns() const override { return {"t", "velocity", "spin", "slip", "speed"}; }
  void sample(const ParticleStore& store, std::size_t, double t) override {
    double m = 0, w = 0;
    Vec3 p{0, 0, 0};
    const auto at = indices_of(store, ids_);
    for (std::size_t i : at) {
      const Kinematics k = kinematics(store, i, dim_);
      for (int c = 0; c < 3; ++c) p[c] += k.m * k.v[c];
      m += k.m, w += k.w[spin_];
    }
    double slip = NAN;
    if (wall_.shape) {
      const Kinematics k = kinematics(store, at[0], dim_);
      const Vec3 n = wall_.normal(k.x, t), arm{-k.r * n[0], -k.r * n[1], -k.r * n[2]}, spin = cross(k.w, arm);
      const Vec3 vw = wall_.motion.empty() ? Vec3{0, 0, 0} : wall_.motion.at(t);
      Vec3 u{k.v[0] + spin[0] - vw[0], k.v[1] + spin[1] - vw[1], k.v[2] + spin[2] - vw[2]};
      const double un = dot(u, n);
      for (int c = 0; c < 3; ++c) u[c] -= un * n[c];
      slip = std::sqrt(dot(u, u));
    }
    rows_.push_back({t, p[axis_] / m, w / at.size(), slip, std::sqrt(dot(p, p)) / m});
  }
  void finish(nlohmann::json& metrics, nlohmann::json& errors) const override {
    const std::vector<double>*a = nullptr, *b = nullptr;
    for (const auto& r : rows_) {
      if (!a && r[0] >= from_ - 1e-12) a = &r;
      if (r[0] <= to_ + 1e-12) b = &r;
    }
    const std::string window = fmt::format("mean over [{:g}, {:g}] s", from_, to_);
    const bool ok = a && b && (*b)[0] > (*a)[0];
    const double acc = ok ? ((*b)[1] - (*a)[1]) / ((*b)[0] - (*a)[0]) : NAN;
    const double spin = ok ? ((*b)[2] - (*a)[2]) / ((*b)[0] - (*a)[0]) : NAN;
    metrics[name_ + "_acceleration_m_per_s2"] = acc;
    if (b) metrics[name_ + "_speed_m_per_s"] = (*b)[4];
    if (has_spin_) metrics[name_ + "_spin_acceleration_rad_per_s2"] = spin;
    if (wall_.shape && b) metrics[name_ + "_slip_fraction"] = (*b)[4] > 0 ? (*b)[3] / (*b)[4] : (*b)[3];
    const std::string missing = ok ? "" : " (fewer than two samples in the window: null)";
    auto value = [&](double v) { return ok ? nlohmann::json(v) : nlohmann::json(nullptr); };
    if (ref_)
      errors.push_back({{"name", name_ + "_acceleration"},
                        {"norm", (*ref_ != 0 ? "|a / a_ref - 1|" : "|a| / |g|") + std::string(", a the centre-of-mass acceleration along ") +
                                     static_cast<char>('x' + axis_) + ", " + window + missing},
                        {"value", value(*ref_ != 0 ? std::abs(acc / *ref_ - 1) : std::abs(acc) / g_)},
                        {"reference", fmt::format("reference = {:.6g} m/s^2, the scene's analytic value", *ref_)}});
    if (spin_ref_)
      errors.push_back({{"name", name_ + "_spin_acceleration"},
                        {"norm", (*spin_ref_ != 0 ? "|alpha / alpha_ref - 1|" : "|alpha| in rad/s^2") +
                                     std::string(", alpha the angular acceleration about ") + static_cast<char>('x' + spin_) + ", " + window + missing},
                        {"value", value(*spin_ref_ != 0 ? std::abs(spin / *spin_ref_ - 1) : std::abs(spin))},
                        {"reference", fmt::format("reference_spin = {:.6g} rad/s^2, the scene's analytic value", *spin_ref_)}});
  }

 private:
  int dim_, axis_ = 0, spin_ = 2;
  SourceLocation where_;
  double g_, from_ = 0, to_ = 0;
  bool has_spin_ = false;
  std::set<std::int64_t> ids_;  // empty: every particle
  std::optional<double> ref_, spin_ref_;
  WallFrame wall_;
};

// What a body free of external forces and torques conserves, over the listed particles (default
// all; a clump's members sum to the clump exactly, by the parallel-axis theorem): the angular
// momentum about their centre of mass, Σ m d × v + c m r² ω, the kinetic energy, Σ ½ m v² +
// ½ c m r² ω², and their second moment of mass about the centre, Σ m |d|², which a rigid body
// keeps (c = 2/5 for spheres, 1/2 for discs). Errors: the largest drift from the first sample,
// |L − L0| / |L0|, |E / E0 − 1|, |J / J0 − 1|.
class ConservationProbe final : public Probe {
 public:
  ConservationProbe(const Scene& s, const ProbeSpec& spec) : dim_(s.domain.dim), where_(spec.where) {
    ProbeArgs a(s, spec, {}, {}, {"particles"});
    require_dem(s, spec);
    name_ = spec.name;
    const auto ids = particle_ids(a, "particles");
    ids_.insert(ids.begin(), ids.end());
  }
  void check_fields(const ParticleStore& store) const override { check_ids(store, {ids_.begin(), ids_.end()}, where_); }
  std::vector<std::string> columns() const override { return {"t", "Lx", "Ly", "Lz", "energy", "second_moment"}; }
  void sample(const ParticleStore& store, std::size_t, double t) override {
    std::vector<Kinematics> ks;
    for (std::size_t i : indices_of(store, ids_)) ks.push_back(kinematics(store, i, dim_));
    double M = 0;
    Vec3 X{0, 0, 0};
    for (const auto& k : ks)
      for (int c = 0; c < 3; ++c) X[c] += k.m * k.x[c], M += c == 0 ? k.m : 0;
    for (double& c : X) c /= M;
    const double cf = inertia_factor(dim_);
    Vec3 L{0, 0, 0};
    double E = 0, J = 0;
    for (const auto& k : ks) {
      const Vec3 d{k.x[0] - X[0], k.x[1] - X[1], k.x[2] - X[2]}, l = cross(d, k.v);
      const double I = cf * k.m * k.r * k.r;
      for (int c = 0; c < 3; ++c) L[c] += k.m * l[c] + I * k.w[c];
      E += 0.5 * k.m * dot(k.v, k.v) + 0.5 * I * dot(k.w, k.w);
      J += k.m * dot(d, d);
    }
    rows_.push_back({t, L[0], L[1], L[2], E, J});
  }
  void finish(nlohmann::json& metrics, nlohmann::json& errors) const override {
    if (rows_.empty()) return;
    const auto& r0 = rows_.front();
    const double L0 = std::sqrt(r0[1] * r0[1] + r0[2] * r0[2] + r0[3] * r0[3]);
    double dL = 0, dE = 0, dJ = 0;
    for (const auto& r : rows_) {
      double s = 0;
      for (int c = 1; c <= 3; ++c) s += (r[c] - r0[c]) * (r[c] - r0[c]);
      dL = std::max(dL, std::sqrt(s) / L0), dE = std::max(dE, std::abs(r[4] / r0[4] - 1)), dJ = std::max(dJ, std::abs(r[5] / r0[5] - 1));
    }
    metrics[name_ + "_angular_momentum"] = L0;
    metrics[name_ + "_energy_J"] = r0[4];
    const std::string over = fmt::format("max over {} samples", rows_.size());
    const std::string free = "conserved: its value at the first sample (no external force or torque)";
    errors.push_back({{"name", name_ + "_angular_momentum_drift"}, {"norm", "|L - L0| / |L0|, L about the centre of mass, " + over},
                      {"value", dL}, {"reference", free}});
    errors.push_back({{"name", name_ + "_energy_drift"}, {"norm", "|E / E0 - 1|, E the kinetic energy with rotation, " + over},
                      {"value", dE}, {"reference", free}});
    errors.push_back({{"name", name_ + "_rigidity"}, {"norm", "|J / J0 - 1|, J = sum of m |x - X|^2 about the centre of mass, " + over},
                      {"value", dJ}, {"reference", "a rigid body keeps its second moment of mass"}});
  }

 private:
  int dim_;
  SourceLocation where_;
  std::set<std::int64_t> ids_;  // empty: every particle
};

// A settled bed in a box container (`min`, `max`, its inside faces): per sample the kinetic
// energy with rotation, the potential energy in the scene's gravity, the packing fraction (the
// share of `grid`³ points, in the container shrunk by `margin`, up to the bed's top minus
// `margin`, that lie inside a particle; the top is the floor plus twice the mean height of the
// centres above it, the top of a level bed of uniform packing) and the particles that crossed a
// face of the container by more than a tenth of their radius (more than any wall contact
// overlaps). Errors at the last sample: the kinetic energy left over the potential energy the fall
// released since the first sample (at rest: 0), the packing's distance outside [packing_min,
// packing_max] (0 inside), the particles outside (0).
class BedProbe final : public Probe {
 public:
  BedProbe(const Scene& s, const ProbeSpec& spec) : dim_(s.domain.dim), gravity_(s.gravity) {
    using P = ParamSpec;
    ProbeArgs a(s, spec,
                {P::number("margin", "m", "how far outside the container a particle may be").defaults_to(0).at_least(0),
                 P::number("grid", "", "points per side of the packing grid").defaults_to(40),
                 P::number("packing_min", "", "the packing fraction must reach at least this"),
                 P::number("packing_max", "", "and at most this")},
                {"up"}, {"min", "max"});
    require_dem(s, spec);
    name_ = spec.name;
    for (const char* k : {"min", "max"}) {
      const auto v = a.list(k, "m");
      if (static_cast<int>(v.size()) != dim_)
        throw InputError(a.where(k), fmt::format("'{}' is a corner of the container: {} coordinates, got {}", k, dim_, v.size()));
      for (int c = 0; c < dim_; ++c) (k[1] == 'i' ? lo_ : hi_)[c] = v[c];
    }
    for (int c = 0; c < dim_; ++c)
      if (!(lo_[c] < hi_[c])) throw InputError(a.where("max"), fmt::format("the container is empty along axis {}: min {:g} >= max {:g}", c, lo_[c], hi_[c]));
    up_ = a.axis("up", dim_ - 1, dim_);
    margin_ = a.number("margin");
    const double g = a.number("grid");
    if (g != std::floor(g) || g < 2 || g > 200) throw InputError(a.where("grid"), fmt::format("grid is a whole number of points per side in 2..200, got {:g}", g));
    grid_ = static_cast<int>(g);
    pmin_ = a.number("packing_min");
    pmax_ = a.number("packing_max");
    if (!(pmin_ > 0 && pmin_ < pmax_ && pmax_ <= 1))
      throw InputError(a.where("packing_max"), fmt::format("the packing bounds need 0 < packing_min < packing_max <= 1, got {:g} and {:g}", pmin_, pmax_));
  }
  std::vector<std::string> columns() const override { return {"t", "kinetic_energy", "potential_energy", "packing", "outside", "top"}; }
  void sample(const ParticleStore& store, std::size_t, double t) override {
    const std::size_t n = store.size();
    std::vector<Kinematics> ks;
    double ke = 0, pe = 0, mean_up = 0, outside = 0;
    const double cf = inertia_factor(dim_);
    for (std::size_t i = 0; i < n; ++i) {
      const Kinematics k = kinematics(store, i, dim_);
      ke += 0.5 * k.m * dot(k.v, k.v) + 0.5 * cf * k.m * k.r * k.r * dot(k.w, k.w);
      pe -= k.m * (gravity_[0] * k.x[0] + gravity_[1] * k.x[1] + gravity_[2] * k.x[2]);
      mean_up += k.x[up_] / n;
      bool out = false;
      for (int c = 0; c < dim_; ++c) out = out || k.x[c] < lo_[c] + 0.9 * k.r || k.x[c] > hi_[c] - 0.9 * k.r;
      outside += out;
      ks.push_back(k);
    }
    const double top = lo_[up_] + 2 * (mean_up - lo_[up_]);
    // Grid points inside a particle, marked particle by particle over its bounding box.
    Vec3 a{0, 0, 0}, b{0, 0, 0}, h{1, 1, 1};
    for (int c = 0; c < dim_; ++c) a[c] = lo_[c] + margin_, b[c] = (c == up_ ? std::min(hi_[c], top) : hi_[c]) - margin_, h[c] = (b[c] - a[c]) / grid_;
    double packing = NAN;
    bool room = true;
    for (int c = 0; c < dim_; ++c) room = room && b[c] > a[c];
    if (room) {
      const int g = grid_, gz = dim_ == 3 ? g : 1;
      std::vector<char> in(static_cast<std::size_t>(g) * g * gz, 0);
      for (const auto& k : ks) {
        int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
        for (int c = 0; c < dim_; ++c) {
          lo[c] = std::max(0, static_cast<int>(std::floor((k.x[c] - k.r - a[c]) / h[c] - 0.5)));
          hi[c] = std::min(g - 1, static_cast<int>(std::ceil((k.x[c] + k.r - a[c]) / h[c] - 0.5)));
        }
        for (int i = lo[0]; i <= hi[0]; ++i)
          for (int j = lo[1]; j <= hi[1]; ++j)
            for (int l = lo[2]; l <= hi[2]; ++l) {
              const int idx[3] = {i, j, l};
              double d2 = 0;
              for (int c = 0; c < dim_; ++c) {
                const double d = a[c] + (idx[c] + 0.5) * h[c] - k.x[c];
                d2 += d * d;
              }
              if (d2 < k.r * k.r) in[(static_cast<std::size_t>(i) * g + j) * gz + l] = 1;
            }
      }
      packing = static_cast<double>(std::count(in.begin(), in.end(), 1)) / static_cast<double>(in.size());
    }
    rows_.push_back({t, ke, pe, packing, outside, top});
  }
  void finish(nlohmann::json& metrics, nlohmann::json& errors) const override {
    if (rows_.empty()) return;
    const auto &r0 = rows_.front(), &r = rows_.back();
    const double released = r0[2] - r[2], phi = r[3];
    metrics[name_ + "_kinetic_energy_J"] = r[1];
    metrics[name_ + "_released_energy_J"] = released;
    metrics[name_ + "_packing_fraction"] = phi;
    metrics[name_ + "_sampled_height_m"] = r[5] - lo_[up_] - 2 * margin_;
    metrics[name_ + "_outside"] = r[4];
    errors.push_back({{"name", name_ + "_kinetic_energy"},
                      {"norm", "kinetic energy (with rotation) at the end / potential energy released since the start"},
                      {"value", released > 0 ? nlohmann::json(r[1] / released) : nlohmann::json(nullptr)},
                      {"reference", "a bed at rest: 0"}});
    errors.push_back({{"name", name_ + "_packing"},
                      {"norm", fmt::format("distance of the packing fraction at the end ({} grid points per side in the bed's interior) "
                                           "outside [packing_min, packing_max]", grid_)},
                      {"value", std::isnan(phi) ? nlohmann::json(nullptr) : nlohmann::json(std::max({0.0, pmin_ - phi, phi - pmax_}))},
                      {"reference", fmt::format("a random packing: {:g} <= phi <= {:g}", pmin_, pmax_)}});
    errors.push_back({{"name", name_ + "_outside"}, {"norm", "particles across a face of the container by more than 0.1 r, at the end"},
                      {"value", r[4]}, {"reference", "none: 0"}});
  }
  std::string final_line() const override {
    if (rows_.empty()) return {};
    const auto& r = rows_.back();
    return fmt::format("{}: kinetic energy {:.3g} J of {:.3g} J released, packing {:.4f}, {:g} outside", name_, r[1], rows_.front()[2] - r[2], r[3], r[4]);
  }

 private:
  int dim_, up_ = 2, grid_ = 40;
  Vec3 gravity_;
  double lo_[3] = {0, 0, 0}, hi_[3] = {0, 0, 0}, margin_ = 0, pmin_ = 0, pmax_ = 1;
};

}  // namespace

std::unique_ptr<Probe> make_impact_probe(const RunModel& model, const ProbeSpec& spec) {
  return std::make_unique<ImpactProbe>(model.scene(), spec);
}

std::unique_ptr<Probe> make_separation_probe(const RunModel& model, const ProbeSpec& spec) {
  return std::make_unique<SeparationProbe>(model.scene(), spec);
}

std::unique_ptr<Probe> make_acceleration_probe(const RunModel& model, const ProbeSpec& spec) {
  return std::make_unique<AccelerationProbe>(model.scene(), spec);
}

std::unique_ptr<Probe> make_conservation_probe(const RunModel& model, const ProbeSpec& spec) {
  return std::make_unique<ConservationProbe>(model.scene(), spec);
}

std::unique_ptr<Probe> make_bed_probe(const RunModel& model, const ProbeSpec& spec) {
  return std::make_unique<BedProbe>(model.scene(), spec);
}

}  // namespace cf
