#include "methods/dem/dem_method.hpp"

namespace cf::dem_method {

// Contact forces and torques of the current positions into the slabs. With bond_pass, creates the
// bonds of the start instead: every pair within its law's bond gap gets a bonded contact.
template <int D>
void Dem<D>::contact_forces(double t, double dt, bool bond_pass) {
  slabs_.prepare(n_, W);
  wshift_.resize(nw_), wvel_.resize(nw_), wactive_.resize(nw_);
  for (int w = 0; w < nw_; ++w) wall_state(w, t, wshift_[w], wvel_[w]);
  // A wall past its active_until touches nothing; its contacts end.
  for (int w = 0; w < nw_; ++w) wactive_[w] = t < scene_.dem.walls[w].active_until && wall_on_[w];
  for (int w = 0; w < nw_ && near_valid_; ++w) {
    double moved2 = 0;
    for (int a = 0; a < D; ++a) moved2 += (wshift_[w][a] - wall_shift_built_[w][a]) * (wshift_[w][a] - wall_shift_built_[w][a]);
    near_valid_ = moved2 <= 0.0625 * skin_ * skin_;
  }
  if (!near_valid_) near_walls(wshift_, nullptr);
  if (block_split_.size() != static_cast<std::size_t>(omp_get_max_threads()) + 1) balance();  // a new thread count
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
  std::uint8_t* pair_flags = contacts_.flags.data();
  std::uint8_t* wall_flags = walls_.flags.data();
#pragma omp parallel
  {
    slabs_.clear_own();
    double* slab = slabs_.slab();
    std::vector<Buffer>& buf = tbuf_[omp_get_thread_num()];
    auto push = [&](int pi, ContactTable& table, std::size_t slot, std::uint32_t i, std::uint32_t j, bool fresh, const double* nrm,
                    double delta, const double* ai, const double* aj, const double* vrel, const double* wrel, double meff,
                    double reff, double rmin) __attribute__((always_inline)) {
      Buffer& b = buf[pi];
      const PairType& pt = pairs_[pi];
      if (b.table != &table && b.n > 0) flush(b, pt, slab, dt);
      b.table = &table;
      // Structure of arrays (ContactBatch): component c of contact k at [c * kCap + k].
      constexpr std::size_t C = Buffer::kCap;
      const std::size_t k = b.n;
      double *bn = b.normal.data() + k, *bv = b.rv.data() + k, *bai = b.ai.data() + k, *baj = b.aj.data() + k;
      double* bw = b.rw.data() + k;
      for (int a = 0; a < D; ++a) bn[a * C] = nrm[a], bv[a * C] = vrel[a], bai[a * C] = ai[a], baj[a * C] = aj[a];
      for (int a = 0; a < S; ++a) bw[a * C] = wrel[a];
      b.overlap[k] = delta, b.meff[k] = meff, b.reff[k] = reff, b.rmin[k] = rmin;
      // Plain loops, unrolled for the usual vector state: a library copy of a few doubles costs
      // more than the copy.
      for (std::size_t f = 0; f < pt.fields.size(); ++f) {
        const int comps = fields_[pt.fields[f]].comps;
        const double* from = table.state[pt.fields[f]].data() + slot * comps;
        double* to = b.state_ptr[f] + k;
        if (comps == D)
          for (int c = 0; c < D; ++c) to[c * C] = from[c];
        else
          for (int c = 0; c < comps; ++c) to[c * C] = from[c];
      }
      b.i[k] = i, b.j[k] = j, b.slot[k] = slot;
      // The byte stores last: they may alias everything, and would make the stores above reload.
      b.fresh[k] = fresh, b.bonded[k] = (table.flags[slot] & kBonded) != 0;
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
    // The contact of particles i and j (in contact or bonded) to the batch of its pair type.
    auto push_pair = [&](int pi, ContactTable& table, std::size_t slot, std::size_t i, std::size_t j, const double* d, double d2,
                         bool fresh) __attribute__((always_inline)) {
      const double ri = r_[i], rsum = ri + r_[j];
      const double dist = std::sqrt(d2), inv = 1 / dist;
      double n[D], ai[D], aj[D], vrel[D], wrel[S], vi[D], vj[D];
      const double delta = rsum - dist, li = ri - 0.5 * delta, lj = r_[j] - 0.5 * delta;
      for (int a = 0; a < D; ++a) n[a] = d[a] * inv, ai[a] = li * n[a], aj[a] = -lj * n[a];
      spin_velocity(w_ + i * S, ai, vi);
      spin_velocity(w_ + j * S, aj, vj);
      for (int a = 0; a < D; ++a) vrel[a] = v_[i * D + a] + vi[a] - v_[j * D + a] - vj[a];
      for (int a = 0; a < S; ++a) wrel[a] = w_[i * S + a] - w_[j * S + a];
      const double mi = body_mass(i), mj = body_mass(j);
      push(pi, table, slot, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j), fresh, n, delta, ai, aj, vrel, wrel,
           mi * mj / (mi + mj), ri * r_[j] / rsum, std::min(ri, r_[j]));
    };
    auto separation = [&](std::size_t i, std::size_t j, double* d) {
      for (int a = 0; a < D; ++a) d[a] = x_[j * D + a] - x_[i * D + a];
      if (periodic) scene_.domain.min_image(d);
      double d2 = 0;
      for (int a = 0; a < D; ++a) d2 += d[a] * d[a];
      return d2;
    };
    // The blocks of this thread: a contiguous share of equal work (balance()), so that the rows it
    // writes are a narrow range of the slabs and the sums keep the thread order.
    const int me = omp_get_thread_num();
    const std::size_t b_lo = block_split_[me], b_hi = block_split_[me + 1];
    // The wall entries, sorted by particle: this thread's start at its first particle.
    std::size_t wk = std::lower_bound(wall_owner_.begin(), wall_owner_.end(), std::min(n_, b_lo * kBlock)) - wall_owner_.begin();
    for (std::size_t blk = b_lo; blk < b_hi; ++blk) {
      const std::size_t s0 = blk * kBlock, s1 = std::min(n_, s0 + kBlock);
      for (std::size_t i = s0; i < s1; ++i) {
        const double ri = r_[i];
        const std::uint32_t* list = search_.begin(i);
        const std::size_t e0 = search_.first(i);
        std::uint8_t* flags = pair_flags + e0;
        for (std::size_t e = 0, count = search_.end(i) - list; e < count; ++e) {
          const std::uint32_t j = list[e];
          double d[3] = {0, 0, 0};
          const double d2 = separation(i, j, d);
          const double rsum = ri + r_[j];
          const std::uint8_t fl = flags[e];
          // Most listed pairs do not touch; only a bond makes them a contact.
          if (!bond_pass && !(fl & kBonded) && d2 >= rsum * rsum) {
            if (fl) flags[e] = 0;
            continue;
          }
          if (clump_ && clump_[i] >= 0 && clump_[i] == clump_[j]) continue;  // rigid: no internal contact
          const int pi = pair_index(mat_[i], mat_[j], false);
          if (bond_pass) {
            const PairType& pt = pairs_[pi];
            // A clumped particle meets the others through the linear contact only (dissertation
            // Fig. 4.2 a), unless the standing time's bonds are placed across clumps;
            // bond_placement: flocculated — only two flocculated particles bond (Fig. 4.2 b).
            const double reach = rsum + pt.bond_gap;
            if (pt.bonds && d2 < reach * reach && !(clump_ && !bonds_across_clumps_ && (clump_[i] >= 0 || clump_[j] >= 0)) &&
                (flocculated_.empty() || (flocculated_[id_[i]] && flocculated_[id_[j]])))
              contacts_.activate(e0 + e, kActive | kBonded);
            continue;
          }
          const bool fresh = !(fl & kActive);
          if (fresh) contacts_.activate(e0 + e, kActive);
          push_pair(pi, contacts_, e0 + e, i, j, d, d2, fresh);
        }
        if (bond_pass) continue;
        const double* xi = x_ + i * D;
        while (wk < wall_owner_.size() && wall_owner_[wk] < i) ++wk;
        for (; wk < wall_owner_.size() && wall_owner_[wk] == i; ++wk) {
          const std::size_t k = wk;
          const int w = wall_of_[k];
          double n[D] = {};
          const double dist = wactive_[w] ? wall_distance(w, wshift_[w], xi, n) : ri;
          if (dist >= ri) {
            if (wall_flags[k]) wall_flags[k] = 0;
            continue;
          }
          const bool fresh = !(wall_flags[k] & kActive);
          if (fresh) walls_.activate(k, kActive);
          double ai[D], aj[D], vrel[D], vi[D];
          for (int a = 0; a < D; ++a) ai[a] = dist * n[a], aj[a] = 0;
          spin_velocity(w_ + i * S, ai, vi);
          for (int a = 0; a < D; ++a) vrel[a] = v_[i * D + a] + vi[a] - wvel_[w][a];
          push(pair_index(mat_[i], w, true), walls_, k, static_cast<std::uint32_t>(i), kWall, fresh, n, ri - dist, ai, aj, vrel,
               w_ + i * S, body_mass(i), ri, ri);
        }
      }
      for (std::size_t p = 0; p < pairs_.size(); ++p) flush(buf[p], pairs_[p], slab, dt);
    }
    // Bonded pairs beyond the list: held by their bond alone until their law breaks it.
    if (!bond_pass) {
      // Each by the thread whose blocks hold its owner (balance() widened that thread's rows to j).
      const std::size_t p_lo = std::min(n_, b_lo * kBlock), p_hi = std::min(n_, b_hi * kBlock);
      for (std::size_t k = 0; k < far_ids_.size(); ++k) {
        const std::size_t i = index_of_[far_ids_[k][0]], j = index_of_[far_ids_[k][1]];
        if (i < p_lo || i >= p_hi || !(far_.flags[k] & kBonded)) continue;
        double d[3] = {0, 0, 0};
        const double d2 = separation(i, j, d);
        push_pair(pair_index(mat_[i], mat_[j], false), far_, k, i, j, d, d2, false);
      }
      for (std::size_t p = 0; p < pairs_.size(); ++p) flush(buf[p], pairs_[p], slab, dt);
    }
  }
}

template <int D>
void Dem<D>::flush(Buffer& b, const PairType& pt, double* slab, double dt) const {
  const std::size_t n = b.n;
  if (n == 0) return;
  // The outputs of the n contacts, whose components lie kCap apart.
  for (int a = 0; a < D; ++a) std::fill_n(b.force.data() + a * Buffer::kCap, n, 0.0);
  for (int a = 0; a < S; ++a) std::fill_n(b.ti.data() + a * Buffer::kCap, n, 0.0), std::fill_n(b.tj.data() + a * Buffer::kCap, n, 0.0);
  constexpr std::size_t C = Buffer::kCap;
  ContactBatch cb;
  cb.dim = D, cb.spin = S, cb.n = n, cb.stride = C, cb.pair = pt.kind, cb.dt = dt;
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
    double* to = b.table->state[pt.fields[f]].data();
    if (comps == D)
      for (std::size_t k = 0; k < n; ++k)
        for (int c = 0; c < D; ++c) to[slot[k] * D + c] = from[c * C + k];
    else
      for (std::size_t k = 0; k < n; ++k)
        for (int c = 0; c < comps; ++c) to[slot[k] * comps + c] = from[c * C + k];
  }
  std::uint8_t* flags = b.table->flags.data();
  for (std::size_t k = 0; k < n; ++k) flags[slot[k]] = kActive | (b.bonded[k] ? kBonded : 0);
  const std::uint32_t *bi = b.i.data(), *bj = b.j.data();
  const double *force = b.force.data(), *ti = b.ti.data(), *tj = b.tj.data();
  for (std::size_t k = 0; k < n; ++k) {
    double* si = slab + static_cast<std::size_t>(bi[k]) * W;
    for (int a = 0; a < D; ++a) si[a] += force[a * C + k];
    for (int a = 0; a < S; ++a) si[D + a] += ti[a * C + k];
    if (bj[k] != kWall) {
      double* sj = slab + static_cast<std::size_t>(bj[k]) * W;
      for (int a = 0; a < D; ++a) sj[a] -= force[a * C + k];
      for (int a = 0; a < S; ++a) sj[D + a] += tj[a * C + k];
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
  // The kick and drift, and in the same pass how far each particle has moved since the list was
  // built: the next begin_step rebuilds it when one has moved more than skin/2.
  const double* x_build = search_.positions_at_build();
  double moved2 = 0;
#pragma omp parallel for schedule(static) reduction(max : moved2)
  for (std::size_t i = 0; i < n_; ++i) {
    if (!free_particle(i)) continue;
    const double im = 1 / m_[i], iI = 1 / (c * m_[i] * r_[i] * r_[i]);
    for (int a = 0; a < D; ++a) {
      v_[i * D + a] += half * f_[i * D + a] * im;
      x_[i * D + a] += dt * v_[i * D + a];
    }
    for (int a = 0; a < S; ++a) w_[i * S + a] += half * t_[i * S + a] * iI;
    if (periodic) scene_.domain.wrap(x_ + i * D);
    moved2 = std::max(moved2, displacement2(i, x_build, periodic));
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
    for (std::int64_t id : b.ids) moved2 = std::max(moved2, displacement2(index_of_[id], x_build, periodic));
  }
  rebuild_due_ = moved2 > 0.25 * skin_ * skin_;
  contact_forces(t + dt, dt, false);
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

// The step's members for both dimensions (the class itself is instantiated in dem_setup.cpp).
#define CF_DEM_STEP(D)                                                     \
  template void Dem<D>::contact_forces(double, double, bool);              \
  template void Dem<D>::flush(Buffer&, const PairType&, double*, double) const; \
  template StepStats Dem<D>::advance(ParticleStore&);                      \
  template void Dem<D>::fail(const std::string&, std::size_t, double);
CF_DEM_STEP(2)
CF_DEM_STEP(3)
#undef CF_DEM_STEP

}  // namespace cf::dem_method

namespace cf {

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

std::unique_ptr<Method> make_dem(const RunModel& model) { return make_for_dimension<dem_method::Dem>(model); }

}  // namespace cf
