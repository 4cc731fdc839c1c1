// Standing-time set-up on a packed bed: touching pairs, clump seeding (a random seed and its
// nearest touching neighbours, grown breadth-first), and which pairs get a parallel bond.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "methods/dem/bond_placement.hpp"
#include "methods/dem/clump_seeding.hpp"
#include "methods/dem/contact_graph.hpp"

namespace {

using namespace cf::dem;

// About 1 mm, a power of two so that lattice coordinates and the 2r contact distance are exact.
constexpr double kR = 1.0 / 1024;

struct Bed {
  cf::Domain domain;
  std::vector<double> x, r;
  std::size_t n() const { return r.size(); }
};

// A simple cubic lattice of touching spheres (spacing 2r): interior particles have 6 touching
// neighbours, the next ones at 2√2 r and 4r.
Bed cubic(int nx, int ny, int nz) {
  Bed b;
  b.domain.dim = 3;
  b.domain.hi = {nx * 2 * kR, ny * 2 * kR, nz * 2 * kR};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        b.x.insert(b.x.end(), {(2 * i + 1) * kR, (2 * j + 1) * kR, (2 * k + 1) * kR});
        b.r.push_back(kR);
      }
  return b;
}

double dist(const Bed& b, std::uint32_t i, std::uint32_t j) {
  double d2 = 0;
  for (int a = 0; a < 3; ++a) d2 += (b.x[3 * i + a] - b.x[3 * j + a]) * (b.x[3 * i + a] - b.x[3 * j + a]);
  return std::sqrt(d2);
}

std::vector<ParticlePair> brute_force_pairs(const Bed& b, double gap) {
  std::vector<ParticlePair> p;
  for (std::uint32_t i = 0; i < b.n(); ++i)
    for (std::uint32_t j = i + 1; j < b.n(); ++j)
      if (dist(b, i, j) <= b.r[i] + b.r[j] + gap) p.push_back({i, j});
  return p;
}

bool adjacent(const ContactGraph& g, std::uint32_t i, std::uint32_t j) {
  return std::binary_search(g.neighbors.begin() + g.offsets[i], g.neighbors.begin() + g.offsets[i + 1], j);
}

// Members of a clump are connected through touching pairs among themselves.
bool connected(const ContactGraph& g, const std::vector<std::uint32_t>& members) {
  std::vector<std::uint32_t> reached{members[0]};
  for (std::size_t k = 0; k < reached.size(); ++k)
    for (std::uint32_t m : members)
      if (std::find(reached.begin(), reached.end(), m) == reached.end() && adjacent(g, reached[k], m))
        reached.push_back(m);
  return reached.size() == members.size();
}

std::vector<std::uint32_t> clump(const ClumpSeeding& s, std::size_t k) {
  return {s.members.begin() + k * s.size, s.members.begin() + (k + 1) * s.size};
}

}  // namespace

TEST(TouchingPairs, LatticeContactsAtExactlyTwoRadiiAndTheGapTolerance) {
  const Bed b = cubic(3, 3, 3);
  // Face neighbours only: 3 axes x 2 links x 9 lines = 54; the 2√2 r diagonals are out.
  EXPECT_EQ(touching_pairs(b.domain, b.x.data(), b.r.data(), b.n(), 0.0).size(), 54u);
  // A gap just short of the face diagonal's (2√2 − 2) r leaves the diagonals out; just above it
  // takes in all 72 (3 plane orientations x 3 layers x 4 squares x 2), and not the 2√3 r ones.
  const double diagonal_gap = (2 * std::sqrt(2.0) - 2) * kR;
  EXPECT_EQ(touching_pairs(b.domain, b.x.data(), b.r.data(), b.n(), 0.999 * diagonal_gap).size(), 54u);
  const auto with_diagonals = touching_pairs(b.domain, b.x.data(), b.r.data(), b.n(), 1.001 * diagonal_gap);
  EXPECT_EQ(with_diagonals.size(), 54u + 72u);
  EXPECT_EQ(with_diagonals, brute_force_pairs(b, 1.001 * diagonal_gap));
}

