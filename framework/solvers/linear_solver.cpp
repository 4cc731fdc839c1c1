#include "solvers/linear_solver.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace cf {

const std::vector<std::string>& preconditioner_names() {
  static const std::vector<std::string> names{"jacobi", "incomplete_cholesky", "diagonal_incomplete_cholesky"};
  return names;
}

const char* to_string(Preconditioner p) { return preconditioner_names()[static_cast<int>(p)].c_str(); }

bool preconditioner_from_string(const std::string& name, Preconditioner& p) {
  const auto& names = preconditioner_names();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) return false;
  p = static_cast<Preconditioner>(it - names.begin());
  return true;
}

namespace {
constexpr std::size_t kSlot = 16;  // doubles per thread's partial sums: a cache line apart at least

// out_c = Σ_{q in [begin, end)} coefficient(q, c) z[cols[q] C + c], in two partial sums: a row's
// loop is bound by the latency of one chain of multiply-adds.
template <int C, class Coefficient>
inline void gather(const std::uint32_t* cols, std::uint32_t begin, std::uint32_t end, Coefficient coefficient, const double* z,
                   double* out) {
  double s[C] = {}, t[C] = {};
  std::uint32_t q = begin;
  for (; q + 1 < end; q += 2) {
    const std::size_t k = cols[q], k2 = cols[q + 1];
    for (int c = 0; c < C; ++c) s[c] += coefficient(q, c) * z[k * C + c], t[c] += coefficient(q + 1, c) * z[k2 * C + c];
  }
  if (q < end)
    for (int c = 0; c < C; ++c) s[c] += coefficient(q, c) * z[cols[q] * C + c];
  for (int c = 0; c < C; ++c) out[c] = s[c] + t[c];
}
// The factor's two triangular solves on the rows [lo, hi). Diagonal (DIC): (D̃ + L) u = r, then
// z = u − D̃⁻¹ U z with A's own off-diagonal entries; else (IC(0)): L u = r, then Lᵀ z = u with L's
// entries (Lᵀ stored in the upper triangle). inv_diag is 1/d̃ or 1/l_ii. The backward sweep
// gathers the finished z_j (j > i) from the last row.
template <int C, bool Diagonal>
void triangular_solves(const ComponentMatrix<C>& a, const double* l_vals, const double* inv_diag, const std::uint32_t* lower_begin,
                       const std::uint32_t* lower_end, const std::uint32_t* upper_end, std::size_t lo, std::size_t hi,
                       const double* r, double* z) {
  auto coefficient = [&](std::uint32_t q, int c) {
    if constexpr (Diagonal) return a.vals[q];
    else return l_vals[q * C + c];
  };
  for (std::size_t i = lo; i < hi; ++i) {
    double g[C];
    gather<C>(a.cols.data(), lower_begin[i], lower_end[i], coefficient, z, g);
    for (int c = 0; c < C; ++c) z[i * C + c] = (r[i * C + c] - g[c]) * inv_diag[i * C + c];
  }
  for (std::size_t i = hi; i-- > lo;) {
    double g[C];
    gather<C>(a.cols.data(), lower_end[i], upper_end[i], coefficient, z, g);
    for (int c = 0; c < C; ++c) {
      if constexpr (Diagonal) z[i * C + c] -= g[c] * inv_diag[i * C + c];
      else z[i * C + c] = (z[i * C + c] - g[c]) * inv_diag[i * C + c];
    }
  }
}
}  // namespace

// Row i's entries in the block [lo, hi): lower [lower_begin, lower_end), upper [lower_end, upper_end).
template <int C>
void LinearSolver<C>::block_ranges(const ComponentMatrix<C>& a, std::size_t lo, std::size_t hi, std::size_t i) {
  std::uint32_t q = a.row_start[i];
  while (q < a.row_end[i] && a.cols[q] < lo) ++q;
  lower_begin_[i] = q;
  while (q < a.row_end[i] && a.cols[q] < i) ++q;
  lower_end_[i] = q;
  while (q < a.row_end[i] && a.cols[q] < hi) ++q;
  upper_end_[i] = q;
}

