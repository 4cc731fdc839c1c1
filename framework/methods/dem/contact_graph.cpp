#include "methods/dem/contact_graph.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/errors.hpp"
#include "neighbors/neighbor_search.hpp"

namespace cf::dem {

std::vector<ParticlePair> touching_pairs(const Domain& domain, const double* x, const double* radius, std::size_t n,
                                         double gap) {
  if (!(gap >= 0)) throw InputError("contact gap must be >= 0 m");
  std::vector<ParticlePair> pairs;
  if (n < 2) return pairs;
  double r_max = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(radius[i] > 0)) throw InputError("particle " + std::to_string(i) + ": radius must be > 0 m");
    r_max = std::max(r_max, radius[i]);
  }
  // The search keeps pairs strictly inside its radius: widen it a little so that pairs exactly at
  // r_i + r_j + gap (a lattice packing) survive to the exact test below.
  const double reach = 2 * r_max + gap;
  NeighborSearch search(domain, reach * (1 + 1e-9), 0.0, NeighborSearch::Pairs::half);
  search.build(x, n);
  const int dim = domain.dim;
  for (std::size_t i = 0; i < n; ++i)
    for (const std::uint32_t* p = search.begin(i); p != search.end(i); ++p) {
      const std::uint32_t j = *p;
      double d[3] = {0, 0, 0};
      for (int a = 0; a < dim; ++a) d[a] = x[j * dim + a] - x[i * dim + a];
      domain.min_image(d);
      const double contact = radius[i] + radius[j] + gap;
      if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] <= contact * contact)
        pairs.push_back({static_cast<std::uint32_t>(i), j});
    }
  std::sort(pairs.begin(), pairs.end(), [](const ParticlePair& a, const ParticlePair& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
  return pairs;
}

ContactGraph make_contact_graph(const std::vector<ParticlePair>& pairs, std::size_t n) {
  ContactGraph g;
  g.offsets.assign(n + 1, 0);
  for (const auto& p : pairs) {
    if (p.i >= n || p.j >= n || p.i == p.j) throw std::invalid_argument("contact graph: pair out of range or self-pair");
    ++g.offsets[p.i + 1], ++g.offsets[p.j + 1];
  }
  for (std::size_t i = 0; i < n; ++i) g.offsets[i + 1] += g.offsets[i];
  g.neighbors.resize(g.offsets[n]);
  std::vector<std::uint32_t> fill(g.offsets.begin(), g.offsets.end() - 1);
  for (const auto& p : pairs) g.neighbors[fill[p.i]++] = p.j, g.neighbors[fill[p.j]++] = p.i;
  for (std::size_t i = 0; i < n; ++i) std::sort(g.neighbors.begin() + g.offsets[i], g.neighbors.begin() + g.offsets[i + 1]);
  return g;
}

}  // namespace cf::dem