TEST(TouchingPairs, MatchesBruteForceOnARandomPolydisperseBed) {
  Bed b;
  b.domain.dim = 3;
  b.domain.hi = {0.02, 0.02, 0.02};
  std::mt19937_64 rng(7);
  auto unit = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  for (int i = 0; i < 600; ++i) {
    for (int a = 0; a < 3; ++a) b.x.push_back(0.02 * unit());
    b.r.push_back(1e-3 + 1e-3 * unit());  // r uniform in 1–2 mm, as the mortar's particles
  }
  for (double gap : {0.0, 1e-4, 1e-3}) {
    const auto pairs = touching_pairs(b.domain, b.x.data(), b.r.data(), b.n(), gap);
    EXPECT_EQ(pairs, brute_force_pairs(b, gap)) << "gap " << gap;
    EXPECT_GT(pairs.size(), 100u);  // a dense bed, so the comparison means something
  }
}

TEST(TouchingPairs, FindsContactsAcrossAPeriodicBoundary) {
  Bed b;
  b.domain.dim = 2;
  b.domain.hi = {0.1, 0.1, 0};
  b.domain.periodic = {true, false, false};
  b.x = {0.0005, 0.05, 0.0995, 0.05, 0.05, 0.05};  // 0 and 1 are 1 mm apart through x = 0
  b.r = {kR, kR, kR};
  const auto pairs = touching_pairs(b.domain, b.x.data(), b.r.data(), b.n(), 0.0);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0], (ParticlePair{0, 1}));
}

TEST(TouchingPairs, RejectsANegativeGapAndANonPositiveRadius) {
  Bed b = cubic(2, 1, 1);
  EXPECT_THROW(touching_pairs(b.domain, b.x.data(), b.r.data(), b.n(), -1e-6), cf::InputError);
  b.r[1] = 0;
  EXPECT_THROW(touching_pairs(b.domain, b.x.data(), b.r.data(), b.n(), 0.0), cf::InputError);
}

TEST(UniformIndex, StaysInRangeAndIsUniform) {
  std::mt19937_64 rng(42);
  // Near 2^64 / 2 the rejection zone is almost half of the outputs: the mapping must still land in range.
  const std::uint64_t big = (std::uint64_t{1} << 63) + 1;
  for (int k = 0; k < 1000; ++k) EXPECT_LT(uniform_index(rng, big), big);
  EXPECT_EQ(uniform_index(rng, 1), 0u);
  // 60000 draws over 3 values: each count within 5 standard deviations (sqrt(60000·2/9) ≈ 115).
  int count[3] = {0, 0, 0};
  for (int k = 0; k < 60000; ++k) ++count[uniform_index(rng, 3)];
  for (int c : count) EXPECT_NEAR(c, 20000, 5 * 115);
}

TEST(ClumpSeeding, ClumpsHaveTheSizeAreDisjointAndConnected) {
  const Bed b = cubic(10, 10, 10);
  const auto pairs = touching_pairs(b.domain, b.x.data(), b.r.data(), b.n(), 0.0);
  const ContactGraph g = make_contact_graph(pairs, b.n());
  const double nh = 0.1448 * b.n();  // series 1 at 46 min: 144.8 particles -> 14 clumps
  const ClumpSeeding s = seed_clumps(g, b.domain, b.x.data(), nh, 10, 2018);
  EXPECT_EQ(s.requested, 14u);
  ASSERT_EQ(s.clumps(), 14u);
  ASSERT_EQ(s.members.size(), 140u);
  std::set<std::uint32_t> all(s.members.begin(), s.members.end());
  EXPECT_EQ(all.size(), s.members.size());  // no particle in two clumps
  std::size_t clumped = 0;
  for (std::size_t i = 0; i < b.n(); ++i) clumped += s.clump_of[i] >= 0;
  EXPECT_EQ(clumped, 140u);
  for (std::size_t k = 0; k < s.clumps(); ++k) {
    const auto m = clump(s, k);
    EXPECT_TRUE(connected(g, m)) << "clump " << k;
    for (std::uint32_t p : m) EXPECT_EQ(s.clump_of[p], static_cast<std::int32_t>(k));
  }
}

