// Neighbour search (cell lists + Verlet lists) against brute force, 2D and 3D, periodic or not.
#include <algorithm>
#include <iterator>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "neighbors/domain.hpp"
#include "neighbors/neighbor_search.hpp"

namespace {

using cf::Domain;
using cf::NeighborSearch;
using Pair = std::pair<std::size_t, std::size_t>;

Domain make_domain(int dim, std::array<double, 3> lo, std::array<double, 3> hi, std::array<bool, 3> periodic) {
  Domain d;
  d.dim = dim;
  d.lo = lo;
  d.hi = hi;
  d.periodic = periodic;
  return d;
}

// Every unordered pair (i < j) closer than r, periodic images by the shortest one; pairs of two
// particles at or beyond `passive_from` left out.
std::set<Pair> brute_force(const Domain& dom, const std::vector<double>& x, double r, std::size_t passive_from) {
  const int dim = dom.dim;
  const std::size_t n = x.size() / dim;
  std::set<Pair> out;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (i >= passive_from && j >= passive_from) continue;
      double r2 = 0;
      for (int a = 0; a < dim; ++a) {
        double d = x[i * dim + a] - x[j * dim + a];
        if (dom.periodic[a]) {
          const double L = dom.hi[a] - dom.lo[a];
          d -= L * std::round(d / L);
        }
        r2 += d * d;
      }
      if (r2 < r * r) out.insert({i, j});
    }
  return out;
}

// Equal sets of pairs; on failure, names a few of the missing and the extra ones.
void expect_same_pairs(const std::set<Pair>& got, const std::set<Pair>& expected) {
  std::vector<Pair> missing, extra;
  std::set_difference(expected.begin(), expected.end(), got.begin(), got.end(), std::back_inserter(missing));
  std::set_difference(got.begin(), got.end(), expected.begin(), expected.end(), std::back_inserter(extra));
  auto few = [](const std::vector<Pair>& v) {
    std::string s;
    for (std::size_t k = 0; k < std::min<std::size_t>(v.size(), 8); ++k)
      s += " (" + std::to_string(v[k].first) + "," + std::to_string(v[k].second) + ")";
    return s;
  };
  EXPECT_TRUE(missing.empty()) << missing.size() << " of " << expected.size() << " pairs missing:" << few(missing);
  EXPECT_TRUE(extra.empty()) << extra.size() << " pairs beyond the radius:" << few(extra);
}

// Builds full and half lists and compares both with brute force.
void check_lists(const Domain& dom, const std::vector<double>& x, double cutoff, double skin,
                 std::size_t passive_from = SIZE_MAX) {
  const std::size_t n = x.size() / dom.dim;
  const std::set<Pair> expected = brute_force(dom, x, cutoff + skin, passive_from);
  ASSERT_FALSE(expected.empty()) << "test set has no pairs: it would not test anything";

  {  // Full list: every pair seen from both sides, once each, no self.
    SCOPED_TRACE("full list");
    NeighborSearch ns(dom, cutoff, skin, NeighborSearch::Pairs::full);
    EXPECT_DOUBLE_EQ(ns.radius(), cutoff + skin);
    ns.build(x.data(), n, passive_from);
    ASSERT_EQ(ns.size(), n);
    EXPECT_EQ(ns.builds(), 1u);
    std::set<Pair> got;
    std::size_t entries = 0;
    for (std::size_t i = 0; i < n; ++i) {
      std::set<std::size_t> seen;
      for (const std::uint32_t* p = ns.begin(i); p != ns.end(i); ++p) {
        ++entries;
        ASSERT_LT(*p, n);
        ASSERT_NE(*p, i) << "self pair";
        ASSERT_TRUE(seen.insert(*p).second) << "neighbour " << *p << " listed twice for " << i;
        ASSERT_FALSE(i >= passive_from && *p >= passive_from) << "passive pair " << i << "," << *p;
        got.insert({std::min<std::size_t>(i, *p), std::max<std::size_t>(i, *p)});
      }
    }
    EXPECT_EQ(entries, 2 * expected.size());
    EXPECT_EQ(ns.pair_count(), 2 * expected.size());
    expect_same_pairs(got, expected);
    // Symmetry: j in list(i) <=> i in list(j).
    for (const auto& [i, j] : expected) {
      ASSERT_NE(std::find(ns.begin(i), ns.end(i), j), ns.end(i));
      ASSERT_NE(std::find(ns.begin(j), ns.end(j), i), ns.end(j));
    }
  }
  {  // Half list: each unordered pair exactly once, stored with the lower index, j > i.
    SCOPED_TRACE("half list");
    NeighborSearch ns(dom, cutoff, skin, NeighborSearch::Pairs::half);
    ns.build(x.data(), n, passive_from);
    ASSERT_EQ(ns.size(), n);
    std::set<Pair> got;
    std::size_t entries = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (const std::uint32_t* p = ns.begin(i); p != ns.end(i); ++p) {
        ++entries;
        ASSERT_GT(*p, i) << "half list holds j <= i";
        ASSERT_LT(*p, n);
        ASSERT_FALSE(i >= passive_from && *p >= passive_from) << "passive pair " << i << "," << *p;
        ASSERT_TRUE(got.insert({i, *p}).second) << "pair " << i << "," << *p << " twice";
      }
    EXPECT_EQ(entries, expected.size());
    EXPECT_EQ(ns.pair_count(), expected.size());
    expect_same_pairs(got, expected);
  }
}

