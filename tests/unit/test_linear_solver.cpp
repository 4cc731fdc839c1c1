// The linear-solver component: conjugate gradients with Jacobi and block IC(0) preconditioning on
// a matrix of the shape of the SPH viscous operator (M + Δt L, L a weighted graph Laplacian, the
// diagonal differing per component), against a dense Cholesky solve of the same systems.
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "solvers/linear_solver.hpp"

namespace cf {
namespace {

constexpr int C = 2;

// A 2D lattice of nx × ny rows, each coupled to its 8 neighbours with random weights w > 0:
// off-diagonal −w, diagonal m + Σ w (+ a drag on component 1 along the lattice's bottom row).
ComponentMatrix<C> lattice_operator(int nx, int ny, double mass, std::mt19937& rng) {
  std::uniform_real_distribution<double> weight(0.1, 10);
  const int n = nx * ny;
  std::vector<std::vector<std::pair<std::uint32_t, double>>> rows(n);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x)
      for (int dy = 0; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dy == 0 && dx <= 0) continue;
          const int x2 = x + dx, y2 = y + dy;
          if (x2 < 0 || x2 >= nx || y2 >= ny) continue;
          const double w = weight(rng);
          const int i = y * nx + x, j = y2 * nx + x2;
          rows[i].push_back({static_cast<std::uint32_t>(j), -w});
          rows[j].push_back({static_cast<std::uint32_t>(i), -w});
        }
  ComponentMatrix<C> a;
  a.rows = n;
  a.diag.assign(static_cast<std::size_t>(n) * C, mass);
  for (int i = 0; i < n; ++i) {
    std::sort(rows[i].begin(), rows[i].end());
    a.row_start.push_back(static_cast<std::uint32_t>(a.cols.size()));
    for (auto [j, v] : rows[i]) {
      a.cols.push_back(j), a.vals.push_back(v);
      for (int c = 0; c < C; ++c) a.diag[i * C + c] -= v;
    }
    a.row_end.push_back(static_cast<std::uint32_t>(a.cols.size()));
    if (i < nx) a.diag[i * C + 1] += 50;
  }
  a.row_start.push_back(static_cast<std::uint32_t>(a.cols.size()));
  return a;
}

Eigen::VectorXd dense_solve(const ComponentMatrix<C>& a, const std::vector<double>& b, int c) {
  const int n = static_cast<int>(a.rows);
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd rhs(n);
  for (int i = 0; i < n; ++i) {
    m(i, i) = a.diag[i * C + c];
    for (std::uint32_t q = a.row_start[i]; q < a.row_end[i]; ++q) m(i, a.cols[q]) = a.vals[q];
    rhs[i] = b[i * C + c];
  }
  return m.llt().solve(rhs);
}

struct Case {
  ComponentMatrix<C> a;
  std::vector<double> b;
};

Case make_case(double mass) {
  std::mt19937 rng(7);
  Case k{lattice_operator(30, 20, mass, rng), {}};
  std::normal_distribution<double> normal;
  for (std::size_t i = 0; i < k.a.rows * C; ++i) k.b.push_back(normal(rng));
  return k;
}

// Relative error of x against the dense solution, worst component.
double error_vs_dense(const Case& k, const std::vector<double>& x) {
  double worst = 0;
  for (int c = 0; c < C; ++c) {
    const Eigen::VectorXd exact = dense_solve(k.a, k.b, c);
    double e2 = 0;
    for (std::size_t i = 0; i < k.a.rows; ++i) e2 += std::pow(x[i * C + c] - exact[i], 2);
    worst = std::max(worst, std::sqrt(e2) / exact.norm());
  }
  return worst;
}

class LinearSolverTest : public ::testing::TestWithParam<Preconditioner> {};

// Stiff (mass 1e-3 against weights up to 10: condition ~1e5) and mild systems, from a zero guess:
// both preconditioners converge to the dense solution within 1e-5 (tolerance 1e-8 on |r| / |b|).
TEST_P(LinearSolverTest, ReachesTheDenseSolution) {
  for (double mass : {1e-3, 1.0, 100.0}) {
    Case k = make_case(mass);
    std::vector<double> x(k.b.size(), 0.0);
    LinearSolver<C> solver;
    const LinearSolveResult r = solver.solve(k.a, k.b.data(), x.data(), {1e-8, 5000, GetParam()});
    EXPECT_TRUE(r.converged) << "mass " << mass;
    EXPECT_LT(error_vs_dense(k, x), 1e-5) << "mass " << mass << ", " << r.iterations << " iterations";
  }
}

INSTANTIATE_TEST_SUITE_P(Preconditioners, LinearSolverTest,
                         ::testing::Values(Preconditioner::jacobi, Preconditioner::incomplete_cholesky),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(LinearSolver, IncompleteCholeskyTakesFewerIterationsThanJacobi) {
  Case k = make_case(1e-3);
  int iterations[2];
  for (Preconditioner p : {Preconditioner::jacobi, Preconditioner::incomplete_cholesky}) {
    std::vector<double> x(k.b.size(), 0.0);
    LinearSolver<C> solver;
    iterations[static_cast<int>(p)] = solver.solve(k.a, k.b.data(), x.data(), {1e-8, 5000, p}).iterations;
  }
  EXPECT_LT(2 * iterations[1], iterations[0]) << "jacobi " << iterations[0] << ", ic " << iterations[1];
}

// The exact answer as the guess: no iteration. Half an iterate's way there: fewer than from zero.
TEST(LinearSolver, WarmStartsCountOnlyTheRemainingWork) {
  Case k = make_case(1.0);
  const LinearSolverSettings s{1e-8, 5000, Preconditioner::incomplete_cholesky};
  std::vector<double> x(k.b.size(), 0.0);
  LinearSolver<C> solver;
  const int cold = solver.solve(k.a, k.b.data(), x.data(), s).iterations;
  EXPECT_EQ(solver.solve(k.a, k.b.data(), x.data(), s).iterations, 0);
  for (double& v : x) v *= 0.999;
  const int warm = solver.solve(k.a, k.b.data(), x.data(), s).iterations;
  EXPECT_GT(warm, 0);
  EXPECT_LT(warm, cold);
}

TEST(LinearSolver, UnconvergedWithinMaxIterationsIsReported) {
  Case k = make_case(1e-3);
  std::vector<double> x(k.b.size(), 0.0);
  LinearSolver<C> solver;
  const LinearSolveResult r = solver.solve(k.a, k.b.data(), x.data(), {1e-12, 3, Preconditioner::jacobi});
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 3);
}

// For a fixed thread count the solve is bit-reproducible; two threads (two IC blocks) give another
// iterate, within the tolerance of the one-thread answer.
TEST(LinearSolver, BitReproducibleForAThreadCount) {
  Case k = make_case(1e-3);
  const LinearSolverSettings s{1e-10, 5000, Preconditioner::incomplete_cholesky};
  const int before = omp_get_max_threads();
  std::vector<std::vector<double>> answers;
  for (int threads : {1, 2, 2}) {
    omp_set_num_threads(threads);
    std::vector<double> x(k.b.size(), 0.0);
    LinearSolver<C> solver;
    EXPECT_TRUE(solver.solve(k.a, k.b.data(), x.data(), s).converged);
    answers.push_back(x);
  }
  omp_set_num_threads(before);
  EXPECT_EQ(answers[1], answers[2]);
  EXPECT_LT(error_vs_dense(k, answers[1]), 1e-7);
  EXPECT_LT(error_vs_dense(k, answers[0]), 1e-7);
}

}  // namespace
}  // namespace cf
