// Geometry: signed distances, closest points, lattice fills, wall layers, velocity programs.
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "geometry/fill.hpp"
#include "geometry/shapes.hpp"

namespace {

using cf::Vec3;

constexpr double kTol = 1e-12;

double dist(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

struct Probe {
  Vec3 p;
  double sd;
};

void expect_distances(const cf::Shape& s, const std::vector<Probe>& probes, double tol = kTol) {
  for (const auto& q : probes) {
    SCOPED_TRACE("at (" + std::to_string(q.p[0]) + ", " + std::to_string(q.p[1]) + ", " + std::to_string(q.p[2]) + ")");
    EXPECT_NEAR(s.signed_distance(q.p), q.sd, tol);
  }
}

// closest_point: expected surface point and outward normal.
void expect_closest(const cf::Shape& s, const Vec3& p, const Vec3& on, const Vec3& normal, double tol = 1e-6) {
  SCOPED_TRACE("closest point of (" + std::to_string(p[0]) + ", " + std::to_string(p[1]) + ", " + std::to_string(p[2]) + ")");
  Vec3 got_on, got_n;
  s.closest_point(p, got_on, got_n);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(got_on[a], on[a], tol) << "surface point axis " << a;
    EXPECT_NEAR(got_n[a], normal[a], tol) << "normal axis " << a;
  }
  EXPECT_NEAR(s.signed_distance(got_on), 0, tol);  // lands on the surface
  EXPECT_NEAR(dist(got_on, p), std::abs(s.signed_distance(p)), tol);
}

// ---------------------------------------------------------------- shapes

TEST(GeometryBox, SignedDistance2D) {
  auto b = cf::make_box(2, {0, 0, 0}, {1, 2, 0});
  expect_distances(*b, {
                           {{0.5, 1, 0}, -0.5},    // centre: nearest faces x = 0, 1
                           {{0.5, 0.2, 0}, -0.2},  // near the bottom
                           {{0.9, 1.95, 0}, -0.05},
                           {{1.3, 1, 0}, 0.3},     // outside a face
                           {{-0.25, 1.5, 0}, 0.25},
                           {{1.3, 2.4, 0}, 0.5},   // outside a corner (3-4-5)
                           {{-0.3, -0.4, 0}, 0.5},
                           {{1, 1, 0}, 0},         // on a face
                           {{0.5, 0, 0}, 0},
                           {{1, 2, 0}, 0},         // on a corner
                           {{0, 0, 0}, 0},
                       });
  // z is ignored in 2D.
  EXPECT_NEAR(b->signed_distance({0.5, 1, 7}), -0.5, kTol);
}

TEST(GeometryBox, SignedDistance3D) {
  auto b = cf::make_box(3, {0, 0, 0}, {1, 2, 3});
  expect_distances(*b, {
                           {{0.5, 1, 1.5}, -0.5},
                           {{0.5, 1.9, 1.5}, -0.1},
                           {{0.5, 1, 2.8}, -0.2},
                           {{0.5, 1, 3.4}, 0.4},
                           {{1.3, 2.4, 1}, 0.5},      // outside an edge
                           {{-1, -2, -2}, 3},         // outside a corner: sqrt(1 + 4 + 4)
                           {{1, 2, 3}, 0},            // on a corner
                           {{0.5, 2, 1}, 0},          // on a face
                       });
  Vec3 lo, hi;
  b->bounds(lo, hi);
  EXPECT_EQ(lo, (Vec3{0, 0, 0}));
  EXPECT_EQ(hi, (Vec3{1, 2, 3}));
  EXPECT_THROW(cf::make_box(3, {0, 0, 0}, {1, 0, 1}), std::invalid_argument);
}

TEST(GeometryBox, ClosestPoint) {
  auto b2 = cf::make_box(2, {0, 0, 0}, {1, 2, 0});
  expect_closest(*b2, {1.3, 1, 0}, {1, 1, 0}, {1, 0, 0});
  expect_closest(*b2, {1.3, 2.4, 0}, {1, 2, 0}, {0.6, 0.8, 0});  // corner: normal towards the point
  expect_closest(*b2, {0.5, 0.2, 0}, {0.5, 0, 0}, {0, -1, 0});   // inside: nearest face
  expect_closest(*b2, {0.5, 2, 0}, {0.5, 2, 0}, {0, 1, 0});      // on the surface
  expect_closest(*b2, {1, 2, 0}, {1, 2, 0}, {M_SQRT1_2, M_SQRT1_2, 0});  // on a corner: unit bisector
  auto b3 = cf::make_box(3, {0, 0, 0}, {1, 2, 3});
  expect_closest(*b3, {0.5, 1, 2.8}, {0.5, 1, 3}, {0, 0, 1});
  expect_closest(*b3, {-1, -2, -2}, {0, 0, 0}, {-1 / 3.0, -2 / 3.0, -2 / 3.0});
  expect_closest(*b3, {1.5, 1, -0.5}, {1, 1, 0}, {M_SQRT1_2, 0, -M_SQRT1_2});
}

TEST(GeometryPlane, SignedDistanceAndBounds) {
  // Unnormalised normal: the shape normalises it.
  auto p = cf::make_plane(3, {0, 0.5, 0}, {0, 2, 0}, 10);
  expect_distances(*p, {{{3, 1.5, -4}, 1}, {{3, -0.5, 2}, -1}, {{7, 0.5, 1}, 0}});
  Vec3 lo, hi;
  p->bounds(lo, hi);
  EXPECT_DOUBLE_EQ(hi[1], 0.5);  // the half-space lies below y = 0.5
  EXPECT_DOUBLE_EQ(lo[1], -9.5);
  EXPECT_DOUBLE_EQ(lo[0], -10);
  EXPECT_DOUBLE_EQ(hi[2], 10);
  auto down = cf::make_plane(3, {0, 0, 1}, {0, 0, -1}, 5);
  down->bounds(lo, hi);
  EXPECT_DOUBLE_EQ(lo[2], 1);  // solid above z = 1
  EXPECT_DOUBLE_EQ(hi[2], 6);

  auto tilted = cf::make_plane(2, {0, 0, 0}, {1, 1, 0}, 5);
  expect_distances(*tilted, {{{1, 1, 0}, M_SQRT2}, {{-1, 0, 0}, -M_SQRT1_2}, {{1, -1, 0}, 0}});
  expect_closest(*tilted, {1, 1, 0}, {0, 0, 0}, {M_SQRT1_2, M_SQRT1_2, 0});
  expect_closest(*p, {3, 1.5, 0.7}, {3, 0.5, 0.7}, {0, 1, 0});
  EXPECT_THROW(cf::make_plane(3, {0, 0, 0}, {0, 0, 0}, 1), std::invalid_argument);
}

TEST(GeometryFrustum, Cylinder3D) {
  auto c = cf::make_frustum(3, {0, 0, 0}, {0, 0, 2}, 1, 0.5, 0.5);
  expect_distances(*c, {
                           {{0, 0, 0.5}, -0.5},       // on the axis, mid height
                           {{0.3, 0, 0.5}, -0.2},     // nearest the side
                           {{0, -0.3, 0.5}, -0.2},
                           {{0, 0.3, 0.9}, -0.1},     // nearest the top
                           {{0.1, 0.1, 0.05}, -0.05}, // nearest the bottom
                           {{1, 0, 0.5}, 0.5},        // outside the side
                           {{0.6, 0.8, 0.5}, 0.5},
                           {{0.8, 0, 1.4}, 0.5},      // outside the rim (3-4-5)
                           {{0, 0, -0.25}, 0.25},     // below, on the axis
                           {{0.2, 0, 1.3}, 0.3},      // above the top face
                           {{0.5, 0, 0.5}, 0},        // on the side
                           {{0.3, 0.4, 1}, 0},        // on the rim
                           {{0.1, 0, 0}, 0},          // on the bottom
                       });
  Vec3 lo, hi;
  c->bounds(lo, hi);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(lo[a], a == 2 ? 0 : -0.5, kTol);
    EXPECT_NEAR(hi[a], a == 2 ? 1 : 0.5, kTol);
  }
  expect_closest(*c, {1, 0, 0.5}, {0.5, 0, 0.5}, {1, 0, 0});
  expect_closest(*c, {0.6, 0.8, 0.5}, {0.3, 0.4, 0.5}, {0.6, 0.8, 0});
  expect_closest(*c, {0, 0.3, 0.9}, {0, 0.3, 1}, {0, 0, 1});
  expect_closest(*c, {0.2, 0, -0.4}, {0.2, 0, 0}, {0, 0, -1});
}

