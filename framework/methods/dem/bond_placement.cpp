#include "methods/dem/bond_placement.hpp"

#include <stdexcept>

namespace cf::dem {

std::vector<ParticlePair> place_bonds(const std::vector<ParticlePair>& candidates, const std::vector<std::int32_t>& clump_of,
                                      const std::vector<std::uint8_t>& flocculated) {
  if (!flocculated.empty() && flocculated.size() != clump_of.size())
    throw std::invalid_argument("place_bonds: the flocculated mask and clump_of differ in size");
  std::vector<ParticlePair> bonds;
  for (const auto& p : candidates) {
    if (p.i >= clump_of.size() || p.j >= clump_of.size()) throw std::invalid_argument("place_bonds: pair out of range");
    if (clump_of[p.i] >= 0 || clump_of[p.j] >= 0) continue;
    if (!flocculated.empty() && !(flocculated[p.i] && flocculated[p.j])) continue;
    bonds.push_back(p);
  }
  return bonds;
}

ClumpSeeding seed_flocs(const std::vector<ParticlePair>& touching, const std::vector<std::int32_t>& clump_of,
                        const Domain& domain, const double* x, double flocculated_particles, std::size_t size,
                        std::uint64_t seed) {
  // The free particles' touching pairs are what free_pairs would bond.
  return seed_clumps(make_contact_graph(place_bonds(touching, clump_of), clump_of.size()), domain, x, flocculated_particles,
                     size, seed);
}

}  // namespace cf::dem
