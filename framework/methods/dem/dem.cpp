#include "methods/dem/dem.hpp"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "core/errors.hpp"
#include "core/pair_slabs.hpp"
#include "geometry/fill.hpp"
#include "methods/dem/bond_placement.hpp"
#include "methods/dem/clump_seeding.hpp"
#include "methods/dem/contact_graph.hpp"
#include "methods/make_method.hpp"
#include "neighbors/neighbor_search.hpp"
#include "plugin/registry.hpp"

namespace cf {
namespace {

constexpr std::size_t kBlock = 32;  // particles per block; a block's contacts make the batches (in L1)
constexpr std::size_t kAhead = 4;                // particles ahead whose contact state is prefetched
constexpr int kSortEvery = 8;                    // neighbour rebuilds per particle sort
constexpr std::int32_t kEmpty = -1;              // a free contact slot
constexpr std::uint32_t kWall = UINT32_MAX;      // batch partner index of a wall contact
inline std::int32_t wall_partner(int w) { return -2 - w; }  // slot partner code of wall w

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
double uniform01(std::uint64_t& state) { return static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53; }

// One per-contact state array of a law, held per particle slot in the store.
struct StateField {
  std::string name;  // in the store
  int comps = 1;     // per contact
  bool odd = false;  // a vector or angular quantity of i relative to j: negated when i and j swap
  double* data = nullptr;
};

struct LawUse {
  ContactLaw* law = nullptr;
  std::vector<int> fields;  // indices into Dem::fields_, declaration order
};

struct PairType {
  ContactPair kind = ContactPair::particle_particle;
  std::string label;
  std::vector<LawUse> laws;
  std::vector<int> fields;  // all fields of its laws, in order (batch state arrays)
  bool bonds = false;
  double bond_gap = -1;
  ContactStiffness k;
};

// The contacts of one pair type gathered from a block of particles, handed to its laws when full.
struct Buffer {
  static constexpr std::size_t kCap = 4 * kBlock;
  std::size_t n = 0;
  std::vector<double> normal, overlap, rv, rw, ai, aj, meff, reff, rmin, force, ti, tj;
  std::vector<std::uint8_t> fresh, bonded;
  std::vector<std::uint32_t> i, j;
  std::vector<std::size_t> slot;
  std::vector<std::vector<double>> state;  // per field of the pair type, comps[f] per contact
  std::vector<double*> state_ptr;
  void size(int dim, int spin, const std::vector<int>& comps) {
    if (!normal.empty()) return;
    for (auto* v : {&normal, &rv, &ai, &aj, &force}) v->resize(kCap * dim);
    for (auto* v : {&rw, &ti, &tj}) v->resize(kCap * spin);
    for (auto* v : {&overlap, &meff, &reff, &rmin}) v->resize(kCap);
    fresh.resize(kCap), bonded.resize(kCap), i.resize(kCap), j.resize(kCap), slot.resize(kCap);
    state.resize(comps.size());
    for (std::size_t f = 0; f < comps.size(); ++f) state[f].resize(kCap * comps[f]), state_ptr.push_back(state[f].data());
  }
  std::size_t bytes() const {
    std::size_t b = 0;
    for (const auto* v : {&normal, &overlap, &rv, &rw, &ai, &aj, &meff, &reff, &rmin, &force, &ti, &tj}) b += 8 * v->size();
    for (const auto& v : state) b += 8 * v.size();
    return b + 2 * kCap + 8 * kCap + 8 * kCap;  // fresh, bonded; i, j; slot
  }
};

using Quat = std::array<double, 4>;  // w, x, y, z

Quat qmul(const Quat& a, const Quat& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3], a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1], a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}
// R(q) v, and R(q)ᵀ v.
Vec3 rotate(const Quat& q, const Vec3& v, bool transpose = false) {
  const Quat c = transpose ? Quat{q[0], -q[1], -q[2], -q[3]} : q;
  const Quat p = qmul(qmul(c, {0, v[0], v[1], v[2]}), {c[0], -c[1], -c[2], -c[3]});
  return {p[1], p[2], p[3]};
}
Quat quat_from_matrix(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  return {q.w(), q.x(), q.y(), q.z()};
}

// One clump: its constants and its state (mirrored on the members' fields every step). In 2D a
// clump turns about z alone: inertia {0, 0, I_z}, W {0, 0, ω}, q a rotation about z.
struct Body {
  double mass = 0;
  Vec3 inertia{0, 0, 0};  // principal moments
  Vec3 X{0, 0, 0}, V{0, 0, 0}, W{0, 0, 0};
  Quat q{1, 0, 0, 0};
  std::vector<std::int64_t> ids;
};

template <int D>
class Dem final : public Method {
  static constexpr int S = D == 3 ? 3 : 1;  // angular components
  static constexpr int W = D + S;           // slab width: force, torque

 public:
  explicit Dem(const RunModel& model);
  void setup(ParticleStore& store) override;
  bool begin_step(ParticleStore& store) override;
  StepStats advance(ParticleStore& store) override;
  void resume(ParticleStore& store) override;
  void skip_set_up_stages() override { skip_stages_ = true; }
  void restore_state(const std::map<std::string, double>& saved) override;
  std::map<std::string, double> saved_state() const override;
  MethodClock& clock() override { return clock_; }
  void explain(std::ostream& out) const override;
  std::string placement_words() const;  // which pairs the standing time bonded, for --explain
  std::size_t auxiliary_bytes() const override {
    std::size_t b = search_.allocated_bytes() + slabs_.bytes() + 8 * near_.capacity() + entry_slot_.capacity();
    for (const auto& tb : tbuf_)
      for (const auto& buf : tb) b += buf.bytes();
    return b;
  }
  std::size_t material_particle_count() const override { return n_; }
  std::map<std::string, std::size_t> particle_counts() const override { return {{"grains", n_}}; }
  std::map<std::string, double> metrics() const override;
  std::vector<std::string> warnings() const override { return warnings_; }

 private:
  void declare(ParticleStore& store);
  void bind(ParticleStore& store);
  void migrate_slots();
  void index_entries();
  void contact_forces(double t, double dt, bool bond_pass);
  void flush(Buffer& b, const PairType& pt, double* slab, double dt) const;
  void wall_state(int w, double t, Vec3& shift, Vec3& vel) const;
  void near_walls(const std::vector<Vec3>& shift);
  double wall_distance(int w, const Vec3& shift, const double* x, double* normal) const;
  int pair_index(int mi, int other, bool wall) const { return pair_of_[mi * (nm_ + nw_) + (wall ? nm_ + other : other)]; }
  double inertia_factor() const { return D == 3 ? 0.4 : 0.5; }  // I = c m r²: solid sphere, disc
  [[noreturn]] void fail(const std::string& what, std::size_t i, double dt);
  void seed_standing_time_clumps();
  void setup_clumps();
  bool has_clumps() const { return !clumps_.empty() || scene_.dem.standing_time.given; }
  void body_forces();
  void start_forces();
  void sort_and_build(ParticleStore& store);
  void settle_stage(ParticleStore& store);
  void set_stage(bool settling);
  void refresh_index();
  void place_members(const Body& b);
  void kick_body(Body& b, double half);
  double body_mass(std::size_t i) const { return clump_ && clump_[i] >= 0 ? bodies_[clump_[i]].mass : m_[i]; }
  bool free_particle(std::size_t i) const { return !clump_ || clump_[i] < 0; }

  const RunModel& model_;
  const Scene& scene_;
  // The rigid clumps: dem.clumps of the scene, then those the standing-time set-up seeds (or, in a
  // resumed run, those its checkpoint's clump field holds).
  std::vector<ClumpSpec> clumps_;
  NeighborSearch search_;
  PairSlabs slabs_;
  MethodClock clock_;
  int nm_ = 0, nw_ = 0, K_ = 0;
  std::size_t n_ = 0;
  double r_max_ = 0, skin_ = 0, dt_ = 0, dt_crit_ = 0;
  std::string limiter_;
  bool bonds_ = false;
  std::vector<PairType> pairs_;
  std::vector<int> pair_of_;
  std::vector<StateField> fields_;
  bool overflow_ = false;
  int builds_since_sort_ = 0;  // checkpointed: a resumed run sorts at the same rebuilds
  std::vector<std::vector<Buffer>> tbuf_;  // per thread, per pair type
  // The walls each particle may touch until the next rebuild: bit w of word w / 64 of its row when
  // wall w is within r + skin of the particle's build position, the wall where it stood at
  // wall_shift_built_. A particle moves at most skin/2 (plus one step's drift) before the list is
  // rebuilt, and a wall at most skin/4 before these rows are (the distances are 1-Lipschitz), so no
  // contact is missed. Found again after each rebuild; they change no result, only the work.
  int wall_words_ = 0;
  std::vector<std::uint64_t> near_;
  std::vector<Vec3> wall_shift_built_;
  bool near_valid_ = false;
  // The slot of each listed pair's contact as last seen (−1: none), so that a step finds a pair's
  // history without searching the slots; a hint, checked against the slot's partner before use
  // (a slot freed since then may hold another partner). Found again after each rebuild.
  std::vector<std::int8_t> entry_slot_;
  // Walls that are half-spaces: their point and the solid's unit outward normal, taken once.
  struct HalfSpace {
    bool flat = false;
    Vec3 point{0, 0, 0}, normal{0, 0, 0};
  };
  std::vector<HalfSpace> half_spaces_;
  std::vector<Vec3> wshift_, wvel_;  // the walls' state at the step's time (kept: no allocation per step)
  std::vector<char> wactive_;
  std::vector<Body> bodies_;
  std::vector<std::uint32_t> index_of_;  // particle id → index, refreshed after every reorder
  std::int32_t* clump_ = nullptr;        // clump of each particle, −1: none
  double *offset_ = nullptr, *orient_ = nullptr, *body_ = nullptr;
  // The standing-time set-up's figures (dem.standing_time), for metrics and --explain.
  dem::StandingTimeState standing_{};
  double clumped_target_ = 0;  // N_h
  std::size_t clumps_requested_ = 0, clumps_made_ = 0, bonds_placed_ = 0;
  // bond_placement: flocculated — per particle id, whether it is flocculated (read by the start-of-run
  // bond pass only); empty: every free pair bonds.
  std::vector<std::uint8_t> flocculated_;
  // bond_placement: across_clumps — a clumped particle keeps its bonds to particles outside its clump.
  const bool bonds_across_clumps_ =
      scene_.dem.standing_time.given && scene_.dem.standing_time.bond_placement == StandingTimeSpec::BondPlacement::across_clumps;
  double flocculated_target_ = 0;  // N_f
  std::size_t flocs_requested_ = 0, flocs_made_ = 0;
  std::vector<std::string> warnings_;
  // The settle stage (scene settle:): while it runs the walls hold still and only the walls of its
  // stage are there (wall_on_); its figures go to the metrics and the checkpoints.
  bool settling_ = false, skip_stages_ = false;
  std::vector<std::uint8_t> wall_on_;
  std::map<std::string, double> settle_figures_;