std::vector<double> uniform(int dim, std::size_t n, const Domain& box, std::mt19937& rng) {
  std::vector<double> x(n * dim);
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < dim; ++a) {
      std::uniform_real_distribution<double> u(box.lo[a], box.hi[a]);
      double v = u(rng);
      if (v >= box.hi[a]) v = box.lo[a];
      x[i * dim + a] = v;
    }
  return x;
}

// Adds particles hugging the low and high faces of each periodic axis (including exactly on lo).
void add_face_particles(std::vector<double>& x, const Domain& box, double r, std::size_t per_face, std::mt19937& rng) {
  const int dim = box.dim;
  for (int a = 0; a < dim; ++a) {
    if (!box.periodic[a]) continue;
    for (int side = 0; side < 2; ++side)
      for (std::size_t k = 0; k < per_face; ++k) {
        std::vector<double> p(dim);
        for (int b = 0; b < dim; ++b) p[b] = std::uniform_real_distribution<double>(box.lo[b], box.hi[b])(rng);
        double depth = std::uniform_real_distribution<double>(0, 0.3 * r)(rng);
        if (k == 0) depth = 0;
        p[a] = side == 0 ? box.lo[a] + depth : std::nextafter(box.hi[a] - depth, box.lo[a]);
        x.insert(x.end(), p.begin(), p.end());
      }
  }
}

std::vector<double> clustered(int dim, std::mt19937& rng) {
  std::vector<double> x;
  std::normal_distribution<double> g(0, 0.03);
  const double centres[3][3] = {{0.1, 0.2, -0.1}, {0.8, 0.4, 0.3}, {0.45, -0.3, 0.9}};
  for (const auto& c : centres)
    for (int k = 0; k < 150; ++k)
      for (int a = 0; a < dim; ++a) x.push_back(c[a] + g(rng));
  // Isolated points far away (the grid must not become huge), two of them a pair.
  const double far[4][3] = {{500, -300, 50}, {-800, 700, -90}, {1200, 1200, 1200}, {1200.01, 1200, 1200}};
  for (const auto& f : far)
    for (int a = 0; a < dim; ++a) x.push_back(f[a]);
  return x;
}

TEST(NeighborSearch, UniformMatchesBruteForce2D) {
  std::mt19937 rng(1);
  Domain d = make_domain(2, {0, 0, 0}, {1, 0.7, 0}, {false, false, false});
  auto x = uniform(2, 1500, d, rng);
  check_lists(d, x, 0.04, 0.008);
}

TEST(NeighborSearch, UniformMatchesBruteForce3D) {
  std::mt19937 rng(2);
  Domain d = make_domain(3, {-0.5, 0, 0.2}, {0.5, 0.6, 0.7}, {false, false, false});
  auto x = uniform(3, 1500, d, rng);
  check_lists(d, x, 0.07, 0.01);
}

