// The DEM's lists and the contact state kept beside them: walls' positions and distances, the
// rebuild of the neighbour and wall lists with their contacts carried over (contact_store.hpp),
// the far entries of bonded pairs beyond the list, and the contacts of a checkpoint.
#include "methods/dem/dem_method.hpp"

namespace cf::dem_method {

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

// The contacts now held, as records: those of listed pairs and far bonds (pairs), of walls (walls).
// In particle order (each thread gathers a contiguous range, joined in thread order): listed pairs,
// then far bonds, then walls.
template <int D>
ContactRecords Dem<D>::records(bool pairs, bool walls) const {
  const bool list = pairs && !contacts_.flags.empty(), near = walls && !wall_owner_.empty();
  const int threads = omp_get_max_threads();
  std::vector<ContactRecords> listed(threads, ContactRecords(fields_)), walled(threads, ContactRecords(fields_));
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const std::size_t lo = n_ * t / threads, hi = n_ * (t + 1) / threads;
    for (std::size_t i = lo; i < hi && list; ++i) {
      const std::uint32_t* partners = search_.begin(i);
      const std::size_t e0 = search_.first(i);
      for (std::size_t e = 0, count = search_.end(i) - partners; e < count; ++e)
        if (contacts_.flags[e0 + e] & kActive) listed[t].add(id_[i], id_[partners[e]], contacts_, e0 + e);
    }
    const std::size_t m = wall_owner_.size(), k0 = m * t / threads, k1 = m * (t + 1) / threads;
    for (std::size_t k = k0; k < k1 && near; ++k)
      if (walls_.flags[k] & kActive) walled[t].add(id_[wall_owner_[k]], wall_code(wall_of_[k]), walls_, k);
  }
  ContactRecords rec(fields_);
  for (const auto& part : listed) rec.append(part);
  if (pairs)
    for (std::size_t k = 0; k < far_ids_.size(); ++k)
      if ((far_.flags[k] & (kActive | kBonded)) == (kActive | kBonded)) rec.add(far_ids_[k][0], far_ids_[k][1], far_, k);
  for (const auto& part : walled) rec.append(part);
  return rec;
}

// After a build of the neighbour list: each listed pair takes its record, from either side (a sort
// may have swapped which of the two owns it). A bonded pair no longer listed becomes a far entry.
template <int D>
void Dem<D>::place_pair_records(ContactRecords& rec) {
  contacts_.reset(search_.pair_count());
  rec.index(n_);
  if (rec.size() > 0) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n_; ++i) {
      const std::uint32_t* list = search_.begin(i);
      const std::size_t e0 = search_.first(i);
      for (std::size_t e = 0, count = search_.end(i) - list; e < count; ++e) rec.take(id_[i], id_[list[e]], true, contacts_, e0 + e);
    }
  }
  std::vector<std::size_t> far;
  for (std::size_t k = 0; k < rec.size(); ++k)
    if (!rec.used(k) && rec.partner(k) >= 0 && (rec.flags(k) & kBonded)) far.push_back(k);
  far_.reset(far.size());
  far_ids_.resize(far.size());
  for (std::size_t f = 0; f < far.size(); ++f) {
    rec.put(far[f], far_, f, false);
    far_ids_[f] = {rec.owner(far[f]), rec.partner(far[f])};
  }
}

// The walls each particle may touch (see wall_owner_), each entry taking its record.
template <int D>
void Dem<D>::near_walls(const std::vector<Vec3>& shift, ContactRecords* given) {
  ContactRecords own(fields_);
  if (!given) own = records(false, true);
  ContactRecords& rec = given ? *given : own;
  rec.index(n_);
  const double* x_build = search_.positions_at_build();
  auto near = [&](std::size_t i, int w) { return wall_distance(w, shift[w], x_build + i * D, nullptr) < r_[i] + skin_; };
  std::vector<std::uint32_t> first(n_ + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_; ++i)
    for (int w = 0; w < nw_; ++w) first[i + 1] += near(i, w);
  for (std::size_t i = 0; i < n_; ++i) first[i + 1] += first[i];
  wall_owner_.resize(first[n_]), wall_of_.resize(first[n_]);
  walls_.reset(first[n_]);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_; ++i) {
    std::uint32_t k = first[i];
    for (int w = 0; w < nw_; ++w)
      if (near(i, w)) {
        wall_owner_[k] = static_cast<std::uint32_t>(i), wall_of_[k] = static_cast<std::uint16_t>(w);
        rec.take(id_[i], wall_code(w), false, walls_, k++);
      }
  }
  wall_shift_built_ = shift;
  near_valid_ = true;
}

// Builds the neighbour and wall lists from the positions x_build and puts the contacts of `rec`
// into them.
template <int D>
void Dem<D>::build_list(ContactRecords& rec, const double* x_build) {
  search_.build(x_build, n_);
  rebuild_due_ = false;
  place_pair_records(rec);
  std::vector<Vec3> shift(nw_), vel(nw_);
  for (int w = 0; w < nw_; ++w) wall_state(w, clock_.time, shift[w], vel[w]);
  near_walls(shift, &rec);
  balance();
}