TEST(ClumpSeeding, AClumpIsItsSeedAndNearestTouchingNeighboursRingByRing) {
  // One clump on a lattice: the seed's touching neighbours (3 to 6 < 9) all join first; the rest
  // come from the next ring, the nearest first (2√2 r before 4r).
  const Bed b = cubic(6, 6, 6);
  const ContactGraph g = make_contact_graph(touching_pairs(b.domain, b.x.data(), b.r.data(), b.n(), 0.0), b.n());
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const ClumpSeeding s = seed_clumps(g, b.domain, b.x.data(), 10, 10, seed);
    ASSERT_EQ(s.clumps(), 1u);
    const auto m = clump(s, 0);
    const std::uint32_t root = m[0];
    const std::size_t degree = g.offsets[root + 1] - g.offsets[root];
    for (std::size_t k = 1; k <= degree; ++k) EXPECT_TRUE(adjacent(g, root, m[k])) << k;
    // Ring two: free particles touching ring one, not in ring one or the seed.
    std::vector<std::uint32_t> ring2;
    for (std::size_t k = 1; k <= degree; ++k)
      for (std::uint32_t q = g.offsets[m[k]]; q < g.offsets[m[k] + 1]; ++q) {
        const std::uint32_t c = g.neighbors[q];
        if (c != root && !adjacent(g, root, c) && std::find(ring2.begin(), ring2.end(), c) == ring2.end())
          ring2.push_back(c);
      }
    double farthest_taken = 0;
    for (std::size_t k = degree + 1; k < m.size(); ++k) {
      EXPECT_NE(std::find(ring2.begin(), ring2.end(), m[k]), ring2.end()) << "member " << k << " not in ring 2";
      EXPECT_GE(dist(b, root, m[k]), farthest_taken - 1e-15);  // taken in order of distance
      farthest_taken = std::max(farthest_taken, dist(b, root, m[k]));
    }
    for (std::uint32_t c : ring2) {
      if (std::find(m.begin(), m.end(), c) == m.end()) {
        EXPECT_GE(dist(b, root, c), farthest_taken - 1e-15);
      }
    }
  }
}

TEST(ClumpSeeding, SameSeedSameClumpsOtherSeedOtherClumps) {
  const Bed b = cubic(8, 8, 8);
  const ContactGraph g = make_contact_graph(touching_pairs(b.domain, b.x.data(), b.r.data(), b.n(), 0.0), b.n());
  const ClumpSeeding a = seed_clumps(g, b.domain, b.x.data(), 100, 10, 99);
  const ClumpSeeding again = seed_clumps(g, b.domain, b.x.data(), 100, 10, 99);
  const ClumpSeeding other = seed_clumps(g, b.domain, b.x.data(), 100, 10, 100);
  EXPECT_EQ(a.members, again.members);
  EXPECT_EQ(a.clump_of, again.clump_of);
  EXPECT_NE(a.members, other.members);
  // Pinned on every platform: mt19937_64's sequence is fixed by the standard and the mapping is
  // ours. (A change to the growth rule or the mapping changes these, on purpose.)
  const ClumpSeeding small = seed_clumps(g, b.domain, b.x.data(), 30, 10, 1);
  ASSERT_EQ(small.clumps(), 3u);
  EXPECT_EQ(std::vector<std::uint32_t>({small.members[0], small.members[10], small.members[20]}),
            std::vector<std::uint32_t>({360u, 163u, 240u}));
}

