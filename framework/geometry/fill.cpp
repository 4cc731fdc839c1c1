#include "geometry/fill.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cf {
namespace {

// Calls visit(point) for every lattice point in [lo, hi] (per axis, closed up to a tolerance).
template <class Visit>
void for_lattice(const Lattice& L, const Vec3& lo, const Vec3& hi, Visit&& visit) {
  const double tol = 1e-9 * L.spacing;
  long k0[3] = {0, 0, 0}, k1[3] = {0, 0, 0};
  for (int a = 0; a < L.dim; ++a) {
    k0[a] = static_cast<long>(std::ceil((lo[a] - tol) / L.spacing - L.offset[a]));
    k1[a] = static_cast<long>(std::floor((hi[a] + tol) / L.spacing - L.offset[a]));
  }
  const double count = double(k1[0] - k0[0] + 1) * double(k1[1] - k0[1] + 1) * double(k1[2] - k0[2] + 1);
  if (count > 2e8) throw std::invalid_argument("region would hold more than 2e8 lattice points: check the spacing");
  for (long kz = k0[2]; kz <= k1[2]; ++kz)
    for (long ky = k0[1]; ky <= k1[1]; ++ky)
      for (long kx = k0[0]; kx <= k1[0]; ++kx) {
        Vec3 p{(kx + L.offset[0]) * L.spacing, (ky + L.offset[1]) * L.spacing, 0};
        if (L.dim == 3) p[2] = (kz + L.offset[2]) * L.spacing;
        visit(p);
      }
}

}  // namespace

std::vector<Vec3> fill_region(const Lattice& L, const Shape& shape, const std::vector<const Shape*>& minus) {
  if (!(L.spacing > 0)) throw std::invalid_argument("lattice spacing must be > 0");
  const double tol = 1e-9 * L.spacing;
  Vec3 lo, hi;
  shape.bounds(lo, hi);
  std::vector<Vec3> out;
  for_lattice(L, lo, hi, [&](const Vec3& p) {
    if (shape.signed_distance(p) > tol) return;
    for (const Shape* m : minus)
      if (m->signed_distance(p) < -tol) return;
    out.push_back(p);
  });
  return out;
}

std::vector<Vec3> fill_walls(const Lattice& L, const Vec3& lo, const Vec3& hi, const std::vector<std::string>& sides,
                             int layers, std::vector<Vec3>* normals) {
  if (layers < 1) throw std::invalid_argument("walls: layers must be >= 1");
  const double tol = 1e-9 * L.spacing;
  // Layers span (face − layers·Δx, face]: three lattice rows whether the lattice is aligned with
  // the face or offset from it.
  const double depth = layers * L.spacing - 2 * tol;
  bool closed[3][2] = {{false, false}, {false, false}, {false, false}};
  for (const auto& s : sides) {
    if (s.size() != 2 || s[0] < 'x' || s[0] > 'z' || (s[1] != '-' && s[1] != '+') || s[0] - 'x' >= L.dim)
      throw std::invalid_argument("walls: side '" + s + "' is not one of x-, x+, y-, y+" + (L.dim == 3 ? ", z-, z+" : ""));
    closed[s[0] - 'x'][s[1] == '+'] = true;
  }
  Vec3 outer_lo = lo, outer_hi = hi;
  for (int a = 0; a < L.dim; ++a) {
    if (closed[a][0]) outer_lo[a] -= depth;
    if (closed[a][1]) outer_hi[a] += depth;
  }
  std::vector<Vec3> out;
  for_lattice(L, outer_lo, outer_hi, [&](const Vec3& p) {
    Vec3 n{0, 0, 0};
    bool wall = false;
    for (int a = 0; a < L.dim; ++a) {
      // On a closed face or beyond it, the point is wall; an open face belongs to the interior.
      if (closed[a][0] && p[a] <= lo[a] + tol) wall = true, n[a] += 1;
      if (closed[a][1] && p[a] >= hi[a] - tol) wall = true, n[a] -= 1;
    }
    if (!wall) return;
    double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (auto& c : n) c /= len;
    out.push_back(p);
    if (normals) normals->push_back(n);
  });
  return out;
}

Vec3 VelocityProgram::at(double t) const {
  for (size_t k = 0; k < until.size(); ++k)
    if (t < until[k]) return velocity[k];
  return {0, 0, 0};
}

Vec3 VelocityProgram::displacement(double t) const {
  Vec3 d{0, 0, 0};
  double start = 0;
  for (size_t k = 0; k < until.size() && start < t; ++k) {
    double span = std::min(t, until[k]) - start;
    for (int a = 0; a < 3; ++a) d[a] += span * velocity[k][a];
    start = until[k];
  }
  return d;
}

}  // namespace cf