TEST(GeometryFrustum, Cone3DObliqueAxis) {
  // Cone frustum rb = 0.6, rt = 0.2, height 0.8 on an oblique axis. In the (ρ, h) section the
  // side runs from (0.6, 0) to (0.2, 0.8); its outward normal is (2, 1)/√5.
  const Vec3 base{0.3, -0.2, 0.1};
  const double s3 = 1 / std::sqrt(3.0);
  const Vec3 ax{s3, s3, s3};
  const Vec3 e{M_SQRT1_2, -M_SQRT1_2, 0};  // a unit vector normal to the axis
  auto c = cf::make_frustum(3, base, {2, 2, 2}, 0.8, 0.6, 0.2);
  auto at = [&](double rho, double h) {
    return Vec3{base[0] + h * ax[0] + rho * e[0], base[1] + h * ax[1] + rho * e[1], base[2] + h * ax[2] + rho * e[2]};
  };
  const double n_rho = 2 / std::sqrt(5.0), n_h = 1 / std::sqrt(5.0);
  expect_distances(*c, {
                           {at(0.4, 0.4), 0},                              // on the side: r(0.4) = 0.4
                           {at(0.4 + 0.1 * n_rho, 0.4 + 0.1 * n_h), 0.1},  // outside along the normal
                           {at(0.4 - 0.05 * n_rho, 0.4 - 0.05 * n_h), -0.05},
                           {at(0, 0.4), -0.8 / std::sqrt(5.0)},            // axis: the side (0.8/√5) is nearer than top and bottom (0.4)
                           {at(0, 0.79), -0.01},
                           {at(0, 1.0), 0.2},                              // above the top
                           {at(0.1, -0.3), 0.3},                           // below the base
                           {at(1.0, 0), 0.4},                              // beside the base rim
                           {at(0.2, 0.8), 0},                              // top rim
                       },
                   1e-12);
  // 0.1 outside the side, along the normal.
  Vec3 p = at(0.4 + 0.1 * n_rho, 0.4 + 0.1 * n_h);
  Vec3 n{n_rho * e[0] + n_h * ax[0], n_rho * e[1] + n_h * ax[1], n_rho * e[2] + n_h * ax[2]};
  expect_closest(*c, p, at(0.4, 0.4), n);
  // A pointed cone (r_top = 0) and invalid parameters.
  auto apex = cf::make_frustum(3, {0, 0, 0}, {0, 0, 1}, 1, 1, 0);
  EXPECT_NEAR(apex->signed_distance({0, 0, 1.5}), 0.5, kTol);
  EXPECT_NEAR(apex->signed_distance({0, 0, 0.5}), -0.5 / M_SQRT2, kTol);
  // Pointed the other way (r_base = 0, as a funnel's outlet would be): the zero-length bottom edge
  // must not spoil the distance.
  auto funnel = cf::make_frustum(3, {0, 0, 0}, {0, 0, 1}, 1, 0, 1);
  EXPECT_NEAR(funnel->signed_distance({0, 0, -0.5}), 0.5, kTol);
  EXPECT_NEAR(funnel->signed_distance({0, 0, 0.5}), -0.5 / M_SQRT2, kTol);
  EXPECT_NEAR(funnel->signed_distance({0.6, 0, 0}), 0.6 / M_SQRT2, kTol);
  EXPECT_NEAR(funnel->signed_distance({0.5, 0.5, 1.2}), 0.2, kTol);
  EXPECT_THROW(cf::make_frustum(3, {0, 0, 0}, {0, 0, 0}, 1, 1, 1), std::invalid_argument);
  EXPECT_THROW(cf::make_frustum(3, {0, 0, 0}, {0, 0, 1}, 0, 1, 1), std::invalid_argument);
  EXPECT_THROW(cf::make_frustum(3, {0, 0, 0}, {0, 0, 1}, 1, 0, 0), std::invalid_argument);
  EXPECT_THROW(cf::make_frustum(3, {0, 0, 0}, {0, 0, 1}, 1, -1, 1), std::invalid_argument);
}