  double *x_, *v_, *w_, *r_, *m_, *f_, *t_, *x_build_;
  std::int32_t *mat_, *partner_;
  std::uint8_t* bonded_ = nullptr;
  std::int64_t* id_;
};

template <int D>
double max_radius(const Scene& s) {
  double r = 0;
  for (const auto& reg : s.regions) r = std::max(r, reg.radius_max);
  return r;
}

template <int D>
Dem<D>::Dem(const RunModel& model)
    : model_(model),
      scene_(model.scene()),
      clumps_(scene_.dem.clumps),
      search_(scene_.domain, 2 * max_radius<D>(scene_),
              scene_.dem.skin > 0 ? scene_.dem.skin : 0.2 * max_radius<D>(scene_), NeighborSearch::Pairs::half),
      nm_(static_cast<int>(scene_.materials.size())),
      nw_(static_cast<int>(scene_.dem.walls.size())),
      K_(scene_.dem.max_contacts > 0 ? scene_.dem.max_contacts : (D == 3 ? 12 : 6)),
      r_max_(max_radius<D>(scene_)),
      skin_(search_.radius() - 2 * r_max_),
      wall_words_((nw_ + 63) / 64) {
  pair_of_.assign(nm_ * (nm_ + nw_), -1);
  double gap = 0;
  const Scene& scene = scene_;
  for (const DemPair& dp : model.dem_pairs()) {
    const int a = dp.material, b = dp.wall ? nm_ + dp.other : dp.other;
    // Several laws of one pair (the scene lists them one after another) act in parallel.
    const bool more = pair_of_[a * (nm_ + nw_) + b] >= 0;
    PairType fresh;
    PairType& pt = more ? pairs_[pair_of_[a * (nm_ + nw_) + b]] : fresh;
    pt.kind = dp.wall ? ContactPair::particle_wall : ContactPair::particle_particle;
    pt.label = dp.label;
    LawUse use;
    use.law = dp.law.get();
    for (const FieldSpec& fs : dp.plugin->info.fields) {
      const std::string name = dp.plugin->info.name + "." + fs.name;
      int idx = -1;
      for (std::size_t k = 0; k < fields_.size(); ++k)
        if (fields_[k].name == name) idx = static_cast<int>(k);
      if (idx < 0) {
        const int c = fs.components == FieldSpec::kVector ? D : fs.components == FieldSpec::kSpin ? S : fs.components;
        fields_.push_back({name, c, fs.components == FieldSpec::kVector || fs.components == FieldSpec::kSpin, nullptr});
        idx = static_cast<int>(fields_.size()) - 1;
      }
      use.fields.push_back(idx);
      pt.fields.push_back(idx);
    }
    pt.laws.push_back(use);
    pt.bond_gap = std::max(more ? pt.bond_gap : -1.0, dp.law->bond_gap());
    pt.bonds = pt.bond_gap >= 0;
    const ContactStiffness k = dp.law->stiffness();  // springs in parallel add
    pt.k.normal += k.normal, pt.k.shear += k.shear;
    bonds_ |= pt.bonds;
    gap = std::max(gap, pt.bond_gap);
    if (more) continue;
    const int idx = static_cast<int>(pairs_.size());
    pairs_.push_back(std::move(pt));
    pair_of_[a * (nm_ + nw_) + b] = idx;
    if (!dp.wall) pair_of_[b * (nm_ + nw_) + a] = idx;
  }
  if (gap > 0) search_ = NeighborSearch(scene.domain, 2 * r_max_ + gap, search_.radius() - 2 * r_max_, NeighborSearch::Pairs::half);
  half_spaces_.resize(nw_);
  for (int w = 0; w < nw_; ++w)
    half_spaces_[w].flat = scene.dem.walls[w].shape->half_space(half_spaces_[w].point, half_spaces_[w].normal);
}

template <int D>
void Dem<D>::declare(ParticleStore& s) {
  auto f = [&](const std::string& name, int comps, bool out, bool restart, FieldType t = FieldType::f64) {
    s.declare({name, t, comps, out, restart, "dem"});
  };
  f("position", D, true, true);
  f("velocity", D, true, true);
  f("angular_velocity", S, true, true);
  f("radius", 1, true, true);
  f("mass", 1, false, true);
  f("group", 1, true, true, FieldType::i32);  // the index of its material (the word SPH uses too)
  // The forces of the step's end start the next step (velocity Verlet): a resumed run needs them.
  f("force", D, false, true);
  f("torque", S, false, true);
  f("position_at_build", D, false, true);
  f("contact.partner", K_, false, true, FieldType::i32);
  if (bonds_) f("contact.bonded", K_, false, true, FieldType::u8);
  for (const auto& sf : fields_) s.declare({sf.name, FieldType::f64, sf.comps * K_, false, true, sf.name.substr(0, sf.name.find('.'))});
  if (has_clumps()) {
    f("clump", 1, true, true, FieldType::i32);
    f("clump.offset", D, false, true);     // the member's offset in the clump's principal frame
    f("clump.orientation", 4, true, true);  // the clump's quaternion (w, x, y, z), on each member
    // The clump's centre and velocity, principal moments and mass, on each member: a resumed run
    // takes them as they were instead of summing them again from the members (other rounding).
    f("clump.body", 10, false, true);
  }
}

template <int D>
void Dem<D>::bind(ParticleStore& s) {
  x_ = s.f64("position"), v_ = s.f64("velocity"), w_ = s.f64("angular_velocity"), r_ = s.f64("radius");
  m_ = s.f64("mass"), f_ = s.f64("force"), t_ = s.f64("torque"), x_build_ = s.f64("position_at_build");
  mat_ = s.i32("group"), partner_ = s.i32("contact.partner"), id_ = s.ids();
  if (bonds_) bonded_ = s.u8("contact.bonded");
  for (auto& sf : fields_) sf.data = s.f64(sf.name);
  if (has_clumps()) {
    clump_ = s.i32("clump"), offset_ = s.f64("clump.offset"), orient_ = s.f64("clump.orientation");
    body_ = s.f64("clump.body");
  }
}

template <int D>
void Dem<D>::refresh_index() {
  index_of_.resize(n_);
  for (std::size_t i = 0; i < n_; ++i) index_of_[id_[i]] = static_cast<std::uint32_t>(i);
}

// Members follow their clump: x = X + R o, v = V + ω × (x − X), ω the clump's.
template <int D>
void Dem<D>::place_members(const Body& b) {
  for (std::int64_t id : b.ids) {
    const std::size_t i = index_of_[id];
    const Vec3 d = rotate(b.q, {offset_[i * D], offset_[i * D + 1], D == 3 ? offset_[i * 3 + 2] : 0.0});
    const Vec3 wd = {b.W[1] * d[2] - b.W[2] * d[1], b.W[2] * d[0] - b.W[0] * d[2], b.W[0] * d[1] - b.W[1] * d[0]};
    for (int a = 0; a < D; ++a) x_[i * D + a] = b.X[a] + d[a], v_[i * D + a] = b.V[a] + wd[a];
    for (int a = 0; a < S; ++a) w_[i * S + a] = b.W[3 - S + a];
    for (int a = 0; a < 4; ++a) orient_[i * 4 + a] = b.q[a];
    for (int a = 0; a < 3; ++a) body_[i * 10 + a] = b.X[a], body_[i * 10 + 3 + a] = b.V[a], body_[i * 10 + 6 + a] = b.inertia[a];
    body_[i * 10 + 9] = b.mass;
  }
}