TEST(NeighborSearch, ParticlesOutsideDomainBoundsNonPeriodic) {
  // Along non-periodic axes the grid follows the particles, not the domain.
  std::mt19937 rng(3);
  Domain d = make_domain(2, {0, 0, 0}, {1, 1, 0}, {false, false, false});
  Domain wide = make_domain(2, {-2, -1, 0}, {3, 2, 0}, {false, false, false});
  auto x = uniform(2, 1500, wide, rng);
  check_lists(d, x, 0.1, 0.02);
}

TEST(NeighborSearch, ClusteredMatchesBruteForce2D) {
  std::mt19937 rng(4);
  Domain d = make_domain(2, {0, 0, 0}, {1, 1, 0}, {false, false, false});
  auto x = clustered(2, rng);
  check_lists(d, x, 0.02, 0.004);
  // Points 2000 apart at a radius of 0.024 would ask for ~7e9 cells: the grid stays small.
  NeighborSearch ns(d, 0.02, 0.004);
  ns.build(x.data(), x.size() / 2);
  EXPECT_LT(ns.allocated_bytes(), std::size_t{1} << 20);
}

TEST(NeighborSearch, ClusteredMatchesBruteForce3D) {
  std::mt19937 rng(5);
  Domain d = make_domain(3, {0, 0, 0}, {1, 1, 1}, {false, false, false});
  check_lists(d, clustered(3, rng), 0.03, 0.005);
}

TEST(NeighborSearch, PeriodicOneAxis2D) {
  std::mt19937 rng(6);
  const double cutoff = 0.05, skin = 0.01;
  for (int axis = 0; axis < 2; ++axis) {
    SCOPED_TRACE("periodic axis " + std::to_string(axis));
    std::array<bool, 3> per{false, false, false};
    per[axis] = true;
    Domain d = make_domain(2, {-0.2, 0.1, 0}, {0.8, 0.9, 0}, per);
    auto x = uniform(2, 1200, d, rng);
    add_face_particles(x, d, cutoff + skin, 40, rng);
    check_lists(d, x, cutoff, skin);
  }
}

TEST(NeighborSearch, PeriodicAllAxes2D) {
  std::mt19937 rng(7);
  Domain d = make_domain(2, {0, 0, 0}, {1, 0.5, 0}, {true, true, false});
  auto x = uniform(2, 1200, d, rng);
  add_face_particles(x, d, 0.06, 40, rng);
  // A particle in each corner: all four are neighbours through the periodic faces.
  for (double px : {0.0, std::nextafter(1.0, 0.0)})
    for (double py : {0.0, std::nextafter(0.5, 0.0)}) x.insert(x.end(), {px, py});
  check_lists(d, x, 0.05, 0.01);
}

TEST(NeighborSearch, PeriodicOneAxis3D) {
  std::mt19937 rng(8);
  Domain d = make_domain(3, {0, 0, 0}, {0.6, 0.5, 0.4}, {false, false, true});
  auto x = uniform(3, 1500, d, rng);
  add_face_particles(x, d, 0.08, 50, rng);
  check_lists(d, x, 0.07, 0.01);
}

TEST(NeighborSearch, PeriodicAllAxes3D) {
  std::mt19937 rng(9);
  Domain d = make_domain(3, {-0.3, -0.3, -0.3}, {0.3, 0.4, 0.5}, {true, true, true});
  auto x = uniform(3, 1500, d, rng);
  add_face_particles(x, d, 0.08, 30, rng);
  check_lists(d, x, 0.07, 0.01);
}

TEST(NeighborSearch, PeriodicFewCellsPerAxis) {
  // Periodic lengths of 2 to 3 radii give 2 cells per axis: the -1 and +1 neighbour cells are the
  // same cell and must be visited once.
  std::mt19937 rng(10);
  const double cutoff = 0.1, skin = 0.02, r = cutoff + skin;
  Domain d = make_domain(3, {0, 0, 0}, {2.5 * r, 2.0 * r, 3.5 * r}, {true, true, true});
  auto x = uniform(3, 300, d, rng);
  add_face_particles(x, d, r, 10, rng);
  check_lists(d, x, cutoff, skin);
  Domain d2 = make_domain(2, {0, 0, 0}, {2.2 * r, 1.0, 0}, {true, false, false});
  auto x2 = uniform(2, 400, d2, rng);
  check_lists(d2, x2, cutoff, skin);
}

