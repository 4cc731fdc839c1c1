#include "geometry/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cf {
namespace {

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

class Box final : public Shape {
 public:
  Box(int d, Vec3 lo, Vec3 hi) : lo_(lo), hi_(hi) {
    dim = d;
    for (int a = 0; a < d; ++a)
      if (!(hi[a] > lo[a])) throw std::invalid_argument("box: max must exceed min on every axis");
  }
  double signed_distance(const Vec3& p) const override {
    double outside2 = 0, inside = -std::numeric_limits<double>::infinity();
    for (int a = 0; a < dim; ++a) {
      double c = 0.5 * (lo_[a] + hi_[a]), h = 0.5 * (hi_[a] - lo_[a]);
      double q = std::abs(p[a] - c) - h;
      outside2 += q > 0 ? q * q : 0;
      inside = std::max(inside, q);
    }
    return outside2 > 0 ? std::sqrt(outside2) : inside;
  }
  void bounds(Vec3& lo, Vec3& hi) const override { lo = lo_, hi = hi_; }

 private:
  Vec3 lo_, hi_;
};

class Plane final : public Shape {
 public:
  Plane(int d, Vec3 point, Vec3 normal, double extent) : point_(point), extent_(extent) {
    dim = d;
    double n = norm(normal);
    if (!(n > 0)) throw std::invalid_argument("plane: the normal must not be zero");
    for (auto& c : normal) c /= n;
    normal_ = normal;
  }
  double signed_distance(const Vec3& p) const override { return dot(sub(p, point_), normal_); }
  bool half_space(Vec3& point, Vec3& normal) const override {
    point = point_, normal = normal_;
    return true;
  }
  void bounds(Vec3& lo, Vec3& hi) const override {
    for (int a = 0; a < 3; ++a) lo[a] = point_[a] - extent_, hi[a] = point_[a] + extent_;
    for (int a = 0; a < 3; ++a) {
      // An axis-aligned plane bounds the half-space exactly along its normal.
      if (std::abs(normal_[a]) == 1.0) (normal_[a] > 0 ? hi[a] : lo[a]) = point_[a];
    }
  }

