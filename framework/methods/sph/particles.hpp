// What the SPH step's components share: the particle fields (pointers into the store, rebound
// after every reorder), the counts, and the wall groups.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "plugin/plugin_api.hpp"
#include "scene/run_model.hpp"

namespace cf {

// Particles are sorted by group: the fluid of material 0, of material 1, ..., then boundaries.
template <int D>
struct SphParticles {
  std::size_t n = 0, fluid = 0;
  int materials = 0;  // groups below it are fluid, the others boundaries
  double *x = nullptr, *v = nullptr, *rho = nullptr, *p = nullptr, *m = nullptr;
  double *xn = nullptr, *vn = nullptr, *rhon = nullptr;  // the step's start (predictor–corrector)
  double *acc = nullptr, *drho = nullptr, *p_rho2 = nullptr;
  double* x_build = nullptr;  // where the neighbour list was built
  double *gamma = nullptr, *mu = nullptr, *sigma_n = nullptr;  // viscous and σ_n fields, if declared
  double *normal = nullptr, *wall_dist = nullptr;            // boundary particles' wall geometry
  double* visc_acc = nullptr;  // implicit viscosity: the last solve's viscous acceleration
  std::uint8_t* yielded = nullptr;
  std::int32_t* group = nullptr;
  std::int64_t* id = nullptr;
};

struct BoundaryGroup {
  const BoundarySpec* spec = nullptr;
  BoundaryLaw* law = nullptr;
  bool no_slip = true;  // the wall's velocity is coupled into the viscous sums (RunModel::no_slip)
  bool per_particle = false;  // the law takes BoundaryParticleBatch (wall-adjacent fluid particles)
  double range = 0;
};

// Cap of the no-slip mirror factor 1 + d_B/d_A: within the kernel support of a lattice next to its
// wall it stays ≤ 4 for H/Δx ≤ 1.5 (the default is 1.3), so the mirror is exact there; the cap only
// bounds it for particles that come closer to the wall. (Morris et al. used 1.5, which makes the
// wall first-order accurate.)
constexpr double kNoSlipCap = 4;

// No-slip walls (Morris et al. 1997): the wall particle j takes the velocity mirrored across the
// wall face, v_B = v_w − (d_B/d_A)(v_A − v_w), so that the velocity is zero at the face itself
// rather than somewhere inside the wall layers; this returns the factor 1 + d_B/d_A on v_A − v_w,
// capped by kNoSlipCap (and 1 where the wall's geometry is unknown). d = x_i − x_j.
template <int D>
double no_slip_factor(const SphParticles<D>& p, std::size_t j, const double* d) {
  if (!p.normal) return 1;
  double along = 0, n2 = 0;
  for (int a = 0; a < D; ++a) along += d[a] * p.normal[j * D + a], n2 += p.normal[j * D + a] * p.normal[j * D + a];
  if (n2 == 0) return 1;
  const double d_fluid = along - p.wall_dist[j];
  return d_fluid > 0 ? std::min(kNoSlipCap, 1 + p.wall_dist[j] / d_fluid) : kNoSlipCap;
}

}  // namespace cf