TEST(NeighborSearch, UnwrappedPositionsAlongPeriodicAxes) {
  // Distances use the shortest image, so positions need not be wrapped into the box: particles
  // just beyond a periodic face, or a whole period away, keep all their neighbours.
  std::mt19937 rng(16);
  const double cutoff = 0.1, skin = 0.02;
  for (int dim : {2, 3}) {
    SCOPED_TRACE("dim " + std::to_string(dim));
    Domain d = make_domain(dim, {0, 0, 0}, {1.2, 0.96, 0.6}, {true, true, dim == 3});
    auto x = uniform(dim, 1000, d, rng);
    add_face_particles(x, d, cutoff + skin, 20, rng);
    const std::size_t n = x.size() / dim;
    std::uniform_int_distribution<int> shift(-1, 1);
    for (std::size_t i = 0; i < n; i += 3)
      for (int a = 0; a < dim; ++a)
        if (d.periodic[a]) x[i * dim + a] += shift(rng) * d.length(a);
    // A few just beyond the high and low faces.
    for (std::size_t i = 1; i < n; i += 50) x[i * dim] = d.hi[0] + 0.03 * (i % 7) / 7.0;
    for (std::size_t i = 2; i < n; i += 50) x[i * dim] = d.lo[0] - 0.03 * (i % 7) / 7.0;
    check_lists(d, x, cutoff, skin);
  }
}

TEST(NeighborSearch, PassiveFrom) {
  std::mt19937 rng(11);
  Domain d2 = make_domain(2, {0, 0, 0}, {1, 1, 0}, {true, false, false});
  auto x2 = uniform(2, 1200, d2, rng);
  add_face_particles(x2, d2, 0.06, 20, rng);
  check_lists(d2, x2, 0.05, 0.01, 800);
  Domain d3 = make_domain(3, {0, 0, 0}, {1, 1, 1}, {false, false, false});
  auto x3 = uniform(3, 1200, d3, rng);
  check_lists(d3, x3, 0.1, 0.02, 600);
  // passive_from = 0: no pairs at all.
  NeighborSearch ns(d3, 0.1, 0.02, NeighborSearch::Pairs::full);
  ns.build(x3.data(), x3.size() / 3, 0);
  EXPECT_EQ(ns.pair_count(), 0u);
}

TEST(NeighborSearch, SkinPairsAreIncluded) {
  // Two particles at cutoff < distance < cutoff + skin are neighbours; beyond, not.
  Domain d = make_domain(2, {0, 0, 0}, {1, 1, 0}, {false, false, false});
  // cutoff 0.1, skin 0.01: particle 1 at 0.105 from 0; particle 2 at 0.115 from 0 and 0.156 from 1.
  std::vector<double> x = {0.5, 0.5, 0.5 + 0.105, 0.5, 0.5, 0.5 + 0.115};
  NeighborSearch ns(d, 0.1, 0.01, NeighborSearch::Pairs::half);
  ns.build(x.data(), 3);
  ASSERT_EQ(ns.end(0) - ns.begin(0), 1);
  EXPECT_EQ(*ns.begin(0), 1u);
  EXPECT_EQ(ns.pair_count(), 1u);
}

TEST(NeighborSearch, EmptyAndSingle) {
  Domain d = make_domain(3, {0, 0, 0}, {1, 1, 1}, {true, true, true});
  NeighborSearch ns(d, 0.1, 0.01);
  ns.build(nullptr, 0);
  EXPECT_EQ(ns.size(), 0u);
  EXPECT_EQ(ns.pair_count(), 0u);
  std::vector<double> x = {0.5, 0.5, 0.5};
  ns.build(x.data(), 1);
  EXPECT_EQ(ns.size(), 1u);
  EXPECT_EQ(ns.pair_count(), 0u);
  EXPECT_EQ(ns.builds(), 2u);
}

