// Benchmark (not a test): the linear-solver component alone, on 1 and 2 threads, on a matrix of the
// shape of the SPH viscous operator (a 60 x 40 lattice, 20 neighbours a row, mass 1e-3 against
// weights up to 10, 2 components): 300 block-IC(0) solves from zero to 1e-6, twice per thread count.
// Prints the time, the CG iterations and the time per iteration: the per-iteration speed-up of 2
// threads, and the extra iterations of 2 IC blocks.
//
// From the repository root (one line):
//   g++ -O2 -fopenmp -std=c++20 -Iframework bench/linear_solver_scaling.cpp framework/solvers/linear_solver.cpp
//   -o build/linear_solver_scaling && build/linear_solver_scaling
#include <omp.h>
#include <cstdio>
#include <random>
#include <algorithm>
#include "solvers/linear_solver.hpp"
using namespace cf;
int main() {
  const int nx = 60, ny = 40, C = 2, R = 3;  // neighbours: offsets with dx² + dy² <= 6
  std::mt19937 rng(7); std::uniform_real_distribution<double> w(0.1, 10);
  const int n = nx * ny;
  std::vector<std::vector<std::pair<uint32_t,double>>> rows(n);
  for (int y = 0; y < ny; ++y) for (int x = 0; x < nx; ++x) for (int dy = -R; dy <= R; ++dy) for (int dx = -R; dx <= R; ++dx) {
    if (dx*dx + dy*dy > 6 || (dy < 0) || (dy == 0 && dx <= 0)) continue;
    int x2 = x + dx, y2 = y + dy; if (x2 < 0 || x2 >= nx || y2 >= ny) continue;
    double v = w(rng); int i = y*nx+x, j = y2*nx+x2; rows[i].push_back({(uint32_t)j, -v}); rows[j].push_back({(uint32_t)i, -v}); }
  ComponentMatrix<C> a; a.rows = n; a.diag.assign(n*C, 1e-3);
  for (int i = 0; i < n; ++i) { std::sort(rows[i].begin(), rows[i].end()); a.row_start.push_back(a.cols.size());
    for (auto [j, v] : rows[i]) { a.cols.push_back(j); a.vals.push_back(v); for (int c = 0; c < C; ++c) a.diag[i*C+c] -= v; }
    a.row_end.push_back(a.cols.size()); }
  a.row_start.push_back(a.cols.size());
  std::vector<double> b(n*C); for (auto& v : b) v = w(rng);
  for (int threads : {1, 2, 1, 2}) {
    omp_set_num_threads(threads); LinearSolver<C> s; int its = 0;
    double t0 = omp_get_wtime();
    for (int k = 0; k < 300; ++k) { std::vector<double> x(n*C, 0.0); its += s.solve(a, b.data(), x.data(), {1e-6, 5000, Preconditioner::incomplete_cholesky}).iterations; }
    double t1 = omp_get_wtime();
    printf("threads %d: %.3f s, %d iterations, %.1f us/iteration\n", threads, t1 - t0, its, 1e6 * (t1 - t0) / its);
  }
}