 private:
  Vec3 point_, normal_;
  double extent_;
};

// A solid of revolution about an axis (3D) or its axial section (2D): the signed distance of the
// trapezoid {0 ≤ h ≤ height, |ρ| ≤ r(h)} in the (ρ, h) half-plane.
class Frustum final : public Shape {
 public:
  Frustum(int d, Vec3 base, Vec3 axis, double height, double rb, double rt, bool open)
      : base_(base), height_(height), rb_(rb), rt_(rt), open_(open) {
    dim = d;
    double n = norm(axis);
    if (!(n > 0) || !(height > 0) || rb < 0 || rt < 0 || (rb == 0 && rt == 0))
      throw std::invalid_argument("cylinder/cone: need a non-zero axis, height > 0 and radii >= 0, not both 0");
    for (auto& c : axis) c /= n;
    axis_ = axis;
  }
  double signed_distance(const Vec3& p) const override {
    Vec3 d = sub(p, base_);
    double h = dot(d, axis_);
    Vec3 radial{d[0] - h * axis_[0], d[1] - h * axis_[1], d[2] - h * axis_[2]};
    double rho = norm(radial);
    // Trapezoid corners in (ρ, h): (0,0) (rb,0) (rt,H) (0,H); distance to its boundary.
    const double pts[4][2] = {{0, 0}, {rb_, 0}, {rt_, height_}, {0, height_}};
    double best = std::numeric_limits<double>::infinity();
    bool inside = h >= 0 && h <= height_ && rho <= rb_ + (rt_ - rb_) * h / height_;
    // The axis edge (3→0) is not a surface; an open frustum has only the lateral edge (1→2).
    for (int e = open_ ? 2 : 1; e < (open_ ? 3 : 4); ++e) {
      const double* a = pts[e - 1];
      const double* b = pts[e];
      double ex = b[0] - a[0], ey = b[1] - a[1];
      double t = std::clamp(((rho - a[0]) * ex + (h - a[1]) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
      double dx = rho - (a[0] + t * ex), dy = h - (a[1] + t * ey);
      best = std::min(best, std::sqrt(dx * dx + dy * dy));
    }
    return inside && !open_ ? -best : best;
  }
  void bounds(Vec3& lo, Vec3& hi) const override {
    double r = std::max(rb_, rt_);
    for (int a = 0; a < 3; ++a) {
      double e0 = base_[a], e1 = base_[a] + height_ * axis_[a];
      double spread = r * std::sqrt(std::max(0.0, 1 - axis_[a] * axis_[a]));
      lo[a] = std::min(e0, e1) - spread;
      hi[a] = std::max(e0, e1) + spread;
    }
  }

 private:
  Vec3 base_, axis_;
  double height_, rb_, rt_;
  bool open_;
};

class Polygon final : public Shape {
 public:
  explicit Polygon(std::vector<std::array<double, 2>> v) : v_(std::move(v)) {
    dim = 2;
    if (v_.size() < 3) throw std::invalid_argument("polygon: needs at least 3 vertices");
  }
  double signed_distance(const Vec3& p) const override {
    double best = std::numeric_limits<double>::infinity();
    bool inside = false;
    for (size_t i = 0, j = v_.size() - 1; i < v_.size(); j = i++) {
      const auto& a = v_[j];
      const auto& b = v_[i];
      double ex = b[0] - a[0], ey = b[1] - a[1];
      double t = std::clamp(((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
      double dx = p[0] - (a[0] + t * ex), dy = p[1] - (a[1] + t * ey);
      best = std::min(best, std::sqrt(dx * dx + dy * dy));
      if ((a[1] > p[1]) != (b[1] > p[1]) && p[0] < a[0] + (p[1] - a[1]) * ex / ey) inside = !inside;
    }
    return inside ? -best : best;
  }
  void bounds(Vec3& lo, Vec3& hi) const override {
    lo = {v_[0][0], v_[0][1], 0}, hi = lo;
    for (const auto& q : v_)
      for (int a = 0; a < 2; ++a) lo[a] = std::min(lo[a], q[a]), hi[a] = std::max(hi[a], q[a]);
  }

 private:
  std::vector<std::array<double, 2>> v_;
};

}  // namespace

void Shape::closest_point(const Vec3& p, Vec3& on_surface, Vec3& normal) const {
  const double d = signed_distance(p);
  Vec3 lo, hi;
  bounds(lo, hi);
  double scale = 0;
  for (int a = 0; a < dim; ++a) scale = std::max(scale, hi[a] - lo[a]);
  const double eps = 1e-7 * std::max(scale, 1e-3);
  normal = {0, 0, 0};
  for (int a = 0; a < dim; ++a) {
    Vec3 q1 = p, q0 = p;
    q1[a] += eps, q0[a] -= eps;
    normal[a] = (signed_distance(q1) - signed_distance(q0)) / (2 * eps);
  }
  double n = norm(normal);
  if (n > 0)
    for (auto& c : normal) c /= n;
  for (int a = 0; a < 3; ++a) on_surface[a] = p[a] - d * normal[a];
}

std::unique_ptr<Shape> make_box(int dim, Vec3 lo, Vec3 hi) { return std::make_unique<Box>(dim, lo, hi); }
std::unique_ptr<Shape> make_plane(int dim, Vec3 point, Vec3 normal, double extent) {
  return std::make_unique<Plane>(dim, point, normal, extent);
}
std::unique_ptr<Shape> make_frustum(int dim, Vec3 base, Vec3 axis, double height, double rb, double rt, bool open) {
  return std::make_unique<Frustum>(dim, base, axis, height, rb, rt, open);
}
std::unique_ptr<Shape> make_polygon(std::vector<std::array<double, 2>> vertices) {
  return std::make_unique<Polygon>(std::move(vertices));
}

}  // namespace cf
