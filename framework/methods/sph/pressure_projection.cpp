#include "methods/sph/pressure_projection.hpp"

#include <algorithm>
#include <cmath>

namespace cf {

namespace {
// det of the correction matrix (the identity for a full support) below which it is not inverted.
constexpr double kMinCorrectionDeterminant = 0.1;
// A wall pair whose wall particle is air (jump_ holds the mirror's p_b − p_i otherwise).
constexpr double kAir = -1e300;
}  // namespace

// The inverse of a D × D matrix; the identity where it is nearly singular (a particle with too few
// neighbours to fix a gradient: an isolated one, a thin jet).
template <int D>
void invert_or_identity(const double* m, double* inv) {
  if constexpr (D == 2) {
    const double det = m[0] * m[3] - m[1] * m[2];
    if (std::abs(det) < kMinCorrectionDeterminant) {
      inv[0] = inv[3] = 1, inv[1] = inv[2] = 0;
      return;
    }
    inv[0] = m[3] / det, inv[1] = -m[1] / det, inv[2] = -m[2] / det, inv[3] = m[0] / det;
  } else {
    const double c00 = m[4] * m[8] - m[5] * m[7], c01 = m[5] * m[6] - m[3] * m[8], c02 = m[3] * m[7] - m[4] * m[6];
    const double det = m[0] * c00 + m[1] * c01 + m[2] * c02;
    if (std::abs(det) < kMinCorrectionDeterminant) {
      for (int k = 0; k < 9; ++k) inv[k] = k % 4 == 0 ? 1 : 0;
      return;
    }
    inv[0] = c00 / det, inv[1] = (m[2] * m[7] - m[1] * m[8]) / det, inv[2] = (m[1] * m[5] - m[2] * m[4]) / det;
    inv[3] = c01 / det, inv[4] = (m[0] * m[8] - m[2] * m[6]) / det, inv[5] = (m[2] * m[3] - m[0] * m[5]) / det;
    inv[6] = c02 / det, inv[7] = (m[1] * m[6] - m[0] * m[7]) / det, inv[8] = (m[0] * m[4] - m[1] * m[3]) / det;
  }
}

template <int D>
PressureProjection<D>::PressureProjection(const Scene& scene, const CubicSpline& kernel, const std::vector<BoundaryGroup>& groups)
    : scene_(scene), kernel_(kernel), groups_(groups) {
  const double dx = scene.sph.spacing;
  const int m = static_cast<int>(std::ceil(2 * kernel.h / dx));
  double s = 0;
  for (int a = -m; a <= m; ++a)
    for (int b = -m; b <= m; ++b)
      for (int c = (D == 3 ? -m : 0); c <= (D == 3 ? m : 0); ++c) s += kernel.value(dx * std::sqrt(double(a * a + b * b + c * c)));
  volume_ = 1 / s;
  const double eta2 = 0.01 * kernel.h * kernel.h;
  for (int a = -m; a <= m; ++a)
    for (int b = -m; b <= m; ++b)
      for (int c = (D == 3 ? -m : 0); c <= (D == 3 ? m : 0); ++c) {
        const double r = dx * std::sqrt(double(a * a + b * b + c * c));
        if (r > 0 && r < 2 * kernel.h) lattice_weight_ -= 2 * volume_ * kernel.gradient_factor(r, 1 / r) * r * r / (r * r + eta2);
      }
}

// A symmetric pair loop: pair(i, out) for every fluid row i, adding into this thread's slab `out`
// (rows × width), then fold(k) for k in [lo, hi), which reads the slabs' sums.
template <int D>
template <class Pair, class Fold>
void PressureProjection<D>::pair_loop(std::size_t rows, int width, std::size_t n_fluid, Pair pair, std::size_t lo, std::size_t hi,
                                      Fold fold) {
  slabs_.prepare(rows, width);
#pragma omp parallel
  {
    slabs_.clear_own();
    double* out = slabs_.slab();
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n_fluid; ++i) pair(i, out);
#pragma omp barrier
#pragma omp for schedule(static)
    for (std::size_t k = lo; k < hi; ++k) fold(k);
  }
}

// d = x_i − x_j (nearest image); returns |d|².
template <int D>
double PressureProjection<D>::offset(const SphParticles<D>& p, std::size_t i, std::size_t j, double* d) const {
  d[0] = d[1] = d[2] = 0;
  for (int a = 0; a < D; ++a) d[a] = p.x[i * D + a] - p.x[j * D + a];
  scene_.domain.min_image(d);
  return d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
}