TEST(GeometryFrustum, AxialSection2D) {
  // In 2D a frustum is its axial section: a trapezoid symmetric about the axis.
  auto c = cf::make_frustum(2, {0, 0, 0}, {0, 1, 0}, 1, 0.5, 0.25);
  const double side = -0.075 / std::sqrt(1.0625);  // (ρ − 0.5 + 0.25 h)/√(1 + 0.25²) at ρ = 0.3, h = 0.5
  expect_distances(*c, {
                           {{0.3, 0.5, 0}, side},
                           {{-0.3, 0.5, 0}, side},  // mirror side
                           {{0, 0.5, 0}, -0.375 / std::sqrt(1.0625)},
                           {{0, 1.2, 0}, 0.2},
                           {{-0.6, -0.3, 0}, std::hypot(0.1, 0.3)},  // outside the base corner
                           {{0.375, 0.5, 0}, 0},
                           {{-0.25, 1, 0}, 0},
                       });
  // A 2D cylinder is a rectangle.
  auto rect = cf::make_frustum(2, {1, 0, 0}, {1, 0, 0}, 2, 0.5, 0.5);  // x in [1, 3], |y| <= 0.5
  expect_distances(*rect, {{{2, 0, 0}, -0.5}, {{2.9, 0.2, 0}, -0.1}, {{2, -0.7, 0}, 0.2}, {{3.3, 0.9, 0}, 0.5}});
  expect_closest(*rect, {2, -0.7, 0}, {2, -0.5, 0}, {0, -1, 0});
  expect_closest(*rect, {0.5, 0.1, 0}, {1, 0.1, 0}, {-1, 0, 0});
}

