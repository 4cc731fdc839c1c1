// The DEM method's class, shared by its source files: dem_setup.cpp (construction, set-up, the
// settle stage, resuming, metrics, --explain), dem_lists.cpp (walls, the neighbour and wall lists
// with the contact state carried across their rebuilds, the threads' shares, checkpoint arrays) and
// dem.cpp (the step: contact forces, integration). The contact state itself is contact_store.hpp.
// Private to the method.
#pragma once

#include "methods/dem/dem.hpp"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "core/errors.hpp"
#include "core/pair_slabs.hpp"
#include "geometry/fill.hpp"
#include "methods/dem/bond_placement.hpp"
#include "methods/dem/clump_seeding.hpp"
#include "methods/dem/contact_graph.hpp"
#include "methods/dem/contact_store.hpp"
#include "methods/make_method.hpp"
#include "neighbors/neighbor_search.hpp"
#include "plugin/registry.hpp"

namespace cf::dem_method {

constexpr std::size_t kBlock = 32;  // particles per block; a block's contacts make the batches (in L1)
constexpr int kSortEvery = 8;       // neighbour rebuilds per particle sort
constexpr std::uint32_t kWall = UINT32_MAX;  // batch partner index of a wall contact

inline std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
inline double uniform01(std::uint64_t& state) { return static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53; }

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
// `slot` is each contact's entry in `table`, whose state the laws' results go back to.
struct Buffer {
  static constexpr std::size_t kCap = 2 * kBlock;  // a block's contacts of one pair type fill it about once
  std::size_t n = 0;
  ContactTable* table = nullptr;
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

inline Quat qmul(const Quat& a, const Quat& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3], a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1], a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}
// R(q) v, and R(q)ᵀ v.
inline Vec3 rotate(const Quat& q, const Vec3& v, bool transpose = false) {
  const Quat c = transpose ? Quat{q[0], -q[1], -q[2], -q[3]} : q;
  const Quat p = qmul(qmul(c, {0, v[0], v[1], v[2]}), {c[0], -c[1], -c[2], -c[3]});
  return {p[1], p[2], p[3]};
}
inline Quat quat_from_matrix(const Eigen::Matrix3d& R) {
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
  std::map<std::string, std::size_t> memory_parts() const override {
    std::size_t batches = 0;
    for (const auto& tb : tbuf_)
      for (const auto& buf : tb) batches += buf.bytes();
    return {{"neighbour list", search_.allocated_bytes()},
            {"per-thread sums", slabs_.bytes()},
            {"contact state", contacts_.bytes() + walls_.bytes() + far_.bytes() + 16 * far_ids_.capacity()},
            {"wall lists", 4 * wall_owner_.capacity() + 2 * wall_of_.capacity()},
            {"contact batches", batches}};
  }
  std::map<std::string, std::string> saved_arrays() const override;
  void restore_arrays(const std::map<std::string, std::string>& saved) override;
  std::size_t material_particle_count() const override { return n_; }
  std::map<std::string, std::size_t> particle_counts() const override { return {{"grains", n_}}; }
  std::map<std::string, double> metrics() const override;
  std::vector<std::string> warnings() const override { return warnings_; }

 private:
  void declare(ParticleStore& store);
  void bind(ParticleStore& store);
  ContactRecords records(bool pairs, bool walls) const;
  void place_pair_records(ContactRecords& rec);
  void build_list(ContactRecords& rec, const double* x_build);
  void clear_contacts();
  void balance();
  void contact_forces(double t, double dt, bool bond_pass);
  void flush(Buffer& b, const PairType& pt, double* slab, double dt) const;
  void wall_state(int w, double t, Vec3& shift, Vec3& vel) const;
  void near_walls(const std::vector<Vec3>& shift, ContactRecords* rec);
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
  // |x_i − x_i at the list build|² (minimum image when `periodic`, tested once by the caller).
  double displacement2(std::size_t i, const double* x_build, bool periodic) const {
    double d[3] = {0, 0, 0};
    for (int a = 0; a < D; ++a) d[a] = x_[i * D + a] - x_build[i * D + a];
    if (periodic) scene_.domain.min_image(d);
    return d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  }

  const RunModel& model_;
  const Scene& scene_;
  // The rigid clumps: dem.clumps of the scene, then those the standing-time set-up seeds (or, in a
  // resumed run, those its checkpoint's clump field holds).
  std::vector<ClumpSpec> clumps_;
  NeighborSearch search_;
  PairSlabs slabs_;
  MethodClock clock_;
  int nm_ = 0, nw_ = 0;
  std::size_t n_ = 0;
  double r_max_ = 0, skin_ = 0, dt_ = 0, dt_crit_ = 0;
  std::string limiter_;
  bool bonds_ = false;
  std::vector<PairType> pairs_;
  std::vector<int> pair_of_;
  std::vector<StateField> fields_;
  int builds_since_sort_ = 0;  // checkpointed: a resumed run sorts at the same rebuilds
  std::vector<std::vector<Buffer>> tbuf_;  // per thread, per pair type
  // Contact state (contact_store.hpp): contacts_ has an entry per pair of the half list (entry
  // search_.first(i) + e for the e-th partner of i); walls_ one per particle and wall it may touch,
  // wall_owner_ and wall_of_ their list (sorted by particle); far_ one per bonded pair beyond the list, far_ids_ its
  // owner's and partner's ids.
  ContactTable contacts_, walls_, far_;
  std::vector<std::array<std::int64_t, 2>> far_ids_;
  std::unique_ptr<ContactRecords> resumed_;  // the checkpoint's contacts, placed by resume()
  std::vector<double> resumed_x_build_;      // and the positions its list was built from
  // The walls each particle may touch until the next rebuild: wall w is listed for a particle when
  // it is within r + skin of its build position, the wall where it stood at wall_shift_built_. A
  // particle moves at most skin/2 (plus one step's drift) before the list is rebuilt, and a wall at
  // most skin/4 before these rows are (the distances are 1-Lipschitz), so no contact is missed.
  // The contact pass's share of each thread: blocks [block_split_[t], block_split_[t + 1]) of about
  // equal work, found again after each list build (balance()).
  std::vector<std::size_t> block_split_;
  std::vector<std::uint32_t> wall_owner_;
  std::vector<std::uint16_t> wall_of_;
  std::vector<Vec3> wall_shift_built_;
  bool near_valid_ = false;
  bool rebuild_due_ = false;  // a particle has moved more than skin/2 since the list was built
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

  double *x_, *v_, *w_, *r_, *m_, *f_, *t_;
  std::int32_t* mat_;
  std::int64_t* id_;
};

template <int D>
double max_radius(const Scene& s) {
  double r = 0;
  for (const auto& reg : s.regions) r = std::max(r, reg.radius_max);
  return r;
}

}  // namespace cf::dem_method
