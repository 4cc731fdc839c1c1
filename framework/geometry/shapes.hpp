// Solids and walls: each shape is a signed distance function (negative inside). Filling a region
// keeps lattice points with distance ≤ 0; a DEM wall is the shape's surface, reached through
// closest_point(). 2D shapes live in the x–y plane (a cylinder is then a rectangle, a cone
// frustum a trapezoid, seen in its axial section).
#pragma once

#include <array>
#include <memory>
#include <vector>

namespace cf {

using Vec3 = std::array<double, 3>;

class Shape {
 public:
  virtual ~Shape() = default;
  virtual double signed_distance(const Vec3& p) const = 0;
  // Axis-aligned bounds of the solid.
  virtual void bounds(Vec3& lo, Vec3& hi) const = 0;
  // Nearest point on the surface and the outward unit normal there (by central differences of the
  // signed distance, which is exact enough for walls and keeps every shape's code to one function).
  void closest_point(const Vec3& p, Vec3& on_surface, Vec3& normal) const;
  // A half-space gives its point and unit outward normal (true): the distance and normal are then
  // one dot product, without the differences closest_point() takes.
  virtual bool half_space(Vec3& /*point*/, Vec3& /*normal*/) const { return false; }
  int dim = 3;
};

std::unique_ptr<Shape> make_box(int dim, Vec3 lo, Vec3 hi);
// Half-space {x : (x − point)·normal ≤ 0}; bounds are clipped to ±extent.
std::unique_ptr<Shape> make_plane(int dim, Vec3 point, Vec3 normal, double extent);
// Axis from `base` along `axis` (normalised), length `height`; radius r_base at the base and
// r_top at the top (equal for a cylinder). `open`: the lateral surface alone, without the end
// caps (an open tube, a funnel): its distance is unsigned (≥ 0, a shell with no inside), so a wall
// of it holds particles on either side and a region can not be filled with it.
std::unique_ptr<Shape> make_frustum(int dim, Vec3 base, Vec3 axis, double height, double r_base, double r_top,
                                    bool open = false);
// Simple polygon in the x–y plane (either orientation).
std::unique_ptr<Shape> make_polygon(std::vector<std::array<double, 2>> vertices);

}  // namespace cf