TEST(ClumpSeeding, RemainderIsRoundedToTheNearestWholeClump) {
  const Bed b = cubic(6, 6, 6);
  const ContactGraph g = make_contact_graph(touching_pairs(b.domain, b.x.data(), b.r.data(), b.n(), 0.0), b.n());
  struct Case {
    double nh;
    std::size_t clumps;
  };
  for (const Case c : {Case{0, 0}, Case{4.9, 0}, Case{5, 1}, Case{14.9, 1}, Case{24, 2}, Case{25, 3}, Case{30, 3}}) {
    const ClumpSeeding s = seed_clumps(g, b.domain, b.x.data(), c.nh, 10, 3);
    EXPECT_EQ(s.requested, c.clumps) << "N_h = " << c.nh;
    EXPECT_EQ(s.clumps(), c.clumps) << "N_h = " << c.nh;
    EXPECT_LE(std::abs(static_cast<double>(s.members.size()) - c.nh), 5.0) << "within size/2 of N_h";
  }
}

TEST(ClumpSeeding, ASeedWithTooSmallANeighbourhoodGrowsNoClumpAndIsNotRetried) {
  // A chain of 16 touching particles along x, and an island of 4 far away: only the chain can
  // hold a clump of 10, and only one, whichever particle is drawn first.
  Bed b;
  b.domain.dim = 3;
  b.domain.hi = {0.1, 0.1, 0.1};
  for (int i = 0; i < 16; ++i) b.x.insert(b.x.end(), {(2 * i + 1) * kR, kR, kR});
  for (int i = 0; i < 4; ++i) b.x.insert(b.x.end(), {(2 * i + 1) * kR, 0.05, 0.05});
  b.r.assign(20, kR);
  const ContactGraph g = make_contact_graph(touching_pairs(b.domain, b.x.data(), b.r.data(), b.n(), 0.0), b.n());
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const ClumpSeeding one = seed_clumps(g, b.domain, b.x.data(), 10, 10, seed);
    ASSERT_EQ(one.clumps(), 1u);
    for (std::uint32_t m : one.members) EXPECT_LT(m, 16u) << "island particle clumped";
    // Two asked for, one possible: the shortfall shows as clumps() < requested; the island and
    // the chain's leftover pieces stay free.
    const ClumpSeeding two = seed_clumps(g, b.domain, b.x.data(), 20, 10, seed);
    EXPECT_EQ(two.requested, 2u);
    EXPECT_EQ(two.clumps(), 1u);
    for (std::uint32_t i = 16; i < 20; ++i) EXPECT_EQ(two.clump_of[i], -1);
  }
}

TEST(ClumpSeeding, RejectsAClumpOfOneAndAnImpossibleCount) {
  const Bed b = cubic(3, 3, 3);
  const ContactGraph g = make_contact_graph(touching_pairs(b.domain, b.x.data(), b.r.data(), b.n(), 0.0), b.n());
  EXPECT_THROW(seed_clumps(g, b.domain, b.x.data(), 10, 1, 0), cf::InputError);
  EXPECT_THROW(seed_clumps(g, b.domain, b.x.data(), 10, 0, 0), cf::InputError);
  EXPECT_THROW(seed_clumps(g, b.domain, b.x.data(), -1, 10, 0), cf::InputError);
  EXPECT_THROW(seed_clumps(g, b.domain, b.x.data(), 28, 10, 0), cf::InputError);  // N_h > N = 27
}

