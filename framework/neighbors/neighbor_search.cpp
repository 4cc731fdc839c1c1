#include "neighbors/neighbor_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <omp.h>
#include <stdexcept>

namespace cf {

NeighborSearch::NeighborSearch(const Domain& domain, double cutoff, double skin, Pairs pairs)
    : domain_(domain), cutoff_(cutoff), skin_(skin), half_(pairs == Pairs::half) {
  if (!(cutoff > 0) || skin < 0) throw std::invalid_argument("neighbour search: cutoff must be > 0, skin >= 0");
  for (int a = 0; a < domain.dim; ++a)
    if (domain.periodic[a] && domain.length(a) < 2 * (cutoff + skin))
      throw std::invalid_argument("neighbour search: a periodic length must be at least twice the search radius");
}

void NeighborSearch::setup_grid(const double* x, std::size_t n) {
  const int dim = domain_.dim;
  const double r = radius();
  for (int a = 0; a < 3; ++a) {
    ncell_[a] = 1, origin_[a] = 0, cell_size_[a] = 1;
    if (a >= dim) continue;
    if (domain_.periodic[a]) {
      origin_[a] = domain_.lo[a];
      ncell_[a] = std::max(1, static_cast<int>(std::floor(domain_.length(a) / r)));
      cell_size_[a] = domain_.length(a) / ncell_[a];
      continue;
    }
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t i = 0; i < n; ++i) lo = std::min(lo, x[i * dim + a]), hi = std::max(hi, x[i * dim + a]);
    if (n == 0) lo = hi = 0;
    origin_[a] = lo;
    cell_size_[a] = r;
    ncell_[a] = std::max(1, static_cast<int>(std::floor((hi - lo) / r)) + 1);
  }
  // A few particles far apart would ask for a huge, empty grid: grow the cells instead.
  const double limit = 8.0 * static_cast<double>(n) + 1024;
  for (bool grew = true; grew && static_cast<double>(ncell_[0]) * ncell_[1] * ncell_[2] > limit;) {
    grew = false;
    for (int a = 0; a < dim; ++a) {
      if (domain_.periodic[a] || ncell_[a] == 1) continue;
      cell_size_[a] *= 2;
      ncell_[a] = (ncell_[a] + 1) / 2;
      grew = true;
    }
  }
}

// Cell coordinate along axis a: wrapped along a periodic axis (positions need not lie in the box,
// distances use the shortest image), clamped to the grid otherwise.
int NeighborSearch::cell_coord(int a, double xa) const {
  const double c = std::floor((xa - origin_[a]) / cell_size_[a]);
  if (domain_.periodic[a]) {
    const double w = c - ncell_[a] * std::floor(c / ncell_[a]);
    return std::clamp(static_cast<int>(w), 0, ncell_[a] - 1);
  }
  return static_cast<int>(std::clamp(c, 0.0, static_cast<double>(ncell_[a] - 1)));
}

std::int64_t NeighborSearch::cell_of(const double* xi) const {
  std::int64_t idx = 0;
  for (int a = domain_.dim - 1; a >= 0; --a) idx = idx * ncell_[a] + cell_coord(a, xi[a]);
  return idx;
}

std::vector<std::size_t> NeighborSearch::sorted_order(const double* x, std::size_t n, const std::int32_t* group) {
  setup_grid(x, n);
  const std::int64_t ncells = static_cast<std::int64_t>(ncell_[0]) * ncell_[1] * ncell_[2];
  std::vector<std::int64_t> key(n);
  std::int64_t keys = ncells;
#pragma omp parallel for schedule(static) reduction(max : keys)
  for (std::size_t i = 0; i < n; ++i) {
    key[i] = (group ? group[i] : 0) * ncells + cell_of(x + i * domain_.dim);
    keys = std::max(keys, key[i] + 1);
  }
  // A counting sort by key: stable, as the comparison sort it replaces, and linear in n.
  std::vector<std::size_t> start(static_cast<std::size_t>(keys) + 1, 0), order(n);
  for (std::size_t i = 0; i < n; ++i) ++start[key[i] + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  for (std::size_t i = 0; i < n; ++i) order[start[key[i]]++] = i;
  return order;
}

template <class Visit>
void NeighborSearch::for_each_candidate(std::size_t i, const double* x, Visit&& visit) const {
  const int dim = domain_.dim;
  const double* xi = x + i * dim;
  const double r2 = radius() * radius();
  const bool periodic = domain_.any_periodic();
  // Cells to visit along each axis: the neighbours, wrapped where periodic, each at most once.
  int cells[3][3] = {};
  int count[3] = {1, 1, 1};
  for (int a = 0; a < 3; ++a) {
    cells[a][0] = 0;
    if (a >= dim) continue;
    int c = cell_coord(a, xi[a]);
    count[a] = 0;
    for (int o = -1; o <= 1; ++o) {
      int cc = c + o;
      if (domain_.periodic[a]) cc = (cc % ncell_[a] + ncell_[a]) % ncell_[a];
      else if (cc < 0 || cc >= ncell_[a]) continue;
      bool seen = false;
      for (int k = 0; k < count[a]; ++k) seen |= cells[a][k] == cc;
      if (!seen) cells[a][count[a]++] = cc;
    }
  }
  for (int kz = 0; kz < count[2]; ++kz)
    for (int ky = 0; ky < count[1]; ++ky)
      for (int kx = 0; kx < count[0]; ++kx) {
        std::int64_t cell = (static_cast<std::int64_t>(cells[2][kz]) * ncell_[1] + cells[1][ky]) * ncell_[0] + cells[0][kx];
        for (std::uint32_t s = cell_start_[cell]; s < cell_start_[cell + 1]; ++s) {
          std::uint32_t j = cell_items_[s];
          if (j == i || (half_ && j < i)) continue;
          double d[3] = {0, 0, 0};
          for (int a = 0; a < dim; ++a) d[a] = xi[a] - x[j * dim + a];
          if (periodic) domain_.min_image(d);
          if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < r2) visit(j);
        }
      }
}

