#include "solvers/linear_solver.hpp"

#include <omp.h>

namespace cf {

template <int C>
std::size_t LinearSolver<C>::bytes() const {
  return (r_.capacity() + z_.capacity() + p_.capacity() + ap_.capacity() + dot_partials_.capacity()) * sizeof(double);
}

template <int C>
void LinearSolver<C>::apply(const ComponentMatrix<C>& m, const double* x, double* y) const {
#pragma omp parallel for schedule(static, 64)
  for (std::size_t i = 0; i < m.rows; ++i) {
    double s[C];
    for (int a = 0; a < C; ++a) s[a] = m.diag[i * C + a] * x[i * C + a];
    for (std::uint32_t k = m.row_start[i]; k < m.row_start[i + 1]; ++k)
      for (int a = 0; a < C; ++a) s[a] += m.vals[k] * x[m.cols[k] * C + a];
    for (int a = 0; a < C; ++a) y[i * C + a] = s[a];
  }
}

// Per-component dot products, summed in thread order so that a run with a fixed thread count is
// bit-reproducible.
template <int C>
void LinearSolver<C>::component_dots(std::size_t rows, const double* a, const double* b, double* out) {
  const int threads = omp_get_max_threads();
  std::vector<double>& partial = dot_partials_;
  partial.assign(static_cast<std::size_t>(threads) * C, 0.0);
#pragma omp parallel
  {
    double* mine = partial.data() + static_cast<std::size_t>(omp_get_thread_num()) * C;
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < rows; ++i)
      for (int c = 0; c < C; ++c) mine[c] += a[i * C + c] * b[i * C + c];
  }
  for (int c = 0; c < C; ++c) {
    out[c] = 0;
    for (int t = 0; t < threads; ++t) out[c] += partial[static_cast<std::size_t>(t) * C + c];
  }
}

// Jacobi-preconditioned conjugate gradients, the C components in lock-step (their matrices share
// the off-diagonal part).
template <int C>
LinearSolveResult LinearSolver<C>::solve(const ComponentMatrix<C>& m, const double* b, double* x,
                                         const LinearSolverSettings& settings) {
  const std::size_t n = m.rows * C;
  r_.resize(n), z_.resize(n), p_.resize(n), ap_.resize(n);
  double* r = r_.data();
  double* z = z_.data();
  double* p = p_.data();
  double* ap = ap_.data();
  const double* diag = m.diag.data();
  double bb[C], rr[C], rz[C], pap[C], rz_new[C];
  component_dots(m.rows, b, b, bb);
  double b_norm2 = 0;
  for (int c = 0; c < C; ++c) b_norm2 += bb[c];
  const double stop2 = settings.tolerance * settings.tolerance * b_norm2;
  apply(m, x, ap);
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) r[k] = b[k] - ap[k], z[k] = r[k] / diag[k], p[k] = z[k];
  component_dots(m.rows, r, z, rz);
  component_dots(m.rows, r, r, rr);
  bool active[C];
  LinearSolveResult result;
  for (;;) {
    bool any = false;
    for (int c = 0; c < C; ++c) any |= (active[c] = rr[c] > stop2);
    if (!any) {
      result.converged = true;
      return result;
    }
    if (result.iterations == settings.max_iterations) {
      result.converged = false;
      return result;
    }
    ++result.iterations;
    apply(m, p, ap);
    component_dots(m.rows, p, ap, pap);
    double alpha[C];
    for (int c = 0; c < C; ++c) alpha[c] = active[c] && pap[c] > 0 ? rz[c] / pap[c] : 0;
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < n; ++k) {
      const int c = static_cast<int>(k % C);
      x[k] += alpha[c] * p[k];
      r[k] -= alpha[c] * ap[k];
      z[k] = r[k] / diag[k];
    }
    component_dots(m.rows, r, z, rz_new);
    component_dots(m.rows, r, r, rr);
    double beta[C];
    for (int c = 0; c < C; ++c) beta[c] = active[c] && rz[c] > 0 ? rz_new[c] / rz[c] : 0, rz[c] = rz_new[c];
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < n; ++k) {
      const int c = static_cast<int>(k % C);
      if (active[c]) p[k] = z[k] + beta[c] * p[k];
    }
  }
}

template class LinearSolver<1>;
template class LinearSolver<2>;
template class LinearSolver<3>;

}  // namespace cf