template <int C>
std::size_t LinearSolver<C>::bytes() const {
  std::size_t b = (r_.capacity() + z_.capacity() + p_.capacity() + ap_.capacity() + partials_.capacity() + l_vals_.capacity() +
                   l_inv_diag_.capacity()) * sizeof(double) +
                  (lower_begin_.capacity() + lower_end_.capacity() + upper_end_.capacity() + upper_fill_.capacity()) *
                      sizeof(std::uint32_t);
  for (const auto& m : marks_) b += m.capacity() * sizeof(std::int64_t);
  return b;
}

// IC(0) of the block of rows [lo, hi): L has the sparsity of the block's lower triangle,
// l_ik = (a_ik − Σ_{j<k} l_ij l_kj) / l_kk and l_ii = sqrt(a_ii − Σ_{k<i} l_ik²), per component.
template <int C>
void LinearSolver<C>::factor(const ComponentMatrix<C>& a, std::size_t lo, std::size_t hi, int thread) {
  std::vector<std::int64_t>& mark = marks_[thread];
  mark.assign(hi - lo, -1);
  for (std::size_t i = lo; i < hi; ++i) {
    block_ranges(a, lo, hi, i);
    upper_fill_[i] = lower_end_[i];
    std::uint32_t q;
    for (q = lower_begin_[i]; q < lower_end_[i]; ++q) mark[a.cols[q] - lo] = q;
    double d[C];
    for (int c = 0; c < C; ++c) d[c] = a.diag[i * C + c];
    for (q = lower_begin_[i]; q < lower_end_[i]; ++q) {
      const std::size_t k = a.cols[q];
      double s[C];
      for (int c = 0; c < C; ++c) s[c] = a.vals[q];
      for (std::uint32_t q2 = lower_begin_[k]; q2 < lower_end_[k]; ++q2) {
        const std::int64_t qi = mark[a.cols[q2] - lo];
        if (qi < 0 || qi >= q) continue;  // l_ij with j < k only
        for (int c = 0; c < C; ++c) s[c] -= l_vals_[qi * C + c] * l_vals_[q2 * C + c];
      }
      for (int c = 0; c < C; ++c) {
        l_vals_[q * C + c] = s[c] * l_inv_diag_[k * C + c];
        d[c] -= l_vals_[q * C + c] * l_vals_[q * C + c];
      }
    }
    // An M-matrix keeps every pivot positive; rounding on a nearly singular block could not, and
    // then the row falls back to its Jacobi pivot rather than dividing by zero.
    // Stored as 1 / l_ii: the triangular solves multiply (a division on their critical path costs
    // more than the rest of a row).
    for (int c = 0; c < C; ++c) l_inv_diag_[i * C + c] = 1 / std::sqrt(d[c] > 0 ? d[c] : a.diag[i * C + c]);
    for (q = lower_begin_[i]; q < lower_end_[i]; ++q) {
      mark[a.cols[q] - lo] = -1;
      // Lᵀ in the upper triangle's places: row k's entry (k, i) holds l_ik. Rows i come in
      // ascending order, and so do the columns of row k's upper entries.
      const std::size_t k = a.cols[q];
      const std::uint32_t u = upper_fill_[k]++;
      for (int c = 0; c < C; ++c) l_vals_[u * C + c] = l_vals_[q * C + c];
    }
  }
}

// DIC of the block [lo, hi): d̃_i = a_ii − Σ_{k<i} a_ik² / d̃_k over the block's lower triangle.
template <int C>
void LinearSolver<C>::factor_diagonal(const ComponentMatrix<C>& a, std::size_t lo, std::size_t hi) {
  for (std::size_t i = lo; i < hi; ++i) {
    block_ranges(a, lo, hi, i);
    double d[C];
    for (int c = 0; c < C; ++c) d[c] = a.diag[i * C + c];
    for (std::uint32_t q = lower_begin_[i]; q < lower_end_[i]; ++q) {
      const std::size_t k = a.cols[q];
      for (int c = 0; c < C; ++c) d[c] -= a.vals[q] * a.vals[q] * l_inv_diag_[k * C + c];
    }
    // As for IC(0): a pivot that rounding made non-positive falls back to Jacobi's.
    for (int c = 0; c < C; ++c) l_inv_diag_[i * C + c] = 1 / (d[c] > 0 ? d[c] : a.diag[i * C + c]);
  }
}

