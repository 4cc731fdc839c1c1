#include "methods/sph/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/errors.hpp"

namespace cf {

template <int D>
PredictorCorrector<D>::PredictorCorrector(const Scene& scene, const std::vector<BoundaryGroup>& groups, double rho0_min)
    : scene_(scene), groups_(groups), h_(scene.sph.smoothing_ratio * scene.sph.spacing), c0_(scene.sph.sound_speed),
      rho0_min_(rho0_min) {}

template <int D>
void PredictorCorrector<D>::begin(const SphParticles<D>& p) const {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < p.n; ++i) {
    for (int a = 0; a < D; ++a) p.xn[i * D + a] = p.x[i * D + a], p.vn[i * D + a] = p.v[i * D + a];
    p.rhon[i] = p.rho[i];
  }
}

template <int D>
StepStats PredictorCorrector<D>::step_size(const StepRates& r, double t, std::int64_t step, bool explicit_viscosity,
                                           bool acoustic) const {
  StepStats st;
  const double inf = std::numeric_limits<double>::infinity();
  if (acoustic) st.dt = scene_.sph.cfl * (h_ / (c0_ + r.max_vterm)), st.limiter = "acoustic";
  else st.dt = r.max_speed > 0 ? scene_.sph.cfl * h_ / r.max_speed : inf, st.limiter = "velocity";
  const double dt_f = r.max_accel > 0 ? std::sqrt(h_ / r.max_accel) : inf;
  if (scene_.sph.cfl * dt_f < st.dt) st.dt = scene_.sph.cfl * dt_f, st.limiter = "force";
  // Monaghan's artificial viscosity is an explicit viscosity of about alpha c0 H / 8 (2D) to / 10
  // (3D) (Monaghan 2005): without the acoustic limit, Morris's viscous bound applies to it.
  if (!acoustic && scene_.sph.artificial_viscosity > 0) {
    const double dt_av = h_ / (scene_.sph.artificial_viscosity * c0_);
    if (dt_av < st.dt) st.dt = dt_av, st.limiter = "artificial_viscosity";
  }
  if (explicit_viscosity && r.max_mu > 0) {
    const double dt_nu = 0.125 * h_ * h_ * rho0_min_ / r.max_mu;
    if (dt_nu < st.dt) st.dt = dt_nu, st.limiter = "viscous";
  }
  if (scene_.time.dt_max > 0 && scene_.time.dt_max < st.dt) st.dt = scene_.time.dt_max, st.limiter = "dt_max";
  if (t + st.dt > scene_.time.end) st.dt = scene_.time.end - t, st.limiter = "end";
  if (!(st.dt > 0) || !std::isfinite(st.dt))
    throw UnstableError(acoustic ? fmt::format("step {}: the time step became {:g} s (max |a| = {:g} m/s^2)", step, st.dt, r.max_accel)
                                 : fmt::format("step {}: the time step became {:g} s (max |v| = {:g} m/s, max |a| = {:g} m/s^2; "
                                               "a scene with neither motion nor force needs time.dt_max)",
                                               step, st.dt, r.max_speed, r.max_accel));
  return st;
}

template <int D>
double PredictorCorrector<D>::max_wall_speed() const {
  double v2 = 0;
  for (const auto& g : groups_)
    for (const Vec3& v : g.spec->motion.velocity) v2 = std::max(v2, v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return std::sqrt(v2);
}

template <int D>
void PredictorCorrector<D>::step_velocities(const SphParticles<D>& p, double t0, double t1) const {
#pragma omp parallel for schedule(static)
  for (std::size_t i = p.fluid; i < p.n; ++i) {
    const VelocityProgram& prog = groups_[p.group[i] - p.materials].spec->motion;
    if (prog.empty()) continue;
    const Vec3 a = prog.displacement(t0), b = prog.displacement(t1);
    for (int k = 0; k < D; ++k) p.v[i * D + k] = (b[k] - a[k]) / (t1 - t0);
  }
}

template <int D>
void PredictorCorrector<D>::advance_positions(const SphParticles<D>& p, double dt) const {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < p.fluid * D; ++i) p.x[i] = p.xn[i] + dt * p.v[i];
}

template <int D>
void PredictorCorrector<D>::predict(const SphParticles<D>& p, double half) const {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < p.fluid; ++i)
    for (int a = 0; a < D; ++a)
      p.x[i * D + a] = p.xn[i * D + a] + half * p.vn[i * D + a], p.v[i * D + a] = p.vn[i * D + a] + half * p.acc[i * D + a];
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < p.n; ++i) p.rho[i] = p.rhon[i] + half * p.drho[i];
}

template <int D>
void PredictorCorrector<D>::correct(const SphParticles<D>& p, double half) const {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < p.fluid; ++i)
    for (int a = 0; a < D; ++a) {
      const double vh = p.vn[i * D + a] + half * p.acc[i * D + a];
      const double xh = p.xn[i * D + a] + half * vh;
      p.v[i * D + a] = 2 * vh - p.vn[i * D + a];
      p.x[i * D + a] = 2 * xh - p.xn[i * D + a];
    }
}

template <int D>
void PredictorCorrector<D>::correct_positions(const SphParticles<D>& p, double half) const {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < p.fluid * D; ++i) p.x[i] = p.xn[i] + half * (p.vn[i] + p.v[i]);
}

template <int D>
void PredictorCorrector<D>::correct_densities(const SphParticles<D>& p, double half) const {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < p.n; ++i) p.rho[i] = 2 * (p.rhon[i] + half * p.drho[i]) - p.rhon[i];
}

template <int D>
void PredictorCorrector<D>::move_boundaries(const SphParticles<D>& p, double t0, double t1, double* x,
                                            const double* x_start) const {
#pragma omp parallel for schedule(static)
  for (std::size_t i = p.fluid; i < p.n; ++i) {
    const VelocityProgram& prog = groups_[p.group[i] - p.materials].spec->motion;
    if (prog.empty()) continue;
    Vec3 a = prog.displacement(t0), b = prog.displacement(t1);
    Vec3 vel = prog.at(t1);
    for (int k = 0; k < D; ++k) x[i * D + k] = x_start[i * D + k] + (b[k] - a[k]), p.v[i * D + k] = vel[k];
  }
}

template <int D>
void PredictorCorrector<D>::wrap_periodic(const SphParticles<D>& p) const {
  if (!scene_.domain.any_periodic()) return;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < p.n; ++i) scene_.domain.wrap(p.x + i * D);
}

template <int D>
void PredictorCorrector<D>::restore(const SphParticles<D>& p) const {
  std::copy(p.xn, p.xn + p.n * D, p.x);
  std::copy(p.vn, p.vn + p.n * D, p.v);
  std::copy(p.rhon, p.rhon + p.n, p.rho);
}

template class PredictorCorrector<2>;
template class PredictorCorrector<3>;

}  // namespace cf
