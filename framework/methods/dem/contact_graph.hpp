// Which particles touch: the pairs the standing-time set-up clumps and bonds (clump_seeding.hpp,
// bond_placement.hpp). Evaluated once, before the flow, on the packed bed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "neighbors/domain.hpp"

namespace cf::dem {

struct ParticlePair {
  std::uint32_t i, j;  // i < j
  bool operator==(const ParticlePair&) const = default;
};

// Every pair i < j with |x_i − x_j| ≤ r_i + r_j + gap (shortest image along periodic axes of
// `domain`), sorted by (i, j). x holds domain.dim coordinates per particle; gap ≥ 0 (m) absorbs the
// small separations a settled packing leaves between neighbours that carry load.
std::vector<ParticlePair> touching_pairs(const Domain& domain, const double* x, const double* radius, std::size_t n,
                                         double gap);

// The pairs as an undirected adjacency list (CSR): the neighbours of i are
// neighbors[offsets[i] .. offsets[i+1]), ascending.
struct ContactGraph {
  std::vector<std::uint32_t> offsets;
  std::vector<std::uint32_t> neighbors;
  std::size_t size() const { return offsets.empty() ? 0 : offsets.size() - 1; }
};

ContactGraph make_contact_graph(const std::vector<ParticlePair>& pairs, std::size_t n);

}  // namespace cf::dem