TEST(GeometryPolygon, LShape) {
  // L-shape: the unit square at the origin's corner plus two arms, with a notch at x > 1, y > 1.
  const std::vector<std::array<double, 2>> ccw = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  const std::vector<std::array<double, 2>> cw(ccw.rbegin(), ccw.rend());
  for (const auto* verts : {&ccw, &cw}) {
    SCOPED_TRACE(verts == &ccw ? "counter-clockwise" : "clockwise");
    auto poly = cf::make_polygon(*verts);
    expect_distances(*poly, {
                                {{0.5, 0.5, 0}, -0.5},
                                {{1.5, 0.5, 0}, -0.5},
                                {{0.9, 1.5, 0}, -0.1},
                                {{0.5, 1.0, 0}, -0.5},  // at the height of two vertices
                                {{1.5, 1.5, 0}, 0.5},   // in the notch
                                {{1.2, 1.1, 0}, 0.1},
                                {{1.1, 1.1, 0}, 0.1},
                                {{-0.5, 1.0, 0}, 0.5},
                                {{2.5, 1.0, 0}, 0.5},
                                {{3, 3, 0}, std::sqrt(5.0)},
                                {{-0.3, -0.4, 0}, 0.5},
                                {{2, 0, 0}, 0},         // vertex
                                {{1, 0, 0}, 0},         // edge
                                {{1, 1, 0}, 0},         // reflex vertex
                                {{1.5, 1, 0}, 0},
                            });
    expect_closest(*poly, {1.2, 1.1, 0}, {1.2, 1, 0}, {0, 1, 0});
    expect_closest(*poly, {0.9, 1.5, 0}, {1, 1.5, 0}, {1, 0, 0});
    expect_closest(*poly, {3, -1, 0}, {2, 0, 0}, {M_SQRT1_2, -M_SQRT1_2, 0});
    Vec3 lo, hi;
    poly->bounds(lo, hi);
    EXPECT_EQ(lo, (Vec3{0, 0, 0}));
    EXPECT_EQ(hi, (Vec3{2, 2, 0}));
  }
  EXPECT_THROW(cf::make_polygon({{0, 0}, {1, 0}}), std::invalid_argument);
}

