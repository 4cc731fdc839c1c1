// Discrete element method (dissertation ch. 4; Cundall and Strack 1979): spheres in 3D, discs in 2D (unit thickness), translation and
// rotation by velocity Verlet, contacts from the shared neighbour search, walls from the shared
// geometry, contact forces from the scene's contact plugins called on batches of one pair type.
//
// Contact state lives beside the lists that find the contacts (contact_store.hpp): an entry per
// listed pair, per particle and wall it may touch, and per bonded pair that has left the list,
// carried across rebuilds by the particles' persistent ids and saved with the checkpoints.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "methods/method.hpp"
#include "scene/run_model.hpp"

namespace cf {

std::unique_ptr<Method> make_dem(const RunModel& model);

// A rigid clump of spheres: mass, centre, and the inertia tensor about the centre,
// I = Σ [⅖ m_i r_i² 1 + m_i (|d_i|² 1 − d_i d_iᵀ)], d_i = x_i − X, diagonalised: principal moments
// (ascending) and the principal axes (right-handed, axes[k] the k-th unit axis). dim 2: discs in
// the xy plane, which turn about z alone: I_z = Σ [½ m_i r_i² + m_i |d_i|²], principal {0, 0, I_z},
// the axes those of the lab frame.
struct RigidBody {
  double mass = 0;
  Vec3 centre{0, 0, 0};
  Vec3 principal{0, 0, 0};
  std::array<Vec3, 3> axes{};
  std::array<std::array<double, 3>, 3> tensor{};
};
RigidBody rigid_body(const std::vector<Vec3>& x, const std::vector<double>& mass, const std::vector<double>& radius, int dim = 3);

}  // namespace cf