// Half a kick of a clump by the force and torque on its first member (each member holds the
// clump's): V += h F/M, L += h T with L = R I Rᵀ ω (2D: ω += h T / I_z).
template <int D>
void Dem<D>::kick_body(Body& b, double half) {
  const std::size_t i0 = index_of_[b.ids[0]];
  for (int a = 0; a < D; ++a) b.V[a] += half * f_[i0 * D + a] / b.mass;
  if constexpr (D == 2) {
    b.W[2] += half * t_[i0] / b.inertia[2];
  } else {
    Vec3 pi = rotate(b.q, b.W, true);
    for (int a = 0; a < 3; ++a) pi[a] *= b.inertia[a];
    Vec3 L = rotate(b.q, pi);
    for (int a = 0; a < 3; ++a) L[a] += half * t_[i0 * 3 + a];
    Vec3 w = rotate(b.q, L, true);
    for (int a = 0; a < 3; ++a) w[a] /= b.inertia[a];
    b.W = rotate(b.q, w);
  }
}

// Each clump's force and torque about its centre, from its members' contact forces and torques
// (already in f_, t_ with the members' weight), put on every member.
template <int D>
void Dem<D>::body_forces() {
  for (const Body& b : bodies_) {
    Vec3 F{0, 0, 0}, T{0, 0, 0};
    for (std::int64_t id : b.ids) {
      const std::size_t i = index_of_[id];
      const double* f = f_ + i * D;
      Vec3 d{0, 0, 0}, fi{0, 0, 0};
      for (int a = 0; a < D; ++a) d[a] = x_[i * D + a] - b.X[a], fi[a] = f[a], F[a] += f[a];
      for (int a = 0; a < S; ++a) T[3 - S + a] += t_[i * S + a];
      T[0] += d[1] * fi[2] - d[2] * fi[1], T[1] += d[2] * fi[0] - d[0] * fi[2], T[2] += d[0] * fi[1] - d[1] * fi[0];
    }
    for (std::int64_t id : b.ids) {
      const std::size_t i = index_of_[id];
      for (int a = 0; a < D; ++a) f_[i * D + a] = F[a];
      for (int a = 0; a < S; ++a) t_[i * S + a] = T[3 - S + a];
    }
  }
}

// dem.standing_time: N_h = N (N_h/N) of (4-23) with N the particle count, seeded as clumps of the
// touching particles; they join dem.clumps and become rigid bodies by the same path.
template <int D>
void Dem<D>::seed_standing_time_clumps() {
  const StandingTimeSpec& st = scene_.dem.standing_time;
  if (!st.given) return;
  standing_ = dem::evaluate(st.inputs, st.time);
  clumped_target_ = standing_.clumped_fraction * static_cast<double>(n_);
  const auto touching = dem::touching_pairs(scene_.domain, x_, r_, n_, st.clump_gap);
  const auto graph = dem::make_contact_graph(touching, n_);
  dem::ClumpSeeding seeding;
  try {
    seeding = dem::seed_clumps(graph, scene_.domain, x_, clumped_target_, st.clump_size, scene_.seed);
  } catch (const InputError& e) {
    throw InputError(st.where, e.what());
  }
  clumps_requested_ = seeding.requested, clumps_made_ = seeding.clumps();
  for (std::size_t k = 0; k < clumps_made_; ++k) {
    ClumpSpec spec;
    spec.where = st.where;
    spec.members.assign(seeding.members.begin() + k * st.clump_size, seeding.members.begin() + (k + 1) * st.clump_size);
    clumps_.push_back(std::move(spec));
  }
  if (clumps_made_ < clumps_requested_)
    warnings_.push_back(fmt::format("dem.standing_time: made {} of the {} clumps of {} particles asked for (N_h = {:.1f} of {} "
                                    "particles): too few free touching particles; raise dem.standing_time.clump_gap or pack "
                                    "the bed denser",
                                    clumps_made_, clumps_requested_, st.clump_size, clumped_target_, n_));
  if (st.bond_placement != StandingTimeSpec::BondPlacement::flocculated) return;
  flocculated_target_ = standing_.flocculated_fraction * static_cast<double>(n_);
  dem::ClumpSeeding flocs;
  try {
    // Its own stream of seeds: the clumps' stream would first redraw the clumps' seeds.
    flocs = dem::seed_flocs(touching, seeding.clump_of, scene_.domain, x_, flocculated_target_, st.floc_size,
                            scene_.seed ^ 0x9e3779b97f4a7c15ull);
  } catch (const InputError& e) {
    throw InputError(st.where, e.what());
  }
  flocs_requested_ = flocs.requested, flocs_made_ = flocs.clumps();
  flocculated_.assign(n_, 0);  // ids are still the creation order here (as for the clumps)
  for (std::uint32_t i : flocs.members) flocculated_[i] = 1;
  if (flocs_made_ < flocs_requested_)
    warnings_.push_back(fmt::format("dem.standing_time: made {} of the {} flocs of {} particles asked for (N_f = {:.1f} of {} "
                                    "particles): too few free touching particles; raise dem.standing_time.clump_gap or pack "
                                    "the bed denser",
                                    flocs_made_, flocs_requested_, st.floc_size, flocculated_target_, n_));
}

template <int D>
void Dem<D>::setup_clumps() {
  const auto& specs = clumps_;
  if (clump_) std::fill_n(clump_, n_, -1);
  if (specs.empty()) return;
  for (std::size_t c = 0; c < specs.size(); ++c) {
    Body b;
    std::vector<Vec3> xs;
    std::vector<double> ms, rs;
    Vec3 p{0, 0, 0};
    double mtot = 0;
    // In id order: a resumed run rebuilds the member lists from the clump field in that order, and
    // the sums over members must come out the same.
    std::vector<std::int64_t> members = specs[c].members;
    std::sort(members.begin(), members.end());
    for (std::int64_t id : members) {
      if (id >= static_cast<std::int64_t>(n_))
        throw InputError(specs[c].where, fmt::format("particle {} does not exist: the regions create ids 0 to {}", id, n_ - 1));
      const std::size_t i = static_cast<std::size_t>(id);  // ids are still the creation order here
      if (clump_[i] >= 0)
        throw InputError(specs[c].where, fmt::format("particle {} is already in clump {}; a particle belongs to one clump", id, clump_[i]));
      clump_[i] = static_cast<std::int32_t>(c);
      b.ids.push_back(id);
      xs.push_back({x_[i * D], x_[i * D + 1], D == 3 ? x_[i * 3 + 2] : 0.0});
      ms.push_back(m_[i]), rs.push_back(r_[i]);
      for (int a = 0; a < D; ++a) p[a] += m_[i] * v_[i * D + a];
      mtot += m_[i];
    }
    // The members' spin, the same for all in a region, becomes the clump's.
    const std::size_t i0 = static_cast<std::size_t>(b.ids[0]);
    const RigidBody rb = rigid_body(xs, ms, rs, D);
    b.mass = rb.mass, b.inertia = rb.principal, b.X = rb.centre;
    for (int a = 0; a < S; ++a) b.W[3 - S + a] = w_[i0 * S + a];
    Eigen::Matrix3d R;
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a) R(a, k) = rb.axes[k][a];
    b.q = quat_from_matrix(R);
    for (int a = 0; a < D; ++a) b.V[a] = p[a] / mtot;
    for (std::size_t k = 0; k < b.ids.size(); ++k) {
      const std::size_t i = static_cast<std::size_t>(b.ids[k]);
      const Vec3 o = rotate(b.q, {xs[k][0] - b.X[0], xs[k][1] - b.X[1], xs[k][2] - b.X[2]}, true);
      for (int a = 0; a < D; ++a) offset_[i * D + a] = o[a];
    }
    bodies_.push_back(std::move(b));
  }
  refresh_index();
  for (const Body& b : bodies_) place_members(b);
}

template <int D>
void Dem<D>::wall_state(int w, double t, Vec3& shift, Vec3& vel) const {
  const VelocityProgram& prog = scene_.dem.walls[w].motion;
  if (settling_) {  // held at the start: the prescribed motions begin with the run proper
    shift = prog.empty() ? Vec3{0, 0, 0} : prog.displacement(0), vel = {0, 0, 0};
    return;
  }
  shift = prog.empty() ? Vec3{0, 0, 0} : prog.displacement(t);
  vel = prog.empty() ? Vec3{0, 0, 0} : prog.at(t);
}

// Distance from the centre x to wall w (positive on the particles' side) and, when the particle
// can touch it, the unit normal from the centre towards the wall.
template <int D>
double Dem<D>::wall_distance(int w, const Vec3& shift, const double* x, double* normal) const {
  const WallSpec& ws = scene_.dem.walls[w];
  Vec3 p{0, 0, 0};
  for (int a = 0; a < D; ++a) p[a] = x[a] - shift[a];
  if (const HalfSpace& h = half_spaces_[w]; h.flat) {
    const double sd = (p[0] - h.point[0]) * h.normal[0] + (p[1] - h.point[1]) * h.normal[1] + (p[2] - h.point[2]) * h.normal[2];
    const double dist = ws.inside ? -sd : sd;
    if (normal && dist < r_max_)
      for (int a = 0; a < D; ++a) normal[a] = ws.inside ? h.normal[a] : -h.normal[a];
    return dist;
  }
  const double sd = ws.shape->signed_distance(p);
  const double dist = ws.inside ? -sd : sd;
  if (normal && dist < r_max_) {
    Vec3 on, nrm;
    ws.shape->closest_point(p, on, nrm);
    for (int a = 0; a < D; ++a) normal[a] = ws.inside ? nrm[a] : -nrm[a];
  }
  return dist;
}