// Splits the blocks of particles between the threads by the work of the contact pass (listed
// pairs, contacts, walls; a bed settling under its free-falling top has most of it at one end of
// the cell order), and gives the slabs the rows each thread writes: its particles' and their
// partners' (later in index, mostly close by: the order is the cell order).
template <int D>
void Dem<D>::balance() {
  const int threads = omp_get_max_threads();
  const std::size_t blocks = (n_ + kBlock - 1) / kBlock;
  std::vector<double> work(blocks + 1, 0.0);
#pragma omp parallel for schedule(static)
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    double w = 0;
    for (std::size_t i = blk * kBlock, end = std::min(n_, (blk + 1) * kBlock); i < end; ++i) {
      const std::size_t e0 = search_.first(i), e1 = search_.first(i) + (search_.end(i) - search_.begin(i));
      w += 1 + static_cast<double>(e1 - e0);
      for (std::size_t e = e0; e < e1; ++e) w += 3.0 * (contacts_.flags[e] & kActive);
    }
    work[blk + 1] = w;
  }
  for (std::uint32_t i : wall_owner_) work[i / kBlock + 1] += 2;
  for (std::size_t blk = 0; blk < blocks; ++blk) work[blk + 1] += work[blk];
  block_split_.assign(threads + 1, blocks);
  block_split_[0] = 0;
  for (int t = 1; t < threads; ++t)
    block_split_[t] = std::lower_bound(work.begin(), work.end(), work[blocks] * t / threads) - work.begin();
  for (int t = 1; t <= threads; ++t) block_split_[t] = std::max(block_split_[t], block_split_[t - 1]);
  std::vector<std::array<std::size_t, 2>> rows(threads);
#pragma omp parallel for schedule(static, 1)
  for (int t = 0; t < threads; ++t) {
    const std::size_t lo = std::min(n_, block_split_[t] * kBlock), hi = std::min(n_, block_split_[t + 1] * kBlock);
    std::size_t top = hi;
    for (std::size_t i = lo; i < hi; ++i)
      for (const std::uint32_t* j = search_.begin(i); j != search_.end(i); ++j) top = std::max<std::size_t>(top, *j + 1);
    rows[t] = {lo, top};
  }
  for (const auto& ids : far_ids_) {
    const std::size_t i = index_of_[ids[0]], j = index_of_[ids[1]];
    for (int t = 0; t < threads; ++t)
      if (std::min(n_, block_split_[t] * kBlock) <= i && i < std::min(n_, block_split_[t + 1] * kBlock))
        rows[t][0] = std::min(rows[t][0], j), rows[t][1] = std::max(rows[t][1], j + 1);
  }
  slabs_.set_ranges(std::move(rows));
}

template <int D>
void Dem<D>::clear_contacts() {
  contacts_.reset(0), walls_.reset(0), far_.reset(0);
  far_ids_.clear(), wall_owner_.clear(), wall_of_.clear();
  near_valid_ = false;
}

template <int D>
bool Dem<D>::begin_step(ParticleStore& store) {
  // The last step's drift found whether a particle moved more than skin/2 (advance()).
  if (!rebuild_due_ && search_.size() == n_) return false;
  ContactRecords rec = records(true, true);
  // The sort and the reorder of every field (serial, into fresh zeroed buffers) cost about as much
  // as the list build; a particle moves at most skin/2 between rebuilds, so the cell order holds
  // for a few.
  if (++builds_since_sort_ >= kSortEvery) {
    builds_since_sort_ = 0;
    auto order = search_.sorted_order(x_, n_);
    store.reorder(order);
    bind(store);
    refresh_index();
  }
  build_list(rec, x_);
  return true;
}

// The checkpoint's share of the method: its contacts, and the positions of the last list build by
// particle id (a resumed run builds the same list from them).
template <int D>
std::map<std::string, std::string> Dem<D>::saved_arrays() const {
  auto arrays = records(true, true).arrays();
  // By particle id, as the records are: the checkpoint does not depend on the particle order.
  const double* xb = search_.positions_at_build();
  std::vector<double> by_id(xb ? n_ * D : 0);
  for (std::size_t i = 0; i < n_ && xb; ++i) std::copy_n(xb + i * D, D, by_id.data() + id_[i] * D);
  arrays["dem.position_at_build"] = std::string(reinterpret_cast<const char*>(by_id.data()), by_id.size() * sizeof(double));
  return arrays;
}

template <int D>
void Dem<D>::restore_arrays(const std::map<std::string, std::string>& saved) {
  resumed_ = std::make_unique<ContactRecords>(ContactRecords::from_arrays(fields_, saved));
  const auto it = saved.find("dem.position_at_build");
  if (it == saved.end()) throw std::runtime_error("the checkpoint has no dem.position_at_build");
  resumed_x_build_.resize(it->second.size() / sizeof(double));
  std::memcpy(resumed_x_build_.data(), it->second.data(), resumed_x_build_.size() * sizeof(double));
}

#define CF_DEM_LISTS(D)                                                                  \
  template void Dem<D>::wall_state(int, double, Vec3&, Vec3&) const;                     \
  template double Dem<D>::wall_distance(int, const Vec3&, const double*, double*) const; \
  template ContactRecords Dem<D>::records(bool, bool) const;                             \
  template void Dem<D>::place_pair_records(ContactRecords&);                             \
  template void Dem<D>::near_walls(const std::vector<Vec3>&, ContactRecords*);           \
  template void Dem<D>::build_list(ContactRecords&, const double*);                       \
  template void Dem<D>::clear_contacts();                                                \
  template void Dem<D>::balance();                                                       \
  template bool Dem<D>::begin_step(ParticleStore&);                                      \
  template void Dem<D>::restore_arrays(const std::map<std::string, std::string>&);      \
  template std::map<std::string, std::string> Dem<D>::saved_arrays() const;
CF_DEM_LISTS(2)
CF_DEM_LISTS(3)
#undef CF_DEM_LISTS

}  // namespace cf::dem_method