TEST(BondPlacement, EveryTouchingPairOfFreeParticlesAndNoOther) {
  const Bed b = cubic(6, 6, 6);
  const auto touching = touching_pairs(b.domain, b.x.data(), b.r.data(), b.n(), 0.0);
  const ContactGraph g = make_contact_graph(touching, b.n());
  const ClumpSeeding s = seed_clumps(g, b.domain, b.x.data(), 50, 10, 11);
  ASSERT_EQ(s.clumps(), 5u);
  const auto bonds = place_bonds(touching, s.clump_of);
  std::size_t expected = 0, mixed = 0, inside = 0;
  for (const auto& p : touching) {
    const bool free_i = s.clump_of[p.i] < 0, free_j = s.clump_of[p.j] < 0;
    expected += free_i && free_j;
    mixed += free_i != free_j;
    inside += !free_i && !free_j;
  }
  EXPECT_EQ(bonds.size(), expected);
  EXPECT_GT(mixed, 0u);  // the case excluded below is present
  EXPECT_GT(inside, 0u);
  for (const auto& p : bonds) {
    EXPECT_EQ(s.clump_of[p.i], -1);
    EXPECT_EQ(s.clump_of[p.j], -1);
  }
}

TEST(BondPlacement, TheGapBondsNeighboursThatDoNotQuiteTouch) {
  // Three free particles on a line: 0–1 touch, 1–2 are 0.05 mm apart, 0–2 far.
  Bed b;
  b.domain.dim = 3;
  b.x = {kR, kR, kR, 3 * kR, kR, kR, 5.05 * kR, kR, kR};
  b.r = {kR, kR, kR};
  const std::vector<std::int32_t> free_particles(3, -1);
  EXPECT_EQ(place_bonds(touching_pairs(b.domain, b.x.data(), b.r.data(), 3, 0.0), free_particles),
            (std::vector<ParticlePair>{{0, 1}}));
  EXPECT_EQ(place_bonds(touching_pairs(b.domain, b.x.data(), b.r.data(), 3, 0.1 * kR), free_particles),
            (std::vector<ParticlePair>{{0, 1}, {1, 2}}));
  // A clumped particle bonds with no one.
  EXPECT_EQ(place_bonds(touching_pairs(b.domain, b.x.data(), b.r.data(), 3, 0.1 * kR), {-1, 0, -1}),
            (std::vector<ParticlePair>{}));
}

// bond_placement: flocculated. Flocs grow over free particles only, so none holds a clumped
// particle; their count is N_f / size rounded; a bond needs two flocculated particles.
TEST(BondPlacement, FlocsAvoidTheClumpsAndOnlyTheirPairsBond) {
  const Bed b = cubic(6, 6, 6);
  const auto touching = touching_pairs(b.domain, b.x.data(), b.r.data(), b.n(), 0.0);
  const ClumpSeeding clumps = seed_clumps(make_contact_graph(touching, b.n()), b.domain, b.x.data(), 50, 10, 11);
  ASSERT_EQ(clumps.clumps(), 5u);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const ClumpSeeding flocs = seed_flocs(touching, clumps.clump_of, b.domain, b.x.data(), 34, 10, seed);
    EXPECT_EQ(flocs.requested, 3u);  // 3.4 rounded
    ASSERT_EQ(flocs.clumps(), 3u);
    std::vector<std::uint8_t> flocculated(b.n(), 0);
    for (std::uint32_t i : flocs.members) {
      EXPECT_EQ(clumps.clump_of[i], -1) << "particle " << i << " is clumped and flocculated";
      flocculated[i] = 1;
    }
    const auto bonds = place_bonds(touching, clumps.clump_of, flocculated);
    std::size_t expected = 0;
    for (const auto& p : touching) expected += flocculated[p.i] && flocculated[p.j];
    EXPECT_EQ(bonds.size(), expected);
    for (const auto& p : bonds) EXPECT_TRUE(flocculated[p.i] && flocculated[p.j]);
    // Each floc is connected, so it carries at least size - 1 bonds.
    EXPECT_GE(bonds.size(), 3u * 9u);
    EXPECT_LT(bonds.size(), place_bonds(touching, clumps.clump_of).size());
  }
  EXPECT_THROW(place_bonds(touching, clumps.clump_of, std::vector<std::uint8_t>(3, 1)), std::invalid_argument);
}
