// The linear-solver component: preconditioned conjugate gradients for the symmetric positive
// definite systems of the SPH step (the implicit viscosity now; the implicit pressure next).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace cf {

// A symmetric matrix acting on C interleaved components (x[i C + c]): the off-diagonal entries (CSR
// rows) are shared by the components, each component has its own diagonal. The C systems are
// independent: the viscous operator of SPH has this shape, its wall drag differing per component.
template <int C>
struct ComponentMatrix {
  std::size_t rows = 0;
  std::vector<std::uint32_t> row_start, cols;
  std::vector<double> vals;  // off-diagonal entries
  std::vector<double> diag;  // rows × C
  std::size_t bytes() const {
    return (row_start.capacity() + cols.capacity()) * sizeof(std::uint32_t) + (vals.capacity() + diag.capacity()) * sizeof(double);
  }
};

struct LinearSolverSettings {
  double tolerance = 1e-6;  // a component stops at |r_c| <= tolerance |b|, |b| over all components
  int max_iterations = 2000;
};

struct LinearSolveResult {
  int iterations = 0;
  bool converged = true;
};

template <int C>
class LinearSolver {
 public:
  // Solves A x = b from the guess in x (a warm start).
  LinearSolveResult solve(const ComponentMatrix<C>& a, const double* b, double* x, const LinearSolverSettings& settings);
  std::size_t bytes() const;

 private:
  void apply(const ComponentMatrix<C>& a, const double* x, double* y) const;
  void component_dots(std::size_t n, const double* a, const double* b, double* out);
  std::vector<double> r_, z_, p_, ap_, dot_partials_;
};

}  // namespace cf
