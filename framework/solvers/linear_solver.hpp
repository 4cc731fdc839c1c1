// The linear-solver component: preconditioned conjugate gradients for the symmetric positive
// definite systems of the SPH step (the implicit viscosity now; the implicit pressure next).
//
// One OpenMP parallel region per solve: each thread owns a contiguous range of rows with the same
// number of matrix entries (particles are sorted by cell, so a range is a compact piece of the
// domain) and the threads meet at three barriers per iteration, not at the forks and joins of a region per vector operation. Dot products
// are summed per thread and then over the threads in thread order, and the incomplete factorisation
// is per thread range: a solve with a fixed thread count is bit-reproducible.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace cf {

// A symmetric matrix acting on C interleaved components (x[i C + c]): the off-diagonal entries (CSR
// rows, columns ascending) are shared by the components, each component has its own diagonal. The
// C systems are independent: the viscous operator of SPH has this shape, its wall drag differing
// per component. Row i's entries are [row_start[i], row_end[i]); row_end[i] <= row_start[i + 1]
// leaves room for entries that are zero at this step.
template <int C>
struct ComponentMatrix {
  std::size_t rows = 0;
  std::vector<std::uint32_t> row_start, row_end, cols;
  std::vector<double> vals;  // off-diagonal entries
  std::vector<double> diag;  // rows × C
  std::size_t bytes() const {
    return (row_start.capacity() + row_end.capacity() + cols.capacity()) * sizeof(std::uint32_t) +
           (vals.capacity() + diag.capacity()) * sizeof(double);
  }
};

// The factorisations are of each thread's diagonal block of rows; both exist for the M-matrices of
// the SPH operators (off-diagonals ≤ 0, diagonally dominant).
enum class Preconditioner {
  jacobi,
  // IC(0) (Meijerink & van der Vorst 1977): L with the sparsity of A's lower triangle.
  incomplete_cholesky,
  // DIC: (D̃ + L_A) D̃⁻¹ (D̃ + L_Aᵀ) with A's own off-diagonal entries and D̃ chosen so that the
  // product's diagonal is A's (Pommerell 1992 calls it D-ILU); a factorisation of one pass.
  diagonal_incomplete_cholesky,
};

const char* to_string(Preconditioner p);
// The preconditioner a name stands for; false if it names none.
bool preconditioner_from_string(const std::string& name, Preconditioner& p);
const std::vector<std::string>& preconditioner_names();

struct LinearSolverSettings {
  double tolerance = 1e-6;  // a component stops at |r_c| <= tolerance |b|, |b| over all components
  int max_iterations = 2000;
  Preconditioner preconditioner = Preconditioner::incomplete_cholesky;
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
  void block_ranges(const ComponentMatrix<C>& a, std::size_t lo, std::size_t hi, std::size_t i);
  void factor(const ComponentMatrix<C>& a, std::size_t lo, std::size_t hi, int thread);
  void factor_diagonal(const ComponentMatrix<C>& a, std::size_t lo, std::size_t hi);
  void precondition(const ComponentMatrix<C>& a, std::size_t lo, std::size_t hi, const double* r, double* z) const;

  Preconditioner preconditioner_ = Preconditioner::jacobi;
  std::vector<double> r_, z_, p_, ap_, partials_;
  std::vector<std::size_t> bounds_;  // thread t's rows: [bounds_[t], bounds_[t + 1])
  // Incomplete Cholesky: L's off-diagonal entries per matrix entry and component (l_ik in the
  // block's lower triangle, and again as Lᵀ in the upper one), the inverse of its diagonal, and per
  // row the ranges of the block's lower [lower_begin, lower_end) and upper [lower_end, upper_end)
  // entries.
  std::vector<double> l_vals_, l_inv_diag_;
  std::vector<std::uint32_t> lower_begin_, lower_end_, upper_end_, upper_fill_;
  std::vector<std::vector<std::int64_t>> marks_;  // per thread: row entry of a column, or −1
};

}  // namespace cf