// ---------------------------------------------------------------- lattice fill

TEST(GeometryFill, BoxCounts) {
  auto box = cf::make_box(2, {0, 0, 0}, {1, 2, 0});
  cf::Lattice L{2, 0.1, {0, 0, 0}};
  auto pts = cf::fill_region(L, *box, {});
  EXPECT_EQ(pts.size(), 11u * 21u);  // closed boundary
  for (const auto& p : pts) {
    ASSERT_LE(box->signed_distance(p), 1e-12);
    ASSERT_EQ(p[2], 0.0);
    // On the lattice.
    ASSERT_NEAR(p[0] / 0.1, std::round(p[0] / 0.1), 1e-9);
    ASSERT_NEAR(p[1] / 0.1, std::round(p[1] / 0.1), 1e-9);
  }
  L.offset = {0.5, 0.5, 0};
  pts = cf::fill_region(L, *box, {});
  EXPECT_EQ(pts.size(), 10u * 20u);
  for (const auto& p : pts) ASSERT_NEAR(p[0] / 0.1 - 0.5, std::round(p[0] / 0.1 - 0.5), 1e-9);
  // Offset along one axis only.
  L.offset = {0.5, 0, 0};
  EXPECT_EQ(cf::fill_region(L, *box, {}).size(), 10u * 21u);

  auto box3 = cf::make_box(3, {0, 0, 0}, {1, 0.5, 0.3});
  cf::Lattice L3{3, 0.1, {0, 0, 0}};
  EXPECT_EQ(cf::fill_region(L3, *box3, {}).size(), 11u * 6u * 4u);
  L3.offset = {0.5, 0.5, 0.5};
  EXPECT_EQ(cf::fill_region(L3, *box3, {}).size(), 10u * 5u * 3u);

  L.spacing = 0;
  EXPECT_THROW(cf::fill_region(L, *box, {}), std::invalid_argument);
}

TEST(GeometryFill, MinusRemovesOnlyStrictlyInteriorPoints) {
  auto box = cf::make_box(2, {0, 0, 0}, {1, 2, 0});
  auto hole = cf::make_box(2, {0.2, 0.2, 0}, {0.6, 0.8, 0});
  cf::Lattice L{2, 0.1, {0, 0, 0}};
  auto pts = cf::fill_region(L, *box, {hole.get()});
  // The hole holds 5 x 7 lattice points, 3 x 5 of them strictly inside.
  EXPECT_EQ(pts.size(), 11u * 21u - 3u * 5u);
  std::size_t on_hole_boundary = 0;
  for (const auto& p : pts) {
    ASSERT_GE(hole->signed_distance(p), -1e-12);
    if (std::abs(hole->signed_distance(p)) < 1e-9) ++on_hole_boundary;
  }
  EXPECT_EQ(on_hole_boundary, 5u * 7u - 3u * 5u);
  // Two overlapping holes.
  auto hole2 = cf::make_box(2, {0.4, 0.4, 0}, {1.0, 1.0, 0});  // strictly inside: x 0.5..0.9, y 0.5..0.9
  auto pts2 = cf::fill_region(L, *box, {hole.get(), hole2.get()});
  // Union of the strict interiors: 15 + 25 − overlap (x 0.5, y 0.5..0.7: 3).
  EXPECT_EQ(pts2.size(), 11u * 21u - (15u + 25u - 3u));
}

TEST(GeometryFill, CylinderAndPolygonCounts) {
  // Lattice points of a cylinder r = 0.5, h = 1 at spacing 0.05: 21 layers of the disc i² + j² ≤ 100.
  auto cyl = cf::make_frustum(3, {0, 0, 0}, {0, 0, 1}, 1, 0.5, 0.5);
  std::size_t disc = 0;
  for (int i = -10; i <= 10; ++i)
    for (int j = -10; j <= 10; ++j) disc += i * i + j * j <= 100;
  cf::Lattice L3{3, 0.05, {0, 0, 0}};
  EXPECT_EQ(cf::fill_region(L3, *cyl, {}).size(), 21 * disc);

  // L-shaped polygon at spacing 0.1: the 21 x 21 square less the 10 x 10 points strictly in the notch.
  auto poly = cf::make_polygon({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});
  cf::Lattice L2{2, 0.1, {0, 0, 0}};
  EXPECT_EQ(cf::fill_region(L2, *poly, {}).size(), 21u * 21u - 10u * 10u);
}

