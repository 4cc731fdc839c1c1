// Weakly compressible SPH: cubic spline kernel, continuity density, Tait equation of state,
// Monaghan artificial viscosity, Morris et al. (1997) viscous term with a per-pair harmonic mean
// viscosity (explicit or implicit), predictor–corrector integration (Monaghan 1989), dynamic
// boundary particles. Each part is a component in this folder; Sph<D> wires them into the step.
#pragma once

#include <memory>

#include "methods/method.hpp"
#include "methods/sph/kernel.hpp"
#include "scene/run_model.hpp"

namespace cf {

std::unique_ptr<Method> make_sph(const RunModel& model);

}  // namespace cf
