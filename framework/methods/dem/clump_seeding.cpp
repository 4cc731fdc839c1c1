#include "methods/dem/clump_seeding.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/errors.hpp"

namespace cf::dem {

std::uint64_t uniform_index(std::mt19937_64& rng, std::uint64_t m) {
  // 2^64 mod m, computed in 64 bits: outputs below it would make the low residues more likely.
  const std::uint64_t threshold = (0 - m) % m;
  for (;;) {
    const std::uint64_t u = rng();
    if (u >= threshold) return u % m;
  }
}

ClumpSeeding seed_clumps(const ContactGraph& graph, const Domain& domain, const double* x, double clumped_particles,
                         std::size_t size, std::uint64_t seed) {
  const std::size_t n = graph.size();
  if (size < 2) throw InputError("clump size must be at least 2 particles (got " + std::to_string(size) + ")");
  if (!(clumped_particles >= 0) || clumped_particles > static_cast<double>(n))
    throw InputError("number of clumped particles N_h = " + std::to_string(clumped_particles) + " must lie in [0, " +
                     std::to_string(n) + "]");

  ClumpSeeding out;
  out.size = size;
  out.requested = static_cast<std::size_t>(std::floor(clumped_particles / static_cast<double>(size) + 0.5));
  out.clump_of.assign(n, -1);
  if (out.requested == 0) return out;

  // Particles that may still seed a clump, drawn from uniformly; spent ones are removed lazily.
  std::vector<std::uint32_t> pool(n);
  for (std::size_t i = 0; i < n; ++i) pool[i] = static_cast<std::uint32_t>(i);
  std::vector<std::uint8_t> dead(n, 0);  // free, but in a neighbourhood too small for a clump
  std::vector<std::uint8_t> seen(n, 0);  // visited by the current growth
  std::mt19937_64 rng(seed);
  std::vector<std::uint32_t> clump, ring, next, visited;
  auto dist2 = [&](std::uint32_t a, std::uint32_t b) {
    double d[3] = {0, 0, 0};
    for (int k = 0; k < domain.dim; ++k) d[k] = x[a * domain.dim + k] - x[b * domain.dim + k];
    domain.min_image(d);
    return d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  };

  while (out.clumps() < out.requested && !pool.empty()) {
    const std::size_t pick = uniform_index(rng, pool.size());
    const std::uint32_t s = pool[pick];
    pool[pick] = pool.back();
    pool.pop_back();
    if (out.clump_of[s] >= 0 || dead[s]) continue;

    clump.assign(1, s);
    ring.assign(1, s);
    visited.assign(1, s);
    seen[s] = 1;
    while (clump.size() < size && !ring.empty()) {
      next.clear();
      for (std::uint32_t i : ring)
        for (std::uint32_t k = graph.offsets[i]; k < graph.offsets[i + 1]; ++k) {
          const std::uint32_t j = graph.neighbors[k];
          if (seen[j] || out.clump_of[j] >= 0) continue;
          seen[j] = 1;
          visited.push_back(j);
          next.push_back(j);
        }
      std::sort(next.begin(), next.end(), [&](std::uint32_t a, std::uint32_t b) {
        const double da = dist2(s, a), db = dist2(s, b);
        return da != db ? da < db : a < b;
      });
      for (std::uint32_t j : next) {
        if (clump.size() == size) break;
        clump.push_back(j);
      }
      ring.swap(next);
    }
    for (std::uint32_t v : visited) seen[v] = 0;

    if (clump.size() < size) {
      // The growth exhausted the free neighbourhood of s: none of it can ever hold a clump.
      for (std::uint32_t v : visited) dead[v] = 1;
      continue;
    }
    const auto id = static_cast<std::int32_t>(out.clumps());
    for (std::uint32_t m : clump) out.clump_of[m] = id;
    out.members.insert(out.members.end(), clump.begin(), clump.end());
  }
  return out;
}

}  // namespace cf::dem