void NeighborSearch::build(const double* x, std::size_t n, std::size_t passive_from) {
  if (n > std::numeric_limits<std::uint32_t>::max()) throw std::length_error("too many particles for 32-bit lists");
  setup_grid(x, n);
  const std::size_t ncells = static_cast<std::size_t>(ncell_[0]) * ncell_[1] * ncell_[2];
  std::vector<std::uint32_t> cell(n);
  cell_start_.assign(ncells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) cell_start_[(cell[i] = static_cast<std::uint32_t>(cell_of(x + i * domain_.dim))) + 1]++;
  std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
  cell_items_.resize(n);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) cell_items_[fill[cell[i]]++] = static_cast<std::uint32_t>(i);

  // One pass over the candidates: each thread gathers the lists of its contiguous block of
  // particles, then copies them into place once the offsets are known.
  offsets_.assign(n + 1, 0);
  if (local_.size() < static_cast<std::size_t>(omp_get_max_threads())) local_.resize(omp_get_max_threads());
#pragma omp parallel
  {
    const std::size_t threads = omp_get_num_threads(), t = omp_get_thread_num();
    const std::size_t lo = n * t / threads, hi = n * (t + 1) / threads;
    std::vector<std::uint32_t>& mine = local_[t];
    mine.clear();
    for (std::size_t i = lo; i < hi; ++i) {
      const std::size_t before = mine.size();
      const bool passive = i >= passive_from;
      for_each_candidate(i, x, [&](std::uint32_t j) {
        if (!(passive && j >= passive_from)) mine.push_back(j);
      });
      offsets_[i + 1] = static_cast<std::uint32_t>(mine.size() - before);
    }
#pragma omp barrier
#pragma omp single
    {
      std::partial_sum(offsets_.begin(), offsets_.end(), offsets_.begin());
      neighbors_.resize(offsets_[n]);
    }
    std::copy(mine.begin(), mine.end(), neighbors_.begin() + offsets_[lo]);
    // Released: kept, they would hold a second copy of the list between builds.
    std::vector<std::uint32_t>().swap(mine);
  }
  x_at_build_.assign(x, x + n * domain_.dim);
  // The cells serve the build alone: released, as the per-thread lists.
  std::vector<std::uint32_t>().swap(cell_start_);
  std::vector<std::uint32_t>().swap(cell_items_);
  ++builds_;
}

bool NeighborSearch::needs_rebuild(const double* x, std::size_t n) const {
  if (x_at_build_.size() != n * domain_.dim) return true;
  const int dim = domain_.dim;
  const double limit2 = 0.25 * skin_ * skin_;
  const bool periodic = domain_.any_periodic();  // tested once: this runs over every particle every step
  double worst = 0;
#pragma omp parallel for reduction(max : worst) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    double d[3] = {0, 0, 0};
    for (int a = 0; a < dim; ++a) d[a] = x[i * dim + a] - x_at_build_[i * dim + a];
    if (periodic) domain_.min_image(d);
    worst = std::max(worst, d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  }
  return worst > limit2;
}

std::size_t NeighborSearch::allocated_bytes() const {
  std::size_t local = 0;
  for (const auto& v : local_) local += v.capacity();
  return 4 * (cell_start_.capacity() + cell_items_.capacity() + offsets_.capacity() + neighbors_.capacity() + local) +
         8 * x_at_build_.capacity();
}

}  // namespace cf
