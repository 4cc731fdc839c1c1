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
template <int D>
ContactRecords Dem<D>::records(bool pairs, bool walls) const {
  ContactRecords rec(fields_);
  if (pairs && !contacts_.flags.empty()) {
    for (std::size_t i = 0; i < n_; ++i) {
      const std::uint32_t* list = search_.begin(i);
      const std::size_t e0 = search_.first(i);
      for (std::size_t e = 0, count = search_.end(i) - list; e < count; ++e)
        if (contacts_.flags[e0 + e] & kActive) rec.add(id_[i], id_[list[e]], contacts_, e0 + e);
    }
  }
  if (pairs)
    for (std::size_t k = 0; k < far_ids_.size(); ++k)
      if ((far_.flags[k] & (kActive | kBonded)) == (kActive | kBonded)) rec.add(far_ids_[k][0], far_ids_[k][1], far_, k);
  if (walls && wall_first_.size() == n_ + 1)
    for (std::size_t i = 0; i < n_; ++i)
      for (std::uint32_t k = wall_first_[i]; k < wall_first_[i + 1]; ++k)
        if (walls_.flags[k] & kActive) rec.add(id_[i], wall_code(wall_of_[k]), walls_, k);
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

// The walls each particle may touch (see wall_first_), each entry taking its record.
template <int D>
void Dem<D>::near_walls(const std::vector<Vec3>& shift, ContactRecords* given) {
  ContactRecords own(fields_);
  if (!given) own = records(false, true);
  ContactRecords& rec = given ? *given : own;
  rec.index(n_);
  wall_first_.assign(n_ + 1, 0);
  auto near = [&](std::size_t i, int w) { return wall_distance(w, shift[w], x_build_ + i * D, nullptr) < r_[i] + skin_; };
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_; ++i)
    for (int w = 0; w < nw_; ++w) wall_first_[i + 1] += near(i, w);
  for (std::size_t i = 0; i < n_; ++i) wall_first_[i + 1] += wall_first_[i];
  wall_of_.resize(wall_first_[n_]);
  walls_.reset(wall_first_[n_]);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_; ++i) {
    std::uint32_t k = wall_first_[i];
    for (int w = 0; w < nw_; ++w)
      if (near(i, w)) {
        wall_of_[k] = static_cast<std::uint16_t>(w);
        rec.take(id_[i], wall_code(w), false, walls_, k++);
      }
  }
  wall_shift_built_ = shift;
  near_valid_ = true;
}

// Builds the neighbour and wall lists from the build positions and puts the contacts of `rec` into
// them.
template <int D>
void Dem<D>::build_list(ContactRecords& rec) {
  search_.build(x_build_, n_);
  place_pair_records(rec);
  std::vector<Vec3> shift(nw_), vel(nw_);
  for (int w = 0; w < nw_; ++w) wall_state(w, clock_.time, shift[w], vel[w]);
  near_walls(shift, &rec);
}

template <int D>
void Dem<D>::clear_contacts() {
  contacts_.reset(0), walls_.reset(0), far_.reset(0);
  far_ids_.clear(), wall_first_.clear(), wall_of_.clear();
  near_valid_ = false;
}

template <int D>
bool Dem<D>::begin_step(ParticleStore& store) {
  if (!search_.needs_rebuild(x_, n_)) return false;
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
  std::copy(x_, x_ + n_ * D, x_build_);
  build_list(rec);
  return true;
}

template <int D>
void Dem<D>::restore_arrays(const std::map<std::string, std::string>& saved) {
  resumed_ = std::make_unique<ContactRecords>(ContactRecords::from_arrays(fields_, saved));
}

#define CF_DEM_LISTS(D)                                                                  \
  template void Dem<D>::wall_state(int, double, Vec3&, Vec3&) const;                     \
  template double Dem<D>::wall_distance(int, const Vec3&, const double*, double*) const; \
  template ContactRecords Dem<D>::records(bool, bool) const;                             \
  template void Dem<D>::place_pair_records(ContactRecords&);                             \
  template void Dem<D>::near_walls(const std::vector<Vec3>&, ContactRecords*);           \
  template void Dem<D>::build_list(ContactRecords&);                                     \
  template void Dem<D>::clear_contacts();                                                \
  template bool Dem<D>::begin_step(ParticleStore&);                                      \
  template void Dem<D>::restore_arrays(const std::map<std::string, std::string>&);
CF_DEM_LISTS(2)
CF_DEM_LISTS(3)
#undef CF_DEM_LISTS

}  // namespace cf::dem_method
