// Which pairs carry a parallel bond at the start of the flow. The source does not say; SPEC §4's
// default: every pair of non-clumped particles in contact or within a small, configurable gap.
// A clumped particle meets the others through the linear contact only (dissertation Fig. 4.2 a),
// and pairs inside one clump are not computed at all.
#pragma once

#include <cstdint>
#include <vector>

#include "methods/dem/contact_graph.hpp"

namespace cf::dem {

// candidates: touching_pairs(..., gap) with the bond gap; clump_of: per particle, its clump or −1
// (ClumpSeeding::clump_of). Returns the candidates whose two particles are both free, in order.
std::vector<ParticlePair> place_bonds(const std::vector<ParticlePair>& candidates,
                                      const std::vector<std::int32_t>& clump_of);

}  // namespace cf::dem
