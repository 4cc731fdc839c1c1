// Particle placement on a square (cubic) lattice x = origin + (k + offset)·Δx.
#pragma once

#include <string>
#include <vector>

#include "geometry/shapes.hpp"

namespace cf {

struct Lattice {
  int dim = 2;
  double spacing = 0;
  Vec3 offset{0, 0, 0};  // in units of the spacing
};

// Lattice points inside `shape` (boundary included) and not strictly inside any of `minus`.
std::vector<Vec3> fill_region(const Lattice& lattice, const Shape& shape, const std::vector<const Shape*>& minus);

// Wall layers around an axis-aligned inner box: the lattice points on or outside the faces named
// in `sides` ("x-", "x+", "y-", ...), less than `layers` spacings beyond them. Open faces (not named) leave the
// interior open. `normals` receives the unit normal into the box for each point.
std::vector<Vec3> fill_walls(const Lattice& lattice, const Vec3& lo, const Vec3& hi, const std::vector<std::string>& sides,
                             int layers, std::vector<Vec3>* normals);

// A piecewise-constant velocity program for moving walls: segment k holds velocity[k] until
// time until[k]; after the last segment the wall is at rest.
struct VelocityProgram {
  std::vector<double> until;
  std::vector<Vec3> velocity;
  Vec3 at(double t) const;
  // Displacement from t = 0 to t (exact integral of the program).
  Vec3 displacement(double t) const;
  bool empty() const { return until.empty(); }
};

}  // namespace cf