template <int D>
void Dem<D>::near_walls(const std::vector<Vec3>& shift) {
  near_.assign(n_ * wall_words_, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_; ++i)
    for (int w = 0; w < nw_; ++w)
      if (wall_distance(w, shift[w], x_build_ + i * D, nullptr) < r_[i] + skin_)
        near_[i * wall_words_ + w / 64] |= std::uint64_t{1} << (w % 64);
  wall_shift_built_ = shift;
  near_valid_ = true;
}

template <int D>
void Dem<D>::setup(ParticleStore& store) {
  declare(store);
  struct Seed {
    Vec3 x, v, w;
    double r;
    std::int32_t mat;
    int region;
  };
  std::vector<Seed> seeds;
  for (std::size_t ri = 0; ri < scene_.regions.size(); ++ri) {
    const RegionSpec& reg = scene_.regions[ri];
    std::uint64_t rng = scene_.seed * 0x100000001B3ULL + ri;
    std::vector<Vec3> pts = reg.points;
    if (!reg.has_points) {
      Lattice lattice;
      lattice.dim = D;
      lattice.spacing = reg.spacing > 0 ? reg.spacing : 2.1 * reg.radius_max;
      lattice.offset = reg.offset;
      std::vector<const Shape*> minus;
      for (const auto& m : reg.minus) minus.push_back(m.get());
      pts = fill_region(lattice, *reg.shape, minus);
      if (pts.empty())
        throw InputError(reg.where, fmt::format("region '{}' holds no particle at spacing {:g} m", reg.name, lattice.spacing));
    }
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const Vec3& p = pts[k];
      // `minus` takes given points out too: a settled bed struck off at the container's rim.
      if (reg.has_points &&
          std::any_of(reg.minus.begin(), reg.minus.end(), [&](const auto& m) { return m->signed_distance(p) < 0; }))
        continue;
      Seed sd{p, reg.velocity, reg.angular_velocity, reg.radius_min, reg.material, static_cast<int>(ri)};
      if (reg.jitter > 0)
        for (int a = 0; a < D; ++a) sd.x[a] += (2 * uniform01(rng) - 1) * reg.jitter;
      if (reg.point_radii_given) sd.r = reg.point_radii[k];
      else if (reg.radius_max > reg.radius_min) sd.r = reg.radius_min + (reg.radius_max - reg.radius_min) * uniform01(rng);
      if (!scene_.domain.inside(sd.x.data()))
        throw InputError(reg.where, fmt::format("region '{}' has a particle outside the domain (at [{:g}, {:g}, {:g}])", reg.name,
                                                sd.x[0], sd.x[1], sd.x[2]));
      seeds.push_back(sd);
    }
  }
  n_ = seeds.size();
  store.resize(n_);
  bind(store);
  for (std::size_t i = 0; i < n_; ++i) {
    const Seed& sd = seeds[i];
    for (int a = 0; a < D; ++a) x_[i * D + a] = sd.x[a], v_[i * D + a] = sd.v[a];
    for (int a = 0; a < S; ++a) w_[i * S + a] = sd.w[a];
    r_[i] = sd.r;
    const double rho = scene_.materials[sd.mat].density;
    // Discs are cylinders of unit thickness (1 m), as in PFC's 2D codes.
    m_[i] = D == 3 ? rho * 4.0 / 3.0 * M_PI * sd.r * sd.r * sd.r : rho * M_PI * sd.r * sd.r;
    mat_[i] = sd.mat;
    std::fill_n(partner_ + i * K_, K_, kEmpty);
  }
  const bool settle = scene_.settle.given && !skip_stages_;
  set_stage(settle);
  if (clump_) std::fill_n(clump_, n_, -1);
  // Clumps and bonds are made in the packed bed: after the settle stage when there is one.
  if (!scene_.settle.given) {
    seed_standing_time_clumps();
    setup_clumps();
  }
  // A particle that starts deep in a wall or behind it would be shot out or trapped: refuse it.
  // An overlap of less than half its radius is a resting contact (a settled bed given as points).
  for (int w = 0; w < nw_; ++w) {
    if (!wall_on_[w] || !(0 < scene_.dem.walls[w].active_until)) continue;
    Vec3 shift, vel;
    wall_state(w, 0, shift, vel);
    for (std::size_t i = 0; i < n_; ++i) {
      const double d = wall_distance(w, shift, x_ + i * D, nullptr);
      if (d < 0.5 * r_[i]) {
        const WallSpec& ws = scene_.dem.walls[w];
        throw InputError(ws.where, fmt::format("wall '{}' overlaps particle {} of region '{}' at the start (centre [{:g}, {:g}, "
                                               "{:g}], distance {:g} m < half its radius, {:g} m{}): move the wall or the region",
                                               ws.name, i, scene_.regions[seeds[i].region].name, x_[i * D], x_[i * D + 1],
                                               D == 3 ? x_[i * D + 2] : 0.0, d, 0.5 * r_[i],
                                               d < 0 ? ", the centre is on the wall's far side" : ""));
      }
    }
  }
  // The critical step from the stiffest contact and the smallest mass: translation sqrt(m/k_n),
  // rotation sqrt(I/(r² k_s)) = sqrt(c m / k_s).
  double m_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n_; ++i) m_min = std::min(m_min, m_[i]);
  dt_crit_ = std::numeric_limits<double>::infinity();
  for (const auto& pt : pairs_) {
    if (pt.k.normal > 0) dt_crit_ = std::min(dt_crit_, std::sqrt(m_min / pt.k.normal));
    if (pt.k.shear > 0) dt_crit_ = std::min(dt_crit_, std::sqrt(inertia_factor() * m_min / pt.k.shear));
  }
  dt_ = scene_.dem.safety_factor * dt_crit_, limiter_ = "critical";
  if (scene_.time.dt_max > 0 && scene_.time.dt_max < dt_) dt_ = scene_.time.dt_max, limiter_ = "dt_max";
  if (!std::isfinite(dt_))
    throw InputError(SourceLocation{scene_.file, 0, 0, "time.dt_max"},
                     "no contact law has a stiffness to set the time step: give time.dt_max");

  sort_and_build(store);
  if (settle) {
    settle_stage(store);
    seed_standing_time_clumps();
    setup_clumps();
    sort_and_build(store);
  }
  if (bonds_) contact_forces(0, 0, true);
  flocculated_ = {};  // read by that bond pass alone
  if (bonded_)
    for (std::size_t g = 0; g < n_ * K_; ++g) bonds_placed_ += partner_[g] != kEmpty && bonded_[g];
  start_forces();
}

template <int D>
void Dem<D>::sort_and_build(ParticleStore& store) {
  auto order = search_.sorted_order(x_, n_);
  store.reorder(order);
  bind(store);
  builds_since_sort_ = 0;
  std::copy(x_, x_ + n_ * D, x_build_);
  search_.build(x_build_, n_);
  near_valid_ = false;
  refresh_index();
  index_entries();
}

// The forces of the current positions, which the first step of velocity Verlet starts from.
template <int D>
void Dem<D>::start_forces() {
  contact_forces(clock_.time, 0, false);
  for (std::size_t i = 0; i < n_; ++i) {
    for (int a = 0; a < D; ++a) f_[i * D + a] = slabs_.sum(i, a) + m_[i] * scene_.gravity[a];
    for (int a = 0; a < S; ++a) t_[i * S + a] = slabs_.sum(i, D + a);
  }
  body_forces();
}

template <int D>
void Dem<D>::set_stage(bool settling) {
  settling_ = settling;
  wall_on_.assign(nw_, 1);
  for (int w = 0; w < nw_; ++w) {
    const WallSpec::Stage st = scene_.dem.walls[w].stage;
    wall_on_[w] = st == WallSpec::Stage::both || (st == WallSpec::Stage::settle) == settling;
  }
}