template <int D>
std::size_t PressureProjection<D>::bytes() const {
  std::size_t b = slabs_.bytes() + surface_.capacity() + matrix_.bytes() + solver_.bytes() + pattern_.bytes();
  for (const auto* v : {&n_, &grad_, &weight_, &jump_, &rate_, &wall_rhs_, &wall_diag_, &rhs_}) b += v->capacity() * sizeof(double);
  return b;
}

template <int D>
void PressureProjection<D>::densities(const SphParticles<D>& p, const NeighborSearch& search) {
  const std::size_t n_fluid = p.fluid;
  const double self = volume_ * kernel_.value(0), support2 = 4 * kernel_.h * kernel_.h;
  n_.resize(n_fluid);
  pair_loop(n_fluid, 1, n_fluid, [&](std::size_t i, double* out) {
    double s = 0;
    for (const std::uint32_t* it = search.begin(i); it != search.end(i); ++it) {
      double d[3];
      const double r2 = offset(p, i, *it, d);
      if (r2 >= support2) continue;
      const double w = volume_ * kernel_.value(std::sqrt(r2));
      s += w;
      if (*it < n_fluid) out[*it] += w;
    }
    out[i] += s;
  }, 0, n_fluid, [&](std::size_t i) {
    n_[i] = self + slabs_.sum(i, 0);
    p.rho[i] = scene_.materials[p.group[i]].density * n_[i];
  });
}

// Per list entry: ∇_i W_ij and the Laplacian's pair weight w_ij = 2 Ṽ |∂W/∂r| r / ((r² + η²) ρ̄_ij);
// per fluid particle: ṅ_i, and the walls' Neumann terms.
template <int D>
void PressureProjection<D>::pair_terms(const SphParticles<D>& p, const NeighborSearch& search, double dt) {
  const std::size_t n_fluid = p.fluid;
  const std::uint32_t* list0 = search.begin(0);
  const std::size_t entries = search.end(n_fluid - 1) - list0;
  const double support2 = 4 * kernel_.h * kernel_.h, eta2 = 0.01 * kernel_.h * kernel_.h;
  grad_.resize(entries * D), weight_.resize(entries), jump_.resize(entries);
  rate_.resize(n_fluid), wall_rhs_.resize(n_fluid), wall_diag_.resize(n_fluid);
  constexpr int W = 2;  // ṅ / Ṽ, Σ_j w_ij ρ̄_ij
  pair_loop(n_fluid, W, n_fluid, [&](std::size_t i, double* out) {
    double wall = 0, wall_diag = 0;
    const double rho0_i = scene_.materials[p.group[i]].density;
    // The direction to the walls within the support: Σ_b ∇_i W_ib, normalised.
    double normal[D] = {};
    for (const std::uint32_t* it = search.begin(i); it != search.end(i); ++it) {
      if (*it < n_fluid) continue;
      double d[3];
      const double r2 = offset(p, i, *it, d);
      if (r2 >= support2 || r2 == 0) continue;
      const double r = std::sqrt(r2), fr = kernel_.gradient_factor(r, 1 / r);
      for (int a = 0; a < D; ++a) normal[a] += fr * d[a];
    }
    double norm = 0;
    for (int a = 0; a < D; ++a) norm += normal[a] * normal[a];
    norm = std::sqrt(norm);
    for (int a = 0; a < D; ++a) normal[a] = norm > 0 ? normal[a] / norm : 0;
    for (const std::uint32_t* it = search.begin(i); it != search.end(i); ++it) {
      const std::uint32_t j = *it;
      const std::size_t e = it - list0;
      double* g = grad_.data() + e * D;
      double d[3];
      const double r2 = offset(p, i, j, d);
      if (r2 >= support2 || r2 == 0) {
        for (int a = 0; a < D; ++a) g[a] = 0;
        weight_[e] = 0;
        continue;
      }
      const double r = std::sqrt(r2), fr = kernel_.gradient_factor(r, 1 / r);
      double vg = 0;
      for (int a = 0; a < D; ++a) g[a] = fr * d[a], vg += (p.v[i * D + a] - p.v[j * D + a]) * g[a];
      const bool j_fluid = j < n_fluid;
      const double rho_bar = j_fluid ? 0.5 * (rho0_i + scene_.materials[p.group[j]].density) : rho0_i;
      const double w = -2 * volume_ * fr * r2 / ((r2 + eta2) * rho_bar);
      weight_[e] = w;
      out[i * W + 1] += w * rho_bar;
      if (j_fluid) out[j * W + 1] += w * rho_bar;
      if (j_fluid) {
        out[i * W] += vg, out[j * W] += vg;
      } else {
        // A wall is a Neumann boundary, ∂p/∂n = ρ (v_adv − v_wall)·n / Δt, entered through the
        // pair's mirror p_b = p_i + ρ g·(x_b − x_i) + ρ ((v_adv − g Δt − v_b)·n̂)(n̂·(x_b − x_i)) / Δt:
        // the hydrostatic part exact in any direction, the approach along the wall's normal n̂
        // only (from the fluid particle's wall neighbours), so that flow along a wall makes no
        // pressure. Where the mirror is negative at the last pressure (a wall above the free
        // surface) the wall particle is air, p_b = 0, as in the momentum equation.
        double gd = 0, along = 0, approach = 0;
        for (int a = 0; a < D; ++a) {
          gd -= scene_.gravity[a] * d[a];
          along -= normal[a] * d[a];
          approach += (p.v[i * D + a] - dt * scene_.gravity[a] - p.v[j * D + a]) * normal[a];
        }
        const double jump = rho0_i * (gd + approach * along / dt);
        if (p.p[i] + jump >= 0) wall += w * jump, jump_[e] = jump;
        else wall_diag += w, jump_[e] = kAir;
      }
    }
    wall_rhs_[i] = wall;
    wall_diag_[i] = wall_diag;
  }, 0, n_fluid, [&](std::size_t i) {
    rate_[i] = volume_ * slabs_.sum(i, 0);
    // Where the free surface cuts the support, the missing neighbours are air at p = 0.
    wall_diag_[i] += std::max(lattice_weight_ - slabs_.sum(i, 1), 0.0) / scene_.materials[p.group[i]].density;
  });
}