// ---------------------------------------------------------------- walls

void check_wall_normals(const std::vector<Vec3>& pts, const std::vector<Vec3>& normals, const Vec3& lo, const Vec3& hi,
                        int dim) {
  ASSERT_EQ(pts.size(), normals.size());
  Vec3 centre{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), dim == 3 ? 0.5 * (lo[2] + hi[2]) : 0};
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const Vec3& n = normals[k];
    const Vec3& p = pts[k];
    ASSERT_NEAR(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1, 1e-12) << "normal not unit at " << k;
    double into = 0;
    for (int a = 0; a < 3; ++a) into += n[a] * (centre[a] - p[a]);
    ASSERT_GT(into, 0) << "normal points out of the box at " << k;
    // Each normal component points away from the face the point lies on or beyond.
    for (int a = 0; a < dim; ++a) {
      if (p[a] < lo[a]) {
        ASSERT_GT(n[a], 0);
      }
      if (p[a] > hi[a]) {
        ASSERT_LT(n[a], 0);
      }
      if (p[a] > lo[a] + 1e-9 && p[a] < hi[a] - 1e-9) {
        ASSERT_EQ(n[a], 0);
      }
    }
  }
}

TEST(GeometryWalls, OpenTopTank2D) {
  const Vec3 lo{0, 0, 0}, hi{1, 0.5, 0};
  const std::vector<std::string> sides = {"x-", "x+", "y-"};
  {
    SCOPED_TRACE("lattice aligned with the faces");
    cf::Lattice L{2, 0.1, {0, 0, 0}};
    std::vector<Vec3> normals;
    auto pts = cf::fill_walls(L, lo, hi, sides, 3, &normals);
    // Columns x = -0.2 .. 1.2 (15), rows y = -0.2 .. 0.5 (8); the open interior 0 < x < 1,
    // 0 < y ≤ 0.5 (9 x 5) is not wall. Bottom 3 x 15 + sides 2 x 3 x 5.
    EXPECT_EQ(pts.size(), 15u * 8u - 9u * 5u);
    EXPECT_EQ(pts.size(), 45u + 30u);
    check_wall_normals(pts, normals, lo, hi, 2);
    std::size_t corner = 0, left = 0, bottom = 0;
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const auto& p = pts[k];
      ASSERT_GT(p[0], -0.3 + 1e-9);
      ASSERT_LT(p[0], 1.3 - 1e-9);
      ASSERT_GT(p[1], -0.3 + 1e-9);
      ASSERT_LE(p[1], 0.5 + 1e-9);
      if (p[0] < 1e-9 && p[1] < 1e-9) {
        ++corner;
        EXPECT_NEAR(normals[k][0], M_SQRT1_2, 1e-12);
        EXPECT_NEAR(normals[k][1], M_SQRT1_2, 1e-12);
      } else if (p[0] < 1e-9) {
        ++left;
        EXPECT_EQ(normals[k], (Vec3{1, 0, 0}));
      } else if (p[1] < 1e-9 && p[0] < 1 - 1e-9) {
        ++bottom;
        EXPECT_EQ(normals[k], (Vec3{0, 1, 0}));
      }
    }
    EXPECT_EQ(corner, 9u);
    EXPECT_EQ(left, 15u);
    EXPECT_EQ(bottom, 27u);
  }
  {
    SCOPED_TRACE("lattice offset by half a spacing");
    cf::Lattice L{2, 0.1, {0.5, 0.5, 0}};
    std::vector<Vec3> normals;
    auto pts = cf::fill_walls(L, lo, hi, sides, 3, &normals);
    // Columns -0.25 .. 1.25 (16), rows -0.25 .. 0.45 (8); interior 10 x 5.
    EXPECT_EQ(pts.size(), 16u * 8u - 10u * 5u);
    check_wall_normals(pts, normals, lo, hi, 2);
  }
  // One layer on an aligned lattice is the row on the face itself; no normals vector asked for.
  cf::Lattice L{2, 0.1, {0, 0, 0}};
  EXPECT_EQ(cf::fill_walls(L, lo, hi, sides, 1, nullptr).size(), 11u + 2u * 5u);
}