// The settle stage: the particles fall with the walls held until the mean kinetic energy per
// particle (translation and rotation), having risen above the bound, falls below it, or until
// max_time. Then the bed is struck off level, the survivors are renumbered in their creation order
// (ids 0..n-1 again, as the clump set-up expects), start at rest without contact history, and the
// clock starts at 0.
template <int D>
void Dem<D>::settle_stage(ParticleStore& store) {
  const SettleSpec& se = scene_.settle;
  const double c = inertia_factor();
  auto kinetic = [&] {
    double e = 0;
    for (std::size_t i = 0; i < n_; ++i) {
      for (int a = 0; a < D; ++a) e += 0.5 * m_[i] * v_[i * D + a] * v_[i * D + a];
      for (int a = 0; a < S; ++a) e += 0.5 * c * m_[i] * r_[i] * r_[i] * w_[i * S + a] * w_[i * S + a];
    }
    return e / static_cast<double>(n_);
  };
  start_forces();
  bool risen = false, reached = false;
  double peak = 0;
  // Every 20 steps: the energy changes little over 20 steps and the sum costs a pass over the store.
  while (clock_.time < se.max_time - 1e-12) {
    begin_step(store);
    advance(store);
    if (clock_.step % 20 != 0) continue;
    const double ke = kinetic();
    peak = std::max(peak, ke);
    if (ke > se.kinetic_energy) {
      risen = true;
    } else if (risen) {
      reached = true;
      break;
    }
  }
  const double ke = kinetic();
  const std::size_t before = n_;
  double g = 0;
  for (int a = 0; a < D; ++a) g += scene_.gravity[a] * scene_.gravity[a];
  g = std::sqrt(g);
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < n_; ++i) {
    double h = 0;
    for (int a = 0; a < D; ++a) h -= x_[i * D + a] * (g > 0 ? scene_.gravity[a] / g : 0);
    if (!se.strike || h <= se.strike_height) keep.push_back(i);
  }
  if (keep.empty())
    throw InputError(se.where, fmt::format("the strike-off at {:g} m removed all {} particles: the bed settled below it", se.strike_height, n_));
  std::sort(keep.begin(), keep.end(), [&](std::size_t a, std::size_t b) { return id_[a] < id_[b]; });
  store.select(keep);
  n_ = keep.size();
  bind(store);
  for (std::size_t i = 0; i < n_; ++i) {
    id_[i] = static_cast<std::int64_t>(i);
    std::fill_n(v_ + i * D, D, 0.0);
    std::fill_n(w_ + i * S, S, 0.0);
    std::fill_n(partner_ + i * K_, K_, kEmpty);
  }
  settle_figures_ = {{"settle.particles", static_cast<double>(n_)},
                     {"settle.particles_before_strike_off", static_cast<double>(before)},
                     {"settle.removed", static_cast<double>(before - n_)},
                     {"settle.time_s", clock_.time},
                     {"settle.steps", static_cast<double>(clock_.step)},
                     {"settle.kinetic_energy_per_particle_J", ke},
                     {"settle.peak_kinetic_energy_per_particle_J", peak},
                     {"settle.reached", reached ? 1.0 : 0.0}};
  if (!reached)
    warnings_.push_back(fmt::format("settle: the mean kinetic energy per particle is {:.3g} J after max_time = {:g} s, above "
                                    "until_kinetic_energy = {:.3g} J; the run starts from this bed (raise settle.max_time or "
                                    "settle.damping)",
                                    ke, se.max_time, se.kinetic_energy));
  clock_ = MethodClock{};
  set_stage(false);
}

template <int D>
std::map<std::string, double> Dem<D>::saved_state() const {
  std::map<std::string, double> m = settle_figures_;
  m["standing_time.clumps_requested"] = static_cast<double>(clumps_requested_);
  m["standing_time.clumps_made"] = static_cast<double>(clumps_made_);
  m["standing_time.bonds_placed"] = static_cast<double>(bonds_placed_);
  m["standing_time.clumped_particles_target"] = clumped_target_;
  m["standing_time.flocs_requested"] = static_cast<double>(flocs_requested_);
  m["standing_time.flocs_made"] = static_cast<double>(flocs_made_);
  m["standing_time.flocculated_particles_target"] = flocculated_target_;
  m["dem.builds_since_sort"] = builds_since_sort_;
  return m;
}

template <int D>
void Dem<D>::restore_state(const std::map<std::string, double>& saved) {
  auto get = [&](const std::string& k, double fallback) {
    auto it = saved.find(k);
    return it == saved.end() ? fallback : it->second;
  };
  for (const auto& [k, v] : saved)
    if (k.rfind("settle.", 0) == 0) settle_figures_[k] = v;
  clumps_requested_ = static_cast<std::size_t>(get("standing_time.clumps_requested", double(clumps_requested_)));
  clumps_made_ = static_cast<std::size_t>(get("standing_time.clumps_made", double(clumps_made_)));
  bonds_placed_ = static_cast<std::size_t>(get("standing_time.bonds_placed", double(bonds_placed_)));
  clumped_target_ = get("standing_time.clumped_particles_target", clumped_target_);
  flocs_requested_ = static_cast<std::size_t>(get("standing_time.flocs_requested", double(flocs_requested_)));
  flocs_made_ = static_cast<std::size_t>(get("standing_time.flocs_made", double(flocs_made_)));
  flocculated_target_ = get("standing_time.flocculated_particles_target", flocculated_target_);
  builds_since_sort_ = static_cast<int>(get("dem.builds_since_sort", 0));
  if (scene_.dem.standing_time.given) standing_ = dem::evaluate(scene_.dem.standing_time.inputs, scene_.dem.standing_time.time);
}

// After a reorder every contact goes back to the slots of its lower-index particle.
template <int D>
void Dem<D>::migrate_slots() {
  std::vector<std::uint32_t> index_of(n_);
  for (std::size_t i = 0; i < n_; ++i) index_of[id_[i]] = static_cast<std::uint32_t>(i);
  for (std::size_t i = 0; i < n_; ++i)
    for (int s = 0; s < K_; ++s) {
      const std::int32_t p = partner_[i * K_ + s];
      if (p < 0) continue;
      const std::size_t j = index_of[p];
      if (j > i) continue;
      int t = 0;
      while (t < K_ && partner_[j * K_ + t] != kEmpty) ++t;
      if (t == K_) {
        overflow_ = true;
        partner_[i * K_ + s] = kEmpty;
        continue;
      }
      partner_[j * K_ + t] = static_cast<std::int32_t>(id_[i]);
      if (bonded_) bonded_[j * K_ + t] = bonded_[i * K_ + s];
      // The contact is now seen from the other particle: i and j swap.
      for (auto& sf : fields_)
        for (int c = 0; c < sf.comps; ++c) {
          const double v = sf.data[(i * K_ + s) * sf.comps + c];
          sf.data[(j * K_ + t) * sf.comps + c] = sf.odd ? -v : v;
        }
      partner_[i * K_ + s] = kEmpty;
    }
}

template <int D>
void Dem<D>::index_entries() {
  entry_slot_.assign(search_.pair_count(), -1);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_; ++i) {
    const std::int32_t* part = partner_ + i * K_;
    const std::uint32_t* list = search_.begin(i);
    std::int8_t* hints = entry_slot_.data() + search_.first(i);
    for (std::size_t e = 0, count = search_.end(i) - list; e < count; ++e)
      for (int s = 0; s < K_; ++s)
        if (part[s] == static_cast<std::int32_t>(id_[list[e]])) hints[e] = static_cast<std::int8_t>(s);
  }
}

template <int D>
bool Dem<D>::begin_step(ParticleStore& store) {
  if (!search_.needs_rebuild(x_, n_)) return false;
  // The sort and the reorder of every field (serial, into fresh zeroed buffers) cost about as much
  // as the list build; a particle moves at most skin/2 between rebuilds, so the cell order holds
  // for a few.
  if (++builds_since_sort_ >= kSortEvery) {
    builds_since_sort_ = 0;
    auto order = search_.sorted_order(x_, n_);
    store.reorder(order);
    bind(store);
    refresh_index();
    migrate_slots();
  }
  std::copy(x_, x_ + n_ * D, x_build_);
  search_.build(x_build_, n_);
  near_valid_ = false;
  index_entries();
  return true;
}

template <int D>
void Dem<D>::resume(ParticleStore& store) {
  n_ = store.size();
  bind(store);
  refresh_index();
  migrate_slots();  // a no-op for a store in the order it was saved in
  search_.build(x_build_, n_);
  near_valid_ = false;
  index_entries();
  // The clumps' state as their members carry it.
  // After a settle stage the clumps were made from the settled bed, which this set-up skipped: their
  // members are the checkpoint's clump field.
  if (scene_.settle.given && clump_) {
    clumps_.clear();
    for (std::size_t i = 0; i < n_; ++i) {
      if (clump_[i] < 0) continue;
      if (clumps_.size() <= static_cast<std::size_t>(clump_[i])) clumps_.resize(clump_[i] + 1);
      clumps_[clump_[i]].members.push_back(id_[i]);
    }
    for (auto& c : clumps_) std::sort(c.members.begin(), c.members.end());
  }
  // The clumps' state from their members: centre and momentum, the spin and orientation they carry.
  const auto& specs = clumps_;
  bodies_.clear();
  for (std::size_t c = 0; c < specs.size(); ++c) {
    Body b;
    b.ids = specs[c].members;
    std::sort(b.ids.begin(), b.ids.end());  // the order setup_clumps made them in
    const std::size_t i0 = index_of_[b.ids[0]];
    const double* body = body_ + i0 * 10;
    for (int a = 0; a < 3; ++a) b.X[a] = body[a], b.V[a] = body[3 + a], b.inertia[a] = body[6 + a];
    b.mass = body[9];
    for (int a = 0; a < S; ++a) b.W[3 - S + a] = w_[i0 * S + a];
    b.q = {orient_[i0 * 4], orient_[i0 * 4 + 1], orient_[i0 * 4 + 2], orient_[i0 * 4 + 3]};
    bodies_.push_back(std::move(b));
  }
}

