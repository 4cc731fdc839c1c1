// Predictor–corrector integration (Monaghan 1989) and the time step: the acoustic CFL and force
// limits (dissertation eqs. 5-17, 5-18), with explicit viscosity Morris et al.'s viscous limit.
#pragma once

#include <cstdint>
#include <vector>

#include "methods/method.hpp"
#include "methods/sph/particles.hpp"

namespace cf {

// What the step size depends on, from the predictor's rates.
struct StepRates {
  double max_accel = 0;  // max |a| over the fluid
  double max_vterm = 0;  // H max |v_ij · r_ij| / r_ij²
  double max_mu = 0;     // max μ_app (explicit viscosity)
  double max_speed = 0;  // implicit pressure: max |v| over the fluid and the walls' motions
};

template <int D>
class PredictorCorrector {
 public:
  PredictorCorrector(const Scene& scene, const std::vector<BoundaryGroup>& groups, double rho0_min);
  // Keeps the start of the step (x_n, v_n, ρ_n).
  void begin(const SphParticles<D>& p) const;
  // The step from the predictor's rates, and which condition set it; throws UnstableError when it
  // is not a positive finite number.
  // acoustic (WCSPH): cfl H / (c0 + max_vterm); otherwise (implicit pressure) cfl H / max |v|,
  // "velocity". Then the force, explicit viscous, time.dt_max and end limits.
  StepStats step_size(const StepRates& rates, double t, std::int64_t step, bool explicit_viscosity, bool acoustic = true) const;
  // The fastest speed of any wall's motion program (m/s): a step never outruns a wall that starts
  // moving within it.
  double max_wall_speed() const;
  // Boundary particles with a motion program: their mean velocity over [t0, t1] (the projection's).
  void step_velocities(const SphParticles<D>& p, double t0, double t1) const;
  // Fluid x to x_n + Δt v (semi-implicit Euler, after the projection).
  void advance_positions(const SphParticles<D>& p, double dt) const;
  // Fluid x, v and every ρ to t + Δt/2.
  void predict(const SphParticles<D>& p, double half) const;
  // Fluid v and x to t + Δt from the corrector's rates.
  void correct(const SphParticles<D>& p, double half) const;
  // Fluid x to t + Δt by the trapezoid rule, once an implicit solve gave the new v.
  void correct_positions(const SphParticles<D>& p, double half) const;
  void correct_densities(const SphParticles<D>& p, double half) const;
  // Boundary particles with a motion program to their positions at t1, from x_start at t0.
  void move_boundaries(const SphParticles<D>& p, double t0, double t1, double* x, const double* x_start) const;
  void wrap_periodic(const SphParticles<D>& p) const;
  // x, v and ρ back to the start of the step.
  void restore(const SphParticles<D>& p) const;

 private:
  const Scene& scene_;
  const std::vector<BoundaryGroup>& groups_;
  double h_, c0_, rho0_min_;
};

}  // namespace cf
