// Cell lists and Verlet neighbour lists in 2D and 3D, periodic along any axis.
//
// A build sorts the particles into cells of size ≥ cutoff + skin and records, for every particle,
// the others within cutoff + skin: all of them (a full list, each pair seen from both sides), or
// only those of higher index (a half list, each pair once, for loops that apply a pair's result
// to both particles). The list stays valid until some particle has moved more than skin/2.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "neighbors/domain.hpp"

namespace cf {

class NeighborSearch {
 public:
  enum class Pairs { full, half };
  NeighborSearch(const Domain& domain, double cutoff, double skin, Pairs pairs = Pairs::full);

  // Particle order that sorts by (group, cell): new index k is old index order[k]. `group` may be
  // null; otherwise particles of a lower group come first (the SPH keeps materials contiguous).
  std::vector<std::size_t> sorted_order(const double* x, std::size_t n, const std::int32_t* group = nullptr);

  // Pairs of two particles at or beyond index `passive_from` are left out (SPH boundary particles
  // interact with the fluid only).
  void build(const double* x, std::size_t n, std::size_t passive_from = SIZE_MAX);
  bool needs_rebuild(const double* x, std::size_t n) const;

  std::size_t size() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  const std::uint32_t* begin(std::size_t i) const { return neighbors_.data() + offsets_[i]; }
  const std::uint32_t* end(std::size_t i) const { return neighbors_.data() + offsets_[i + 1]; }
  // Position of i's first pair in the list: a pair's index, for data kept per listed pair.
  std::size_t first(std::size_t i) const { return offsets_[i]; }
  std::size_t pair_count() const { return neighbors_.size(); }
  std::size_t builds() const { return builds_; }
  double radius() const { return cutoff_ + skin_; }
  // The positions the list was built from (n × dim, in the order of that build).
  const double* positions_at_build() const { return x_at_build_.data(); }
  const Domain& domain() const { return domain_; }
  std::size_t allocated_bytes() const;

 private:
  void setup_grid(const double* x, std::size_t n);
  int cell_coord(int a, double xa) const;
  std::int64_t cell_of(const double* xi) const;
  template <class Visit>
  void for_each_candidate(std::size_t i, const double* x, Visit&& visit) const;

  Domain domain_;
  double cutoff_, skin_;
  bool half_;
  std::array<int, 3> ncell_{1, 1, 1};
  std::array<double, 3> origin_{0, 0, 0};
  std::array<double, 3> cell_size_{1, 1, 1};
  std::vector<std::uint32_t> cell_start_;  // CSR of particles by cell, during a build
  std::vector<std::uint32_t> cell_items_;
  std::vector<std::uint32_t> offsets_;
  std::vector<std::uint32_t> neighbors_;
  std::vector<std::vector<std::uint32_t>> local_;  // per-thread lists during a build, released after it
  std::vector<double> x_at_build_;
  std::size_t builds_ = 0;
};

}  // namespace cf