// Contact forces and torques of the current positions into the slabs. With bond_pass, creates the
// bonds of the start instead: every pair within its law's bond gap gets a bonded slot.
template <int D>
void Dem<D>::contact_forces(double t, double dt, bool bond_pass) {
  slabs_.prepare(n_, W);
  wshift_.resize(nw_), wvel_.resize(nw_), wactive_.resize(nw_);
  for (int w = 0; w < nw_; ++w) wall_state(w, t, wshift_[w], wvel_[w]);
  // A wall past its active_until touches nothing; its contacts end (their slots are freed below).
  for (int w = 0; w < nw_; ++w) wactive_[w] = t < scene_.dem.walls[w].active_until && wall_on_[w];
  for (int w = 0; w < nw_ && near_valid_; ++w) {
    double moved2 = 0;
    for (int a = 0; a < D; ++a) moved2 += (wshift_[w][a] - wall_shift_built_[w][a]) * (wshift_[w][a] - wall_shift_built_[w][a]);
    near_valid_ = moved2 <= 0.0625 * skin_ * skin_;
  }
  if (!near_valid_) near_walls(wshift_);
  const std::size_t blocks = (n_ + kBlock - 1) / kBlock;
  // Batch buffers kept from step to step, sized once.
  if (tbuf_.size() != static_cast<std::size_t>(omp_get_max_threads())) {
    tbuf_.resize(omp_get_max_threads());
    for (auto& buf : tbuf_) {
      buf.resize(pairs_.size());
      for (std::size_t p = 0; p < pairs_.size(); ++p) {
        std::vector<int> comps;
        for (int f : pairs_[p].fields) comps.push_back(fields_[f].comps);
        buf[p].size(D, S, comps);
      }
    }
  }
  const bool periodic = scene_.domain.any_periodic();
  bool overflow = false;
#pragma omp parallel reduction(|| : overflow)
  {
    slabs_.clear_own();
    double* slab = slabs_.slab();
    std::vector<Buffer>& buf = tbuf_[omp_get_thread_num()];
#pragma omp for schedule(static)
    for (std::size_t blk = 0; blk < blocks; ++blk) {
      const std::size_t s0 = blk * kBlock, s1 = std::min(n_, s0 + kBlock);
      for (std::size_t i = s0; i < s1; ++i) {
        // The contact state of a particle a few ahead, asked for now: its slots are a few scattered
        // cache lines that the hardware prefetcher does not foresee, and waiting for them was the
        // largest single stall of this loop. Two lines hold its first four slots of a vector field.
        if (i + kAhead < n_ && partner_[(i + kAhead) * K_] != kEmpty)
          for (const auto& sf : fields_) {
            const double* row = sf.data + (i + kAhead) * K_ * sf.comps;
            __builtin_prefetch(row), __builtin_prefetch(row + std::min(8, K_ * sf.comps - 1));
          }
        std::int32_t* part = partner_ + i * K_;
        std::uint32_t seen = 0;
        const double ri = r_[i];
        const double* xi = x_ + i * D;
        // A new contact with partner `code` in the first free slot (its state zero); -1 when none is free.
        auto new_slot = [&](std::int32_t code) {
          int s = 0;
          while (s < K_ && part[s] != kEmpty) ++s;
          if (s == K_) {
            overflow = true;
            return -1;
          }
          part[s] = code;
          const std::size_t g = i * K_ + s;
          if (bonded_) bonded_[g] = bond_pass;
          for (auto& sf : fields_) std::fill_n(sf.data + g * sf.comps, sf.comps, 0.0);
          return s;
        };
        auto push = [&](int pi, int s, std::uint32_t j, bool fresh, const double* nrm, double delta, const double* ai,
                        const double* aj, const double* vrel, const double* wrel, double meff, double reff, double rmin) {
          Buffer& b = buf[pi];
          const std::size_t g = i * K_ + s, k = b.n;
          double *bn = b.normal.data() + k * D, *bv = b.rv.data() + k * D, *bai = b.ai.data() + k * D, *baj = b.aj.data() + k * D;
          double* bw = b.rw.data() + k * S;
          for (int a = 0; a < D; ++a) bn[a] = nrm[a], bv[a] = vrel[a], bai[a] = ai[a], baj[a] = aj[a];
          for (int a = 0; a < S; ++a) bw[a] = wrel[a];
          b.overlap[k] = delta, b.meff[k] = meff, b.reff[k] = reff, b.rmin[k] = rmin;
          const PairType& pt = pairs_[pi];
          // Plain loops, unrolled for the usual vector state: a library copy of a few doubles
          // costs more than the copy.
          for (std::size_t f = 0; f < pt.fields.size(); ++f) {
            const int comps = fields_[pt.fields[f]].comps;
            const double* from = fields_[pt.fields[f]].data + g * comps;
            double* to = b.state_ptr[f] + k * comps;
            if (comps == D)
              for (int c = 0; c < D; ++c) to[c] = from[c];
            else
              for (int c = 0; c < comps; ++c) to[c] = from[c];
          }
          b.i[k] = static_cast<std::uint32_t>(i), b.j[k] = j, b.slot[k] = g;
          // The byte stores last: they may alias everything, and would make the stores above reload.
          b.fresh[k] = fresh, b.bonded[k] = bonded_ ? bonded_[g] : 0;
          seen |= 1u << s;
          if (++b.n == Buffer::kCap) flush(b, pt, slab, dt);
        };
        // ω × a (3D), or ω a⊥ (2D).
        auto spin_velocity = [](const double* w, const double* a, double* out) {
          if constexpr (D == 3) {
            out[0] = w[1] * a[2] - w[2] * a[1], out[1] = w[2] * a[0] - w[0] * a[2], out[2] = w[0] * a[1] - w[1] * a[0];
          } else {
            out[0] = -w[0] * a[1], out[1] = w[0] * a[0];
          }
        };
        const std::uint32_t* list = search_.begin(i);
        std::int8_t* hints = entry_slot_.data() + search_.first(i);
        for (std::size_t e = 0, count = search_.end(i) - list; e < count; ++e) {
          const std::uint32_t j = list[e];
          double d[3] = {0, 0, 0};
          for (int a = 0; a < D; ++a) d[a] = x_[j * D + a] - xi[a];
          if (periodic) scene_.domain.min_image(d);
          double d2 = 0;
          for (int a = 0; a < D; ++a) d2 += d[a] * d[a];
          const double rsum = ri + r_[j];
          // Most listed pairs do not touch; without bonds nothing else can make them a contact.
          if (!bonds_ && d2 >= rsum * rsum) continue;
          if (clump_ && clump_[i] >= 0 && clump_[i] == clump_[j]) continue;  // rigid: no internal contact
          const int pi = pair_index(mat_[i], mat_[j], false);
          const PairType& pt = pairs_[pi];
          if (bond_pass && !pt.bonds) continue;
          // A clumped particle meets the others through the linear contact only (dissertation Fig. 4.2 a),
          // unless the standing time's bonds are placed across clumps.
          if (bond_pass && clump_ && !bonds_across_clumps_ && (clump_[i] >= 0 || clump_[j] >= 0)) continue;
          // bond_placement: flocculated — only two flocculated particles bond (Fig. 4.2 b).
          if (bond_pass && !flocculated_.empty() && !(flocculated_[id_[i]] && flocculated_[id_[j]])) continue;
          const double reach = bond_pass ? rsum + pt.bond_gap : rsum;
          const std::int32_t code = static_cast<std::int32_t>(id_[j]);
          int s = hints[e] >= 0 && part[hints[e]] == code ? hints[e] : -1;
          bool fresh = false;
          if (d2 < reach * reach) {
            if (s < 0) {
              if ((s = new_slot(code)) < 0) continue;
              hints[e] = static_cast<std::int8_t>(s), fresh = true;
            }
          } else if (s < 0 || !bonded_ || !bonded_[i * K_ + s]) {
            continue;  // apart and not bonded
          }
          if (bond_pass) {
            seen |= 1u << s;
            continue;
          }
          const double dist = std::sqrt(d2), inv = 1 / dist;
          double n[D], ai[D], aj[D], vrel[D], wrel[S], vi[D], vj[D];
          const double delta = rsum - dist, li = ri - 0.5 * delta, lj = r_[j] - 0.5 * delta;
          for (int a = 0; a < D; ++a) n[a] = d[a] * inv, ai[a] = li * n[a], aj[a] = -lj * n[a];
          spin_velocity(w_ + i * S, ai, vi);
          spin_velocity(w_ + j * S, aj, vj);
          for (int a = 0; a < D; ++a) vrel[a] = v_[i * D + a] + vi[a] - v_[j * D + a] - vj[a];
          for (int a = 0; a < S; ++a) wrel[a] = w_[i * S + a] - w_[j * S + a];
          const double mi = body_mass(i), mj = body_mass(j);
          push(pi, s, j, fresh, n, delta, ai, aj, vrel, wrel, mi * mj / (mi + mj), ri * r_[j] / rsum, std::min(ri, r_[j]));
        }
        if (!bond_pass)
          for (int word = 0; word < wall_words_; ++word)
            for (std::uint64_t bits = near_[i * wall_words_ + word]; bits; bits &= bits - 1) {
              const int w = 64 * word + std::countr_zero(bits);
              if (!wactive_[w]) continue;
              double n[D] = {};
              const double dist = wall_distance(w, wshift_[w], xi, n);
              if (dist >= ri) continue;
              const std::int32_t code = wall_partner(w);
              int s = 0;
              while (s < K_ && part[s] != code) ++s;
              const bool fresh = s == K_;
              if (fresh && (s = new_slot(code)) < 0) continue;
              double ai[D], aj[D], vrel[D], vi[D];
              for (int a = 0; a < D; ++a) ai[a] = dist * n[a], aj[a] = 0;
              spin_velocity(w_ + i * S, ai, vi);
              for (int a = 0; a < D; ++a) vrel[a] = v_[i * D + a] + vi[a] - wvel_[w][a];
              push(pair_index(mat_[i], w, true), s, kWall, fresh, n, ri - dist, ai, aj, vrel, w_ + i * S, body_mass(i), ri, ri);
            }
        // A slot whose contact ended this step is freed: its history goes with it.
        for (int s = 0; s < K_; ++s)
          if (part[s] != kEmpty && !(seen >> s & 1u)) part[s] = kEmpty;
      }
      for (std::size_t p = 0; p < pairs_.size(); ++p) flush(buf[p], pairs_[p], slab, dt);
    }
  }
  overflow_ = overflow_ || overflow;
}

