// Which pairs carry a parallel bond at the start of the flow. The default (`bond_placement:
// free_pairs`): every pair of non-clumped particles in contact or within a small, configurable gap.
// The dissertation's Fig. 4.2 (b) bonds only two *flocculated* particles (`bond_placement:
// flocculated`): N_f of (4-26) particles, taken as flocs of touching free particles, and a bond
// between every touching pair of them. A clumped particle meets the others through the linear
// contact only (Fig. 4.2 a), and pairs inside one clump are not computed at all — except with
// `bond_placement: across_clumps`, where the method's bond pass also bonds a clumped particle to
// the particles outside its clump (place_bonds below is the rule of the other two placements).
#pragma once

#include <cstdint>
#include <vector>

#include "methods/dem/clump_seeding.hpp"
#include "methods/dem/contact_graph.hpp"

namespace cf::dem {

// candidates: touching_pairs(..., gap) with the bond gap; clump_of: per particle, its clump or −1
// (ClumpSeeding::clump_of); flocculated: empty (free_pairs), or per particle whether it is
// flocculated. Returns the candidates whose two particles are both free (and both flocculated
// when the mask is given), in order.
std::vector<ParticlePair> place_bonds(const std::vector<ParticlePair>& candidates, const std::vector<std::int32_t>& clump_of,
                                      const std::vector<std::uint8_t>& flocculated = {});

// The flocculated particles: about N_f of them as flocs of `size` touching free particles, grown by
// seed_clumps' rules on the contact graph of the free particles alone (so no floc holds a clumped
// particle; the count is N_f/size rounded, the remainder left dispersed). touching: the pairs
// within the clump gap; clump_of as above. The floc seeds are drawn from `seed`, which the caller
// keeps apart from the clumps' seed. The result's clump_of is each particle's floc, or −1.
ClumpSeeding seed_flocs(const std::vector<ParticlePair>& touching, const std::vector<std::int32_t>& clump_of,
                        const Domain& domain, const double* x, double flocculated_particles, std::size_t size,
                        std::uint64_t seed);

}  // namespace cf::dem