// Rows of −∇·(∇/ρ) over the fluid below the free surface; a surface particle's row is p = 0.
template <int D>
void PressureProjection<D>::assemble(std::size_t n_fluid) {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_fluid; ++i) {
    std::uint32_t out = matrix_.row_start[i];
    double sum = 0;
    if (!surface_[i])
      for (std::uint32_t q = matrix_.row_start[i]; q < matrix_.row_start[i + 1]; ++q) {
        const double w = weight_[pattern_.entry[q]];
        if (w == 0) continue;
        sum += w;
        if (surface_[pattern_.cols[q]]) continue;  // a known p = 0
        matrix_.cols[out] = pattern_.cols[q], matrix_.vals[out++] = -w;
      }
    matrix_.row_end[i] = out;
    matrix_.diag[i] = surface_[i] ? 1 : sum + wall_diag_[i];
  }
}

// The walls' pressure for the output (the momentum equation takes each pair's mirror instead):
// Adami et al. (2012), eq. 27, p_b = Σ_f (p_f + ρ_f g·(x_b − x_f)) W_bf / Σ_f W_bf, at least 0.
template <int D>
void PressureProjection<D>::wall_pressures(const SphParticles<D>& p, const NeighborSearch& search) {
  const std::size_t n = p.n, n_fluid = p.fluid;
  if (n == n_fluid) return;
  const double support2 = 4 * kernel_.h * kernel_.h;
  pair_loop(n, 2, n_fluid, [&](std::size_t i, double* out) {
    const double rho0_i = scene_.materials[p.group[i]].density;
    for (const std::uint32_t* it = search.begin(i); it != search.end(i); ++it) {
      const std::uint32_t b = *it;
      if (b < n_fluid) continue;
      double d[3];
      const double r2 = offset(p, i, b, d);
      if (r2 >= support2) continue;
      const double w = kernel_.value(std::sqrt(r2));
      double gd = 0;
      for (int a = 0; a < D; ++a) gd -= scene_.gravity[a] * d[a];
      out[b * 2] += (p.p[i] + rho0_i * gd) * w;
      out[b * 2 + 1] += w;
    }
  }, n_fluid, n, [&](std::size_t b) {
    const double den = slabs_.sum(b, 1);
    // Above a free surface the hydrostatic extrapolation goes negative: the wall particle is air.
    p.p[b] = den > 0 ? std::max(slabs_.sum(b, 0) / den, 0.0) : 0;
  });
}