TEST(NeighborSearch, RejectsBadParameters) {
  Domain d = make_domain(2, {0, 0, 0}, {1, 1, 0}, {true, false, false});
  EXPECT_THROW(NeighborSearch(d, 0, 0.1), std::invalid_argument);
  EXPECT_THROW(NeighborSearch(d, 0.1, -0.01), std::invalid_argument);
  EXPECT_THROW(NeighborSearch(d, 0.45, 0.1), std::invalid_argument);  // 1 < 2 * 0.55
  EXPECT_NO_THROW(NeighborSearch(d, 0.4, 0.1));                       // 1 == 2 * 0.5
}

TEST(NeighborSearch, NeedsRebuildAfterMovesBeyondHalfSkin) {
  std::mt19937 rng(12);
  const double cutoff = 0.05, skin = 0.02;
  Domain d = make_domain(3, {0, 0, 0}, {1, 1, 1}, {false, false, false});
  auto x = uniform(3, 500, d, rng);
  const std::size_t n = 500;
  NeighborSearch ns(d, cutoff, skin);
  ns.build(x.data(), n);
  EXPECT_FALSE(ns.needs_rebuild(x.data(), n));

  // Everyone moves a little (< skin/2, in a random direction).
  auto moved = x;
  std::normal_distribution<double> g(0, 1);
  for (std::size_t i = 0; i < n; ++i) {
    double v[3] = {g(rng), g(rng), g(rng)};
    double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int a = 0; a < 3; ++a) moved[3 * i + a] += 0.45 * skin * v[a] / len;
  }
  EXPECT_FALSE(ns.needs_rebuild(moved.data(), n));

  // One particle moves more than skin/2.
  auto one = moved;
  one[3 * 137 + 1] = x[3 * 137 + 1] + 0.55 * skin;
  EXPECT_TRUE(ns.needs_rebuild(one.data(), n));
  // Diagonal move, each component < skin/2 but length > skin/2.
  auto diag = x;
  for (int a = 0; a < 3; ++a) diag[3 * 42 + a] += 0.35 * skin;
  EXPECT_TRUE(ns.needs_rebuild(diag.data(), n));
  // A different particle count always needs a rebuild.
  EXPECT_TRUE(ns.needs_rebuild(x.data(), n - 1));

  // After the rebuild the moved state is the reference.
  ns.build(one.data(), n);
  EXPECT_FALSE(ns.needs_rebuild(one.data(), n));
  EXPECT_EQ(ns.builds(), 2u);
}

TEST(NeighborSearch, NeedsRebuildAcrossPeriodicFace) {
  const double cutoff = 0.05, skin = 0.02;
  Domain d = make_domain(2, {0, 0, 0}, {1, 1, 0}, {true, false, false});
  std::mt19937 rng(13);
  auto x = uniform(2, 200, d, rng);
  const std::size_t n = 200;
  x[0] = 1 - 0.002, x[1] = 0.5;  // particle 0 near the high x face
  NeighborSearch ns(d, cutoff, skin);
  ns.build(x.data(), n);

  // Crosses the face by a small step and is wrapped to the low side: not a large move.
  auto small = x;
  small[0] = 0.004;  // moved by +0.006 < skin/2 = 0.01
  EXPECT_FALSE(ns.needs_rebuild(small.data(), n));

  // Moving by a full period is not a move.
  auto period = x;
  period[0] -= 1.0;
  period[2 * 7] += 1.0;
  EXPECT_FALSE(ns.needs_rebuild(period.data(), n));

  // Crosses the face by more than skin/2.
  auto big = x;
  big[0] = 0.012;  // moved by +0.014 > 0.01
  EXPECT_TRUE(ns.needs_rebuild(big.data(), n));

  // Along the non-periodic y axis a full "period" is a real move.
  auto ymove = x;
  ymove[1] += 1.0;
  EXPECT_TRUE(ns.needs_rebuild(ymove.data(), n));
}

