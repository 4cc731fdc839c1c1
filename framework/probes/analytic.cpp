#include "probes/analytic.hpp"

#include <cmath>

namespace cf::analytic {

double poiseuille_transient(double y, double t, double F, double nu, double L, int terms) {
  const double steady_max = F * L * L / (8 * nu);
  double u = F / (2 * nu) * y * (L - y);
  for (int n = 0; n < terms; ++n) {
    const double k = 2 * n + 1;
    const double amplitude = 4 * F * L * L / (nu * M_PI * M_PI * M_PI * k * k * k) * std::exp(-k * k * M_PI * M_PI * nu * t / (L * L));
    if (amplitude < 1e-14 * steady_max) break;  // the terms only shrink from here on
    u -= amplitude * std::sin(M_PI * y * k / L);
  }
  return u;
}

double bingham_poiseuille(double y, double G, double tau0, double mu_p, double h) {
  const double y0 = tau0 / G;
  if (y0 >= h) return 0;
  const double ay = std::abs(y);
  if (ay >= h) return 0;
  if (ay <= y0) return G / (2 * mu_p) * (h - y0) * (h - y0);
  return G / (2 * mu_p) * ((h - y0) * (h - y0) - (ay - y0) * (ay - y0));
}

}  // namespace cf::analytic
