// Reference solutions the verification scenes are measured against (each names its source).
#pragma once

#include <array>

namespace cf::analytic {

// Start-up of plane Poiseuille flow between walls at y = 0 and y = L, driven by a body force F
// (m/s²), kinematic viscosity ν, from rest (Morris et al. 1997, eq. 21); the series stops once
// its terms fall below 1e-14 of the steady maximum (or after `terms` terms).
double poiseuille_transient(double y, double t, double F, double nu, double L, int terms = 100000);

// Steady plane Poiseuille flow of a Bingham fluid, pressure gradient G (Pa/m), half-width h,
// plastic viscosity μ_p, yield stress τ0; y measured from the centre line.
double bingham_poiseuille(double y, double G, double tau0, double mu_p, double h);

// Martin & Moyce (1952) n² = 2, a = 2.25 in, as digitised in PySPH, interpolated at T = 1, 2, 3
// (Z = x_front / a, T = t·sqrt(2g/a); shared/bench/peers/sph/SCENE.md).
inline constexpr std::array<double, 3> kMartinMoyceZ = {1.33, 2.30, 3.64};
// Huppert (1982), planar current of constant area: η_N = [(3/10)^{1/3} ∫₀¹ (1 − y²)^{1/3} dy]^{-3/5}.
inline constexpr double kHuppertEtaN = 1.411;

}  // namespace cf::analytic