TEST(NeighborSearch, SortedOrderGroupsFirstThenCells) {
  // Tight clusters at distinct cell positions: each cluster lies in one cell whatever the cell
  // numbering, so after sorting each (group, cluster) is contiguous and groups ascend.
  std::mt19937 rng(14);
  const double cutoff = 0.1, skin = 0.02, r = cutoff + skin;
  for (int dim : {2, 3}) {
    SCOPED_TRACE("dim " + std::to_string(dim));
    Domain d = make_domain(dim, {0, 0, 0}, {1, 1, 1}, {false, false, false});
    std::vector<double> x;
    std::vector<int> cluster;
    std::vector<std::int32_t> group;
    std::uniform_real_distribution<double> jitter(-0.1 * r, 0.1 * r);
    std::uniform_int_distribution<int> pick_cluster(0, 26), pick_group(0, 2);
    const std::size_t n = 600;
    for (std::size_t i = 0; i < n; ++i) {
      int c = i == 0 ? 0 : pick_cluster(rng);
      int cx = c % 3, cy = (c / 3) % 3, cz = c / 9;
      if (dim == 2) cz = 0, c = cx + 3 * cy;
      const int cc[3] = {cx, cy, cz};
      // Cluster centres 0.45 r inside cells of size r counted from the lowest particle (0).
      for (int a = 0; a < dim; ++a) x.push_back(i == 0 ? 0.0 : (cc[a] + 0.45) * r + jitter(rng));
      cluster.push_back(c);
      group.push_back(pick_group(rng));
    }
    NeighborSearch ns(d, cutoff, skin);
    auto order = ns.sorted_order(x.data(), n, group.data());
    ASSERT_EQ(order.size(), n);
    std::vector<std::size_t> check = order;
    std::sort(check.begin(), check.end());
    for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(check[k], k) << "not a permutation";
    for (std::size_t k = 1; k < n; ++k) ASSERT_LE(group[order[k - 1]], group[order[k]]) << "groups out of order at " << k;
    // Each (group, cluster) forms one contiguous run.
    std::set<std::pair<int, int>> finished;
    for (std::size_t k = 0; k < n; ++k) {
      std::pair<int, int> key{group[order[k]], cluster[order[k]]};
      if (k > 0) {
        std::pair<int, int> prev{group[order[k - 1]], cluster[order[k - 1]]};
        if (prev != key) {
          ASSERT_TRUE(finished.insert(prev).second);
          ASSERT_EQ(finished.count(key), 0u) << "run of group " << key.first << " cluster " << key.second << " split";
        }
      }
    }
    // Without groups: clusters contiguous.
    auto plain = ns.sorted_order(x.data(), n);
    std::set<int> done;
    for (std::size_t k = 1; k < n; ++k)
      if (cluster[plain[k - 1]] != cluster[plain[k]]) {
        ASSERT_TRUE(done.insert(cluster[plain[k - 1]]).second);
        ASSERT_EQ(done.count(cluster[plain[k]]), 0u);
      }
    EXPECT_EQ(done.size(), static_cast<std::size_t>(dim == 2 ? 8 : 26));
  }
}

TEST(NeighborSearch, SortedThenReorderedGivesSamePairs) {
  std::mt19937 rng(15);
  Domain d = make_domain(2, {0, 0, 0}, {1, 1, 0}, {true, true, false});
  const std::size_t n = 800;
  auto x = uniform(2, n, d, rng);
  NeighborSearch ns(d, 0.05, 0.01, NeighborSearch::Pairs::half);
  auto order = ns.sorted_order(x.data(), n);
  std::vector<double> y(x.size());
  for (std::size_t k = 0; k < n; ++k)
    for (int a = 0; a < 2; ++a) y[2 * k + a] = x[2 * order[k] + a];
  ns.build(y.data(), n);
  std::set<Pair> got;
  for (std::size_t i = 0; i < n; ++i)
    for (auto p = ns.begin(i); p != ns.end(i); ++p)
      got.insert({std::min(order[i], order[*p]), std::max(order[i], order[*p])});
  expect_same_pairs(got, brute_force(d, x, 0.06, SIZE_MAX));
}

}  // namespace
