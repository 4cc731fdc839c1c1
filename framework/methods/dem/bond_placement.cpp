#include "methods/dem/bond_placement.hpp"

#include <stdexcept>

namespace cf::dem {

std::vector<ParticlePair> place_bonds(const std::vector<ParticlePair>& candidates,
                                      const std::vector<std::int32_t>& clump_of) {
  std::vector<ParticlePair> bonds;
  for (const auto& p : candidates) {
    if (p.i >= clump_of.size() || p.j >= clump_of.size()) throw std::invalid_argument("place_bonds: pair out of range");
    if (clump_of[p.i] < 0 && clump_of[p.j] < 0) bonds.push_back(p);
  }
  return bonds;
}

}  // namespace cf::dem
