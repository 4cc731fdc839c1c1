// Per-thread accumulation slabs for symmetric pair loops (SPH, DEM). Shared by the methods so that
// neither keeps a copy.
#pragma once

#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace cf {

// Symmetric pair loops visit each pair once (half neighbour list) and add its result to both
// particles. Each thread adds into its own slab; sum() adds the slabs in thread order, so a run
// with a fixed thread count is bit-reproducible.
class PairSlabs {
 public:
  void prepare(std::size_t n, int width) {
    threads_ = omp_get_max_threads();
    n_ = n, width_ = width;
    // Each thread zeroes its own slab (clear_own): here only the size is set.
    data_.resize(static_cast<std::size_t>(threads_) * n * width);
  }
  double* slab() { return data_.data() + static_cast<std::size_t>(omp_get_thread_num()) * n_ * width_; }
  // Inside a parallel region: zero this thread's slab.
  void clear_own() { std::fill_n(slab(), n_ * width_, 0.0); }
  double sum(std::size_t i, int k) const {
    double s = 0;
    for (int t = 0; t < threads_; ++t) s += data_[(static_cast<std::size_t>(t) * n_ + i) * width_ + k];
    return s;
  }
  // After the pair loop: adds the other threads' rows of particle i into thread 0's slab, in
  // thread order, and returns that row (sum() of each component, without re-adding later).
  double* fold(std::size_t i) {
    double* row = data_.data() + i * width_;
    for (int t = 1; t < threads_; ++t)
      for (int k = 0; k < width_; ++k) row[k] += data_[(static_cast<std::size_t>(t) * n_ + i) * width_ + k];
    return row;
  }
  // The row fold() left for particle i.
  const double* fold_row(std::size_t i) const { return data_.data() + i * width_; }
  std::size_t bytes() const { return data_.capacity() * sizeof(double); }

 private:
  std::vector<double> data_;
  std::size_t n_ = 0;
  int width_ = 0, threads_ = 1;
};

}  // namespace cf