template <int D>
void Dem<D>::flush(Buffer& b, const PairType& pt, double* slab, double dt) const {
  const std::size_t n = b.n;
  if (n == 0) return;
  std::fill_n(b.force.data(), n * D, 0.0), std::fill_n(b.ti.data(), n * S, 0.0), std::fill_n(b.tj.data(), n * S, 0.0);
  ContactBatch cb;
  cb.dim = D, cb.spin = S, cb.n = n, cb.pair = pt.kind, cb.dt = dt;
  cb.normal = b.normal.data(), cb.overlap = b.overlap.data(), cb.rel_velocity = b.rv.data(), cb.rel_omega = b.rw.data();
  cb.arm_i = b.ai.data(), cb.arm_j = b.aj.data(), cb.eff_mass = b.meff.data(), cb.eff_radius = b.reff.data();
  cb.min_radius = b.rmin.data(), cb.fresh = b.fresh.data(), cb.bonded = b.bonded.data();
  cb.force = b.force.data(), cb.torque_i = b.ti.data(), cb.torque_j = b.tj.data();
  std::size_t f0 = 0;
  for (const LawUse& lu : pt.laws) {
    cb.state = b.state_ptr.data() + f0;
    lu.law->evaluate(cb);
    f0 += lu.fields.size();
  }
  // One array at a time, with its pointers in locals: the byte stores of the bond flags may alias
  // anything and would reload every pointer per contact in a fused loop.
  const std::size_t* slot = b.slot.data();
  for (std::size_t f = 0; f < pt.fields.size(); ++f) {
    const int comps = fields_[pt.fields[f]].comps;
    const double* from = b.state[f].data();
    double* to = fields_[pt.fields[f]].data;
    if (comps == D)
      for (std::size_t k = 0; k < n; ++k)
        for (int c = 0; c < D; ++c) to[slot[k] * D + c] = from[k * D + c];
    else
      for (std::size_t k = 0; k < n; ++k)
        for (int c = 0; c < comps; ++c) to[slot[k] * comps + c] = from[k * comps + c];
  }
  if (bonded_)
    for (std::size_t k = 0; k < n; ++k) bonded_[slot[k]] = b.bonded[k];
  const std::uint32_t *bi = b.i.data(), *bj = b.j.data();
  const double *force = b.force.data(), *ti = b.ti.data(), *tj = b.tj.data();
  for (std::size_t k = 0; k < n; ++k) {
    double* si = slab + static_cast<std::size_t>(bi[k]) * W;
    for (int a = 0; a < D; ++a) si[a] += force[k * D + a];
    for (int a = 0; a < S; ++a) si[D + a] += ti[k * S + a];
    if (bj[k] != kWall) {
      double* sj = slab + static_cast<std::size_t>(bj[k]) * W;
      for (int a = 0; a < D; ++a) sj[a] -= force[k * D + a];
      for (int a = 0; a < S; ++a) sj[D + a] += tj[k * S + a];
    }
  }
  b.n = 0;
}

template <int D>
StepStats Dem<D>::advance(ParticleStore&) {
  const double t = clock_.time;
  StepStats st{dt_, limiter_, {}};
  const double end = settling_ ? scene_.settle.max_time : scene_.time.end;
  if (t + st.dt > end) st.dt = end - t, st.limiter = "end";
  const double dt = st.dt, half = 0.5 * dt;
  const double c = inertia_factor();
  const bool periodic = scene_.domain.any_periodic();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_; ++i) {
    if (!free_particle(i)) continue;
    const double im = 1 / m_[i], iI = 1 / (c * m_[i] * r_[i] * r_[i]);
    for (int a = 0; a < D; ++a) {
      v_[i * D + a] += half * f_[i * D + a] * im;
      x_[i * D + a] += dt * v_[i * D + a];
    }
    for (int a = 0; a < S; ++a) w_[i * S + a] += half * t_[i * S + a] * iI;
    if (periodic) scene_.domain.wrap(x_ + i * D);
  }
  for (Body& b : bodies_) {
    kick_body(b, half);
    for (int a = 0; a < D; ++a) b.X[a] += dt * b.V[a];
    if constexpr (D == 2) {
      // A rotation about z is exact: the angle advances by ω dt.
      const double phi = dt * b.W[2];
      b.q = qmul(b.q, {std::cos(0.5 * phi), 0, 0, std::sin(0.5 * phi)});
      const double qn = std::sqrt(b.q[0] * b.q[0] + b.q[3] * b.q[3]);
      b.q[0] /= qn, b.q[3] /= qn;
    } else {
      // Free rotation by the symplectic splitting of Dullweber, Leimkuhler & McLachlan (1997):
      // exact rotations about the principal axes 1, 2, 3, 2, 1 for dt/2, dt/2, dt, dt/2, dt/2.
      Vec3 pi = rotate(b.q, b.W, true);
      for (int a = 0; a < 3; ++a) pi[a] *= b.inertia[a];
      auto spin = [&](int k, double h) {
        const double phi = h * pi[k] / b.inertia[k];
        const int u = (k + 1) % 3, v = (k + 2) % 3;
        const double cs = std::cos(phi), sn = std::sin(phi), pu = pi[u], pv = pi[v];
        pi[u] = cs * pu + sn * pv, pi[v] = -sn * pu + cs * pv;  // body momentum turns back by φ
        Quat r{std::cos(0.5 * phi), 0, 0, 0};
        r[1 + k] = std::sin(0.5 * phi);
        b.q = qmul(b.q, r);
      };
      spin(0, half), spin(1, half), spin(2, dt), spin(1, half), spin(0, half);
      const double qn = std::sqrt(b.q[0] * b.q[0] + b.q[1] * b.q[1] + b.q[2] * b.q[2] + b.q[3] * b.q[3]);
      for (double& e : b.q) e /= qn;
      Vec3 w{pi[0] / b.inertia[0], pi[1] / b.inertia[1], pi[2] / b.inertia[2]};
      b.W = rotate(b.q, w);
    }
    place_members(b);
  }
  contact_forces(t + dt, dt, false);
  if (overflow_) {
    overflow_ = false;
    fail(fmt::format("a particle has more than dem.max_contacts = {} contacts; raise dem.max_contacts", K_), n_, dt);
  }
  // First particle whose new state is not finite or has left the domain.
  std::size_t first = n_;
  const double alpha = settling_ ? scene_.settle.damping : scene_.dem.damping;
#pragma omp parallel for schedule(static) reduction(min : first)
  for (std::size_t i = 0; i < n_; ++i) {
    const double* row = slabs_.fold(i);
    // u·0 is 0 for a finite u and NaN otherwise: one test per particle, not a branch per value.
    double zero = 0;
    for (int a = 0; a < W; ++a) zero += row[a] * 0.0;
    for (int a = 0; a < D; ++a) zero += x_[i * D + a] * 0.0 + v_[i * D + a] * 0.0;
    if (!(zero == 0 && scene_.domain.inside(x_ + i * D))) first = std::min(first, i);
  }
  if (first < n_) {
    const std::size_t i = first;
    std::string what = scene_.domain.inside(x_ + i * D) ? "a force, position or velocity that is not finite" : "left the domain";
    fail(what, i, dt);
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_; ++i) {
    const double* row = slabs_.fold_row(i);
    if (!free_particle(i)) {
      for (int a = 0; a < D; ++a) f_[i * D + a] = row[a] + m_[i] * scene_.gravity[a];
      for (int a = 0; a < S; ++a) t_[i * S + a] = row[D + a];
      continue;
    }
    const double im = 1 / m_[i], iI = 1 / (c * m_[i] * r_[i] * r_[i]);
    for (int a = 0; a < D; ++a) {
      double F = row[a] + m_[i] * scene_.gravity[a];
      // Cundall's local damping opposes the motion with a fraction of the unbalanced force.
      if (alpha > 0 && v_[i * D + a] != 0) F -= alpha * std::abs(F) * (v_[i * D + a] > 0 ? 1 : -1);
      f_[i * D + a] = F;
      v_[i * D + a] += half * F * im;
    }
    for (int a = 0; a < S; ++a) {
      double T = row[D + a];
      if (alpha > 0 && w_[i * S + a] != 0) T -= alpha * std::abs(T) * (w_[i * S + a] > 0 ? 1 : -1);
      t_[i * S + a] = T;
      w_[i * S + a] += half * T * iI;
    }
  }
  body_forces();
  for (Body& b : bodies_) {
    kick_body(b, half);
    place_members(b);
  }
  clock_.time = t + dt;
  clock_.dt = dt;
  ++clock_.step;
  return st;
}

