// Weakly compressible SPH (SPEC §1): cubic spline kernel, continuity density, Tait equation of
// state, Monaghan artificial viscosity, Morris (1997) viscous term with a per-pair harmonic mean
// viscosity, predictor–corrector integration (Monaghan 1989), dynamic boundary particles.
#pragma once

#include <memory>

#include "methods/method.hpp"
#include "scene/scene.hpp"

namespace cf {

std::unique_ptr<Method> make_sph(Scene& scene);

// Cubic spline kernel (SPEC §1, 5-8), support radius 2H.
struct CubicSpline {
  double h = 1, alpha = 1;  // α_d / H^d folded in
  CubicSpline(int dim, double H);
  double w(double r) const;
  double dw_dr(double r) const;  // ∂W/∂r
};

}  // namespace cf
