#include "methods/dem/dem_method.hpp"

namespace cf::dem_method {

template <int D>
Dem<D>::Dem(const RunModel& model)
    : model_(model),
      scene_(model.scene()),
      clumps_(scene_.dem.clumps),
      search_(scene_.domain, 2 * max_radius<D>(scene_),
              scene_.dem.skin > 0 ? scene_.dem.skin : 0.2 * max_radius<D>(scene_), NeighborSearch::Pairs::half),
      nm_(static_cast<int>(scene_.materials.size())),
      nw_(static_cast<int>(scene_.dem.walls.size())),
      r_max_(max_radius<D>(scene_)),
      skin_(search_.radius() - 2 * r_max_) {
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
        fields_.push_back({name, c, fs.components == FieldSpec::kVector || fs.components == FieldSpec::kSpin});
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
  for (ContactTable* t : {&contacts_, &walls_, &far_}) t->layout(fields_);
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
  m_ = s.f64("mass"), f_ = s.f64("force"), t_ = s.f64("torque");
  mat_ = s.i32("group"), id_ = s.ids();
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
  bonds_placed_ = contacts_.count(kActive | kBonded);
  start_forces();
}

template <int D>
void Dem<D>::sort_and_build(ParticleStore& store) {
  auto order = search_.sorted_order(x_, n_);
  store.reorder(order);
  bind(store);
  builds_since_sort_ = 0;
  refresh_index();
  ContactRecords none(fields_);  // called with no contacts: at the start, and after the settle stage
  build_list(none, x_);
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
  }
  clear_contacts();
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

template <int D>
void Dem<D>::resume(ParticleStore& store) {
  n_ = store.size();
  bind(store);
  refresh_index();
  ContactRecords rec = resumed_ ? std::move(*resumed_) : ContactRecords(fields_);
  resumed_.reset();
  for (std::size_t k = 0; k < rec.size(); ++k)
    if (rec.owner(k) < 0 || rec.owner(k) >= static_cast<std::int64_t>(n_) || rec.partner(k) >= static_cast<std::int64_t>(n_) ||
        rec.partner(k) < wall_code(nw_ - 1) || rec.partner(k) == -1)
      throw std::runtime_error(fmt::format("the checkpoint's contact {} joins particle {} to partner {}, which this scene "
                                           "does not have",
                                           k, rec.owner(k), rec.partner(k)));
  // The list as it was built (from the checkpoint's positions at that build), so that the run
  // continues bit for bit.
  if (resumed_x_build_.size() != n_ * D)
    throw std::runtime_error(fmt::format("the checkpoint holds {} positions of the last list build for its {} particles",
                                         resumed_x_build_.size() / D, n_));
  std::vector<double> x_build(n_ * D);
  for (std::size_t i = 0; i < n_; ++i) std::copy_n(resumed_x_build_.data() + id_[i] * D, D, x_build.data() + i * D);
  resumed_x_build_ = {};
  build_list(rec, x_build.data());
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

template <int D>
std::map<std::string, double> Dem<D>::metrics() const {
  double ke = 0, ke_rot = 0, zmax = -std::numeric_limits<double>::infinity(), zsum = 0;
  // contacts_per_particle: twice the particle-particle contacts over the particles (walls not counted).
  const std::size_t pp = contacts_.count(kActive) + far_.count(kActive);
  const std::size_t intact = contacts_.count(kActive | kBonded) + far_.count(kActive | kBonded);
  const double c = inertia_factor();
  for (std::size_t i = 0; i < n_; ++i) {
    for (int a = 0; a < D; ++a) ke += 0.5 * m_[i] * v_[i * D + a] * v_[i * D + a];
    for (int a = 0; a < S; ++a) ke_rot += 0.5 * c * m_[i] * r_[i] * r_[i] * w_[i * S + a] * w_[i * S + a];
    zmax = std::max(zmax, x_[i * D + D - 1]);
    zsum += x_[i * D + D - 1];
  }
  std::map<std::string, double> m = {{"kinetic_energy_J", ke},
          {"rotational_energy_J", ke_rot},
          {"max_height_m", zmax},
          {"mean_height_m", n_ ? zsum / n_ : 0},
          {"contacts_per_particle", n_ ? 2.0 * pp / n_ : 0},
          {"time_step_s", dt_},
          {"critical_time_step_s", dt_crit_}};
  for (const auto& [k, v] : settle_figures_) m[k] = v;
  if (bonds_) m["bonds_intact"] = static_cast<double>(intact);  // at the end: placed minus broken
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
  out << fmt::format("  time step {:.4g} s ({}; critical {:.4g} s, safety factor {:g}), neighbour skin {:g} m; contact state "
                     "beside the lists: {} listed pairs, {} particle-wall entries\n",
                     dt_, limiter_, dt_crit_, scene_.dem.safety_factor, search_.radius() - 2 * r_max_, contacts_.size(),
                     walls_.size());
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

template class Dem<2>;
template class Dem<3>;

}  // namespace cf::dem_method