// z = M⁻¹ r on the rows [lo, hi): Jacobi, or the block factor's triangular solves.
template <int C>
void LinearSolver<C>::precondition(const ComponentMatrix<C>& a, std::size_t lo, std::size_t hi, const double* r,
                                   double* z) const {
  if (preconditioner_ == Preconditioner::jacobi) {
    for (std::size_t k = lo * C; k < hi * C; ++k) z[k] = r[k] / a.diag[k];
    return;
  }
  if (preconditioner_ == Preconditioner::diagonal_incomplete_cholesky)
    triangular_solves<C, true>(a, l_vals_.data(), l_inv_diag_.data(), lower_begin_.data(), lower_end_.data(), upper_end_.data(),
                               lo, hi, r, z);
  else
    triangular_solves<C, false>(a, l_vals_.data(), l_inv_diag_.data(), lower_begin_.data(), lower_end_.data(), upper_end_.data(),
                                lo, hi, r, z);
}

// Conjugate gradients, the C components in lock-step (their matrices share the off-diagonal part),
// each with its own step lengths; a component whose residual has reached the tolerance stops moving.
template <int C>
LinearSolveResult LinearSolver<C>::solve(const ComponentMatrix<C>& a, const double* b, double* x,
                                         const LinearSolverSettings& settings) {
  const std::size_t rows = a.rows, n = rows * C;
  const int threads = omp_get_max_threads();
  preconditioner_ = settings.preconditioner;
  r_.resize(n), z_.resize(n), p_.resize(n), ap_.resize(n);
  partials_.assign(2 * static_cast<std::size_t>(threads) * kSlot, 0.0);
  // Each thread's rows carry the same number of entries (+1 for the diagonal): the work of the
  // product and of the triangular solves is per entry, and free-surface rows have fewer.
  bounds_.assign(threads + 1, rows);
  bounds_[0] = 0;
  {
    std::size_t total = 0;
    for (std::size_t i = 0; i < rows; ++i) total += a.row_end[i] - a.row_start[i] + 1;
    std::size_t seen = 0;
    int next = 1;
    for (std::size_t i = 0; i < rows && next < threads; ++i) {
      seen += a.row_end[i] - a.row_start[i] + 1;
      while (next < threads && seen * threads >= total * next) bounds_[next++] = i + 1;
    }
  }
  if (preconditioner_ != Preconditioner::jacobi) {
    if (preconditioner_ == Preconditioner::incomplete_cholesky) l_vals_.resize(a.cols.size() * C);
    l_inv_diag_.resize(n);
    lower_begin_.resize(rows), lower_end_.resize(rows), upper_end_.resize(rows), upper_fill_.resize(rows);
    marks_.resize(threads);
  }
  double* r = r_.data();
  double* z = z_.data();
  double* p = p_.data();
  double* ap = ap_.data();
  LinearSolveResult result;
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const std::size_t lo = bounds_[t], hi = bounds_[t + 1];
    // Slot 0 and slot 1 alternate, so a thread may write the next sums while another still reads.
    auto slot = [&](int s, int thread) { return partials_.data() + (static_cast<std::size_t>(s) * threads + thread) * kSlot; };
    // Every thread adds the threads' partial sums in thread order: all get the same bits.
    auto reduce = [&](int s, int count, double* out) {
      for (int k = 0; k < count; ++k) out[k] = 0;
      for (int u = 0; u < threads; ++u)
        for (int k = 0; k < count; ++k) out[k] += slot(s, u)[k];
    };
    auto multiply = [&](const double* v, double* y, std::size_t i) {
      double g[C];
      gather<C>(a.cols.data(), a.row_start[i], a.row_end[i], [&](std::uint32_t q, int) { return a.vals[q]; }, v, g);
      for (int c = 0; c < C; ++c) y[i * C + c] = a.diag[i * C + c] * v[i * C + c] + g[c];
    };
    if (preconditioner_ == Preconditioner::incomplete_cholesky) factor(a, lo, hi, t);
    if (preconditioner_ == Preconditioner::diagonal_incomplete_cholesky) factor_diagonal(a, lo, hi);
    for (std::size_t i = lo; i < hi; ++i) {
      multiply(x, ap, i);
      for (int c = 0; c < C; ++c) r[i * C + c] = b[i * C + c] - ap[i * C + c];
    }
    precondition(a, lo, hi, r, z);
    {
      // Sums in locals: the compiler cannot keep a sum through a store into the slot in a register.
      double bb[C] = {}, rz0[C] = {}, rr0[C] = {};
      for (std::size_t i = lo; i < hi; ++i)
        for (int c = 0; c < C; ++c) {
          const std::size_t k = i * C + c;
          p[k] = z[k];
          bb[c] += b[k] * b[k], rz0[c] += r[k] * z[k], rr0[c] += r[k] * r[k];
        }
      double* mine = slot(0, t);
      for (int c = 0; c < C; ++c) mine[c] = bb[c], mine[C + c] = rz0[c], mine[2 * C + c] = rr0[c];
    }
#pragma omp barrier
    double sums[3 * C];
    reduce(0, 3 * C, sums);
    double b_norm2 = 0, rz[C], rr[C];
    for (int c = 0; c < C; ++c) b_norm2 += sums[c], rz[c] = sums[C + c], rr[c] = sums[2 * C + c];
    const double stop2 = settings.tolerance * settings.tolerance * b_norm2;
    int iterations = 0;
    bool converged = false;
    for (;;) {
      bool active[C], any = false;
      for (int c = 0; c < C; ++c) any |= (active[c] = rr[c] > stop2);
      if (!any) {
        converged = true;
        break;
      }
      if (iterations == settings.max_iterations) break;
      ++iterations;
      // ap = A p and p·ap.
      {
        double pap_own[C] = {};
        for (std::size_t i = lo; i < hi; ++i) {
          multiply(p, ap, i);
          for (int c = 0; c < C; ++c) pap_own[c] += p[i * C + c] * ap[i * C + c];
        }
        double* mine = slot(1, t);
        for (int c = 0; c < C; ++c) mine[c] = pap_own[c];
      }
#pragma omp barrier
      double pap[C];
      reduce(1, C, pap);
      double alpha[C];
      for (int c = 0; c < C; ++c) alpha[c] = active[c] && pap[c] > 0 ? rz[c] / pap[c] : 0;
      for (std::size_t i = lo; i < hi; ++i)
        for (int c = 0; c < C; ++c) x[i * C + c] += alpha[c] * p[i * C + c], r[i * C + c] -= alpha[c] * ap[i * C + c];
      precondition(a, lo, hi, r, z);
      {
        double rz_own[C] = {}, rr_own[C] = {};
        for (std::size_t i = lo; i < hi; ++i)
          for (int c = 0; c < C; ++c) rz_own[c] += r[i * C + c] * z[i * C + c], rr_own[c] += r[i * C + c] * r[i * C + c];
        double* mine = slot(0, t);
        for (int c = 0; c < C; ++c) mine[c] = rz_own[c], mine[C + c] = rr_own[c];
      }
#pragma omp barrier
      double next[2 * C];
      reduce(0, 2 * C, next);
      double beta[C];
      for (int c = 0; c < C; ++c) {
        beta[c] = active[c] && rz[c] > 0 ? next[c] / rz[c] : 0;
        rz[c] = next[c], rr[c] = next[C + c];
      }
      for (std::size_t i = lo; i < hi; ++i)
        for (int c = 0; c < C; ++c)
          if (active[c]) p[i * C + c] = z[i * C + c] + beta[c] * p[i * C + c];
      // The next product reads every thread's p.
#pragma omp barrier
    }
    if (t == 0) result.iterations = iterations, result.converged = converged;
  }
  return result;
}

template class LinearSolver<1>;
template class LinearSolver<2>;
template class LinearSolver<3>;

}  // namespace cf
