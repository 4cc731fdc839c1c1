// Clumps of the standing-time model (dissertation 4.3.1): N_h particles turned into rigid clumps of a fixed
// size, each a randomly drawn seed particle and its nearest touching neighbours.
//
// Growth: breadth-first over the contact graph, ring by ring (the seed's touching neighbours,
// then theirs, ...), each ring taken in order of distance from the seed (ties: lower index),
// until the clump has `size` members. Only free particles join; clumps never share a particle.
//
// Rules, stated because the dissertation does not say:
// * Count: the number of clumps is N_h / size rounded to the nearest integer (halves up), so the
//   clumped particle count is within size/2 of N_h and has no systematic bias. The remainder is
//   left free.
// * A seed whose free connected neighbourhood has fewer than `size` particles grows no clump:
//   every particle of that neighbourhood is left free and never tried as a seed again (its
//   neighbourhood only shrinks as clumps form), and another seed is drawn. When no seed is left,
//   the result holds fewer clumps than requested; the caller reports the shortfall.
// * Randomness: std::mt19937_64 (its sequence is fixed by the C++ standard) with our own unbiased
//   index mapping, because the std distributions differ between standard libraries. The same
//   inputs and seed give the same clumps everywhere.
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "methods/dem/contact_graph.hpp"

namespace cf::dem {

// Uniform in [0, m), m > 0: rejection of the 2^64 mod m lowest outputs, then modulo (unbiased).
std::uint64_t uniform_index(std::mt19937_64& rng, std::uint64_t m);

struct ClumpSeeding {
  std::size_t size = 0;                 // particles per clump
  std::size_t requested = 0;            // clumps asked for: round(N_h / size)
  std::vector<std::uint32_t> members;   // clump k: members[k*size .. (k+1)*size), seed first
  std::vector<std::int32_t> clump_of;   // per particle: its clump, or −1 if free

  std::size_t clumps() const { return size ? members.size() / size : 0; }
};

// x: graph.size() particles, domain.dim coordinates each; distances to the seed are shortest
// images along the domain's periodic axes. clumped_particles: N_h, 0 ≤ N_h ≤ n (may be fractional, as (4-23) gives it).
// size ≥ 2 (a clump of one particle is no clump). Throws cf::InputError on bad arguments.
ClumpSeeding seed_clumps(const ContactGraph& graph, const Domain& domain, const double* x, double clumped_particles,
                         std::size_t size, std::uint64_t seed);

}  // namespace cf::dem