// v_i += Δt a_i, a_i = −(1/ρ0) L_i Σ_j Ṽ (p_j − p_i) ∇_i W_ij: the gradient of the difference form
// with the kernel-gradient correction L_i = (Σ_j Ṽ (x_j − x_i) ⊗ ∇_i W_ij)⁻¹ (Bonet & Lok 1999),
// exact for a linear pressure also where the support is cut by the free surface, whose particles
// (p = 0) are then carried by the gradient below them. A wall pair's p_j − p_i is the Poisson
// equation's mirror, so the wall holds the fluid as the solve assumed.
template <int D>
void PressureProjection<D>::accelerate(const SphParticles<D>& p, const NeighborSearch& search, double dt) {
  const std::size_t n_fluid = p.fluid;
  const std::uint32_t* list0 = search.begin(0);
  constexpr int W = D + D * D;  // Σ_j (p_j − p_i) ∇_i W_ij, Σ_j (x_j − x_i) ⊗ ∇_i W_ij (both the same seen from j)
  pair_loop(n_fluid, W, n_fluid, [&](std::size_t i, double* out) {
    for (const std::uint32_t* it = search.begin(i); it != search.end(i); ++it) {
      const std::uint32_t j = *it;
      const std::size_t e = it - list0;
      const bool j_fluid = j < n_fluid;
      // A wall pair takes the Poisson equation's mirror; an air one (above the free surface)
      // is out of the support.
      if (!j_fluid && (jump_[e] == kAir || weight_[e] == 0)) continue;
      const double* g = grad_.data() + e * D;
      double d[3];
      offset(p, i, j, d);
      const double dp = j_fluid ? p.p[j] - p.p[i] : jump_[e];
      for (int a = 0; a < D; ++a) {
        out[i * W + a] += dp * g[a];
        if (j_fluid) out[j * W + a] += dp * g[a];
        for (int b = 0; b < D; ++b) {
          out[i * W + D + a * D + b] -= d[a] * g[b];
          if (j_fluid) out[j * W + D + a * D + b] -= d[a] * g[b];
        }
      }
    }
  }, 0, n_fluid, [&](std::size_t i) {
    double m[D * D], l[D * D];
    for (int k = 0; k < D * D; ++k) m[k] = volume_ * slabs_.sum(i, D + k);
    invert_or_identity<D>(m, l);
    const double scale = dt * volume_ / scene_.materials[p.group[i]].density;
    for (int a = 0; a < D; ++a) {
      double grad = 0;
      for (int b = 0; b < D; ++b) grad += l[a * D + b] * slabs_.sum(i, b);
      p.v[i * D + a] -= scale * grad;
    }
  });
}

template <int D>
PressureSolveStats PressureProjection<D>::project(const SphParticles<D>& p, const NeighborSearch& search, double dt) {
  const std::size_t n_fluid = p.fluid;
  const ImplicitPressureSpec& ps = scene_.sph.implicit_pressure;
  PressureSolveStats st;
  if (!pattern_.current(search, n_fluid, matrix_.rows)) build_pair_pattern(search, n_fluid, matrix_, pattern_);
  matrix_.diag.resize(n_fluid);
  pair_terms(p, search, dt);
  surface_.resize(n_fluid);
  rhs_.resize(n_fluid);
  std::size_t rows = 0;
  double rhs_sum = 0, air = 0;
#pragma omp parallel for schedule(static) reduction(+ : rows, air)
  for (std::size_t i = 0; i < n_fluid; ++i) {
    surface_[i] = n_[i] < ps.free_surface;
    rows += !surface_[i];
    air += wall_diag_[i];
  }
  for (std::size_t i = 0; i < n_fluid; ++i) {
    if (surface_[i]) {
      rhs_[i] = 0, p.p[i] = 0;
      continue;
    }
    rhs_[i] = rate_[i] / dt + ps.density_relaxation * std::max(n_[i] - 1, 0.0) / (dt * dt) + wall_rhs_[i];
    rhs_sum += rhs_[i];
  }
  // Without a free surface or air the pressure is defined up to a constant: the equations are made
  // consistent (their sum zero) and the solve keeps the level it starts from.
  if (rows == n_fluid && rows > 0 && air == 0)
    for (std::size_t i = 0; i < n_fluid; ++i) rhs_[i] -= rhs_sum / double(rows);
  assemble(n_fluid);
  st.rows = rows;
  if (rows > 0) {
    const LinearSolverSettings settings{ps.tolerance, ps.max_iterations, Preconditioner::incomplete_cholesky};
    const LinearSolveResult res = solver_.solve(matrix_, rhs_.data(), p.p, settings);
    st.iterations = res.iterations, st.converged = res.converged;
  }
  wall_pressures(p, search);
  accelerate(p, search, dt);
  return st;
}

template class PressureProjection<2>;
template class PressureProjection<3>;

}  // namespace cf