TEST(GeometryWalls, OpenTopTank3D) {
  const Vec3 lo{0, 0, 0}, hi{0.4, 0.3, 0.5};
  cf::Lattice L{3, 0.1, {0.5, 0.5, 0.5}};
  std::vector<Vec3> normals;
  auto pts = cf::fill_walls(L, lo, hi, {"x-", "x+", "y-", "y+", "z-"}, 2, &normals);
  // x: 2 + 4 + 2, y: 2 + 3 + 2, z: 2 + 5 (open top); interior 4 x 3 x 5.
  EXPECT_EQ(pts.size(), 8u * 7u * 7u - 4u * 3u * 5u);
  check_wall_normals(pts, normals, lo, hi, 3);
  for (const auto& p : pts) ASSERT_LT(p[2], 0.5);
}

TEST(GeometryWalls, RejectsBadSides) {
  cf::Lattice L2{2, 0.1, {0, 0, 0}};
  EXPECT_THROW(cf::fill_walls(L2, {0, 0, 0}, {1, 1, 0}, {"z-"}, 2, nullptr), std::invalid_argument);
  EXPECT_THROW(cf::fill_walls(L2, {0, 0, 0}, {1, 1, 0}, {"w+"}, 2, nullptr), std::invalid_argument);
  EXPECT_THROW(cf::fill_walls(L2, {0, 0, 0}, {1, 1, 0}, {"x"}, 2, nullptr), std::invalid_argument);
  EXPECT_THROW(cf::fill_walls(L2, {0, 0, 0}, {1, 1, 0}, {"x-"}, 0, nullptr), std::invalid_argument);
}

// ---------------------------------------------------------------- velocity program

TEST(GeometryVelocityProgram, TwoSegments) {
  cf::VelocityProgram prog;
  EXPECT_TRUE(prog.empty());
  EXPECT_EQ(prog.at(1), (Vec3{0, 0, 0}));
  EXPECT_EQ(prog.displacement(1), (Vec3{0, 0, 0}));
  prog.until = {1, 3};
  prog.velocity = {{0, -0.1, 0}, {0.2, 0, 0.05}};
  EXPECT_FALSE(prog.empty());

  auto near = [](const Vec3& a, const Vec3& b) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], 1e-12) << "component " << k;
  };
  near(prog.at(0), {0, -0.1, 0});
  near(prog.at(0.5), {0, -0.1, 0});
  near(prog.at(1.0), {0.2, 0, 0.05});  // a segment ends at its `until`
  near(prog.at(2.9), {0.2, 0, 0.05});
  near(prog.at(3.0), {0, 0, 0});
  near(prog.at(10), {0, 0, 0});

  near(prog.displacement(0), {0, 0, 0});
  near(prog.displacement(0.5), {0, -0.05, 0});
  near(prog.displacement(1), {0, -0.1, 0});
  near(prog.displacement(2), {0.2, -0.1, 0.05});
  near(prog.displacement(3), {0.4, -0.1, 0.1});
  near(prog.displacement(10), {0.4, -0.1, 0.1});  // at rest after the program

  // displacement() is the integral of at(): midpoint sums agree.
  Vec3 sum{0, 0, 0};
  const double dt = 1e-3;
  for (int k = 0; k < 4000; ++k) {
    Vec3 v = prog.at((k + 0.5) * dt);
    for (int a = 0; a < 3; ++a) sum[a] += v[a] * dt;
    if ((k + 1) % 500 == 0) {
      Vec3 d = prog.displacement((k + 1) * dt);
      for (int a = 0; a < 3; ++a) ASSERT_NEAR(sum[a], d[a], 1e-9) << "t = " << (k + 1) * dt;
    }
  }
}

}  // namespace