// Puts the particles back to the start of the step (the first half-kick and the drift undone from
// the forces of the step before, which are still in place) and stops the run.
template <int D>
void Dem<D>::fail(const std::string& what, std::size_t i, double dt) {
  const double c = inertia_factor();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n_; ++k) {
    for (int a = 0; a < D; ++a) {
      x_[k * D + a] -= dt * v_[k * D + a];
      v_[k * D + a] -= 0.5 * dt * f_[k * D + a] / m_[k];
    }
    for (int a = 0; a < S; ++a) w_[k * S + a] -= 0.5 * dt * t_[k * S + a] / (c * m_[k] * r_[k] * r_[k]);
  }
  // i = n_: the failure is not one particle's (the contact loop does not say which overflowed).
  const std::string who = i < n_ ? fmt::format("particle {} has {}", id_[i], what) : what;
  throw UnstableError(fmt::format("step {} (t = {:.6g} s, dt = {:.3g} s): {}; the state of the step before is "
                                  "kept (a time step well below the critical {:.3g} s keeps contacts stable)",
                                  clock_.step + 1, clock_.time + dt, dt, who, dt_crit_));
}

template <int D>
std::map<std::string, double> Dem<D>::metrics() const {
  double ke = 0, ke_rot = 0, zmax = -std::numeric_limits<double>::infinity(), zsum = 0;
  std::size_t pp = 0, intact = 0;
  const double c = inertia_factor();
  for (std::size_t i = 0; i < n_; ++i) {
    for (int a = 0; a < D; ++a) ke += 0.5 * m_[i] * v_[i * D + a] * v_[i * D + a];
    for (int a = 0; a < S; ++a) ke_rot += 0.5 * c * m_[i] * r_[i] * r_[i] * w_[i * S + a] * w_[i * S + a];
    zmax = std::max(zmax, x_[i * D + D - 1]);
    zsum += x_[i * D + D - 1];
    for (int s = 0; s < K_; ++s) {
      pp += partner_[i * K_ + s] >= 0;
      intact += bonded_ && partner_[i * K_ + s] >= 0 && bonded_[i * K_ + s];
    }
  }
  std::map<std::string, double> m = {{"kinetic_energy_J", ke},
          {"rotational_energy_J", ke_rot},
          {"max_height_m", zmax},
          {"mean_height_m", n_ ? zsum / n_ : 0},
          {"contacts_per_particle", n_ ? 2.0 * pp / n_ : 0},
          {"time_step_s", dt_},
          {"critical_time_step_s", dt_crit_}};
  for (const auto& [k, v] : settle_figures_) m[k] = v;
  if (bonded_) m["bonds_intact"] = static_cast<double>(intact);  // at the end: placed minus broken
  if (!scene_.dem.standing_time.given) return m;
  m["standing_time.clumped_fraction"] = standing_.clumped_fraction;
  m["standing_time.flocculated_fraction"] = standing_.flocculated_fraction;
  m["standing_time.dispersed_fraction"] = standing_.dispersed_fraction;
  m["standing_time.equivalent_age_s"] = standing_.equivalent_age;
  m["standing_time.clumped_particles_target"] = clumped_target_;
  m["standing_time.clump_size"] = static_cast<double>(scene_.dem.standing_time.clump_size);
  m["standing_time.clumps_requested"] = static_cast<double>(clumps_requested_);
  m["standing_time.clumps_made"] = static_cast<double>(clumps_made_);
  m["standing_time.bonds_placed"] = static_cast<double>(bonds_placed_);
  if (scene_.dem.standing_time.bond_placement == StandingTimeSpec::BondPlacement::flocculated) {
    m["standing_time.flocculated_particles_target"] = flocculated_target_;
    m["standing_time.floc_size"] = static_cast<double>(scene_.dem.standing_time.floc_size);
    m["standing_time.flocs_requested"] = static_cast<double>(flocs_requested_);
    m["standing_time.flocs_made"] = static_cast<double>(flocs_made_);
  }
  for (const DemPair& dp : model_.dem_pairs())
    if (dp.standing_time) {
      m["standing_time.kn_N_per_m3." + dp.label] = dp.values["normal_stiffness"];
      m["standing_time.ks_N_per_m3." + dp.label] = dp.values["shear_stiffness"];
    }
  return m;
}

template <int D>
std::string Dem<D>::placement_words() const {
  const StandingTimeSpec& st = scene_.dem.standing_time;
  switch (st.bond_placement) {
    case StandingTimeSpec::BondPlacement::flocculated:
      return fmt::format("flocculated particles ({} of {} flocs of {})", flocs_made_, flocs_requested_, st.floc_size);
    case StandingTimeSpec::BondPlacement::across_clumps:
      return "touching particles not in one clump";
    case StandingTimeSpec::BondPlacement::free_pairs:
      break;
  }
  return "free particles";
}

template <int D>
void Dem<D>::explain(std::ostream& out) const {
  out << fmt::format("method: dem, {}D {}, {} particles, {} walls\n", D, D == 3 ? "spheres" : "discs (unit thickness)", n_, nw_);
  out << fmt::format("  time step {:.4g} s ({}; critical {:.4g} s, safety factor {:g}), neighbour skin {:g} m, {} contact "
                     "slots per particle\n",
                     dt_, limiter_, dt_crit_, scene_.dem.safety_factor, search_.radius() - 2 * r_max_, K_);
  for (const auto& pt : pairs_) {
    out << fmt::format("  contact {} ({}): ", pt.label, pt.kind == ContactPair::particle_wall ? "particle-wall" : "particle-particle");
    std::string laws;
    for (const DemPair& dp : model_.dem_pairs())
      if (dp.label == pt.label) laws += (laws.empty() ? "" : " + ") + dp.plugin->info.name;
    out << laws;
    out << fmt::format(", k_n = {:g} N/m, k_s = {:g} N/m{}\n", pt.k.normal, pt.k.shear, pt.bonds ? ", bonds" : "");
  }
  if (scene_.settle.given)
    out << fmt::format("  settle stage first (not run for --explain): walls held, until {:g} J per particle or {:g} s, local "
                       "damping {:g}{}; the particle count above is before it\n",
                       scene_.settle.kinetic_energy, scene_.settle.max_time, scene_.settle.damping,
                       scene_.settle.strike ? fmt::format(", struck off at {:g} m", scene_.settle.strike_height) : "");
  if (scene_.dem.standing_time.given)
    out << fmt::format("  standing time {:g} s: t_e = {:g} s, N_h/N = {:.4g}, N_f/N = {:.4g}; {} of {} clumps of {} particles, "
                       "{} bonds between {}\n",
                       scene_.dem.standing_time.time, standing_.equivalent_age, standing_.clumped_fraction,
                       standing_.flocculated_fraction, clumps_made_, clumps_requested_, scene_.dem.standing_time.clump_size,
                       bonds_placed_,
                       placement_words());
}

}  // namespace

RigidBody rigid_body(const std::vector<Vec3>& x, const std::vector<double>& mass, const std::vector<double>& radius, int dim) {
  RigidBody b;
  for (std::size_t k = 0; k < x.size(); ++k) {
    b.mass += mass[k];
    for (int a = 0; a < 3; ++a) b.centre[a] += mass[k] * x[k][a];
  }
  for (int a = 0; a < 3; ++a) b.centre[a] /= b.mass;
  if (dim == 2) {
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double dx = x[k][0] - b.centre[0], dy = x[k][1] - b.centre[1];
      b.principal[2] += mass[k] * (0.5 * radius[k] * radius[k] + dx * dx + dy * dy);
    }
    b.tensor[2][2] = b.principal[2];
    for (int k = 0; k < 3; ++k) b.axes[k][k] = 1;
    return b;
  }
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < x.size(); ++k) {
    const Eigen::Vector3d d(x[k][0] - b.centre[0], x[k][1] - b.centre[1], x[k][2] - b.centre[2]);
    I += (0.4 * mass[k] * radius[k] * radius[k] + mass[k] * d.squaredNorm()) * Eigen::Matrix3d::Identity() -
         mass[k] * d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
  Eigen::Matrix3d R = eig.eigenvectors();
  if (R.determinant() < 0) R.col(2) = -R.col(2);  // a rotation, not a reflection
  for (int k = 0; k < 3; ++k) {
    b.principal[k] = eig.eigenvalues()(k);
    for (int a = 0; a < 3; ++a) b.axes[k][a] = R(a, k), b.tensor[k][a] = I(k, a);
  }
  return b;
}

std::unique_ptr<Method> make_dem(const RunModel& model) { return make_for_dimension<Dem>(model); }

}  // namespace cf
