// Per-thread accumulation slabs for symmetric pair loops (SPH, DEM). Shared by the methods so that
// neither keeps a copy.
#pragma once

#include <omp.h>

#include <algorithm>
#include <array>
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
    if (ranges_.size() != static_cast<std::size_t>(threads_) || !ranged_) ranges_.assign(threads_, {0, n});
  }
  // The rows each thread writes, [lo, hi) per thread, when a loop knows them (a pair loop whose
  // threads own contiguous particles, and whose partners lie close in index): then a thread zeroes
  // only its rows, and a row is summed over the threads that write it. Kept until reset_ranges().
  void set_ranges(std::vector<std::array<std::size_t, 2>> ranges) { ranges_ = std::move(ranges), ranged_ = true; }
  void reset_ranges() { ranged_ = false; }
  double* slab() { return data_.data() + static_cast<std::size_t>(omp_get_thread_num()) * n_ * width_; }
  // Inside a parallel region: zero this thread's slab (its rows).
  void clear_own() {
    const auto& r = ranges_[omp_get_thread_num()];
    std::fill(slab() + r[0] * width_, slab() + r[1] * width_, 0.0);
  }
  double sum(std::size_t i, int k) const {
    double s = 0;
    for (int t = 0; t < threads_; ++t)
      if (covers(t, i)) s += data_[(static_cast<std::size_t>(t) * n_ + i) * width_ + k];
    return s;
  }
  // After the pair loop: adds the rows of particle i of the threads that wrote it into the first
  // one's, in thread order, and returns that row (sum() of each component, without re-adding later).
  const double* fold(std::size_t i) {
    int first = 0;
    while (first < threads_ - 1 && !covers(first, i)) ++first;
    double* row = data_.data() + (static_cast<std::size_t>(first) * n_ + i) * width_;
    for (int t = first + 1; t < threads_; ++t)
      if (covers(t, i))
        for (int k = 0; k < width_; ++k) row[k] += data_[(static_cast<std::size_t>(t) * n_ + i) * width_ + k];
    return row;
  }
  // The row fold() left for particle i.
  const double* fold_row(std::size_t i) const {
    int first = 0;
    while (first < threads_ - 1 && !covers(first, i)) ++first;
    return data_.data() + (static_cast<std::size_t>(first) * n_ + i) * width_;
  }
  std::size_t bytes() const { return data_.capacity() * sizeof(double); }

 private:
  bool covers(int t, std::size_t i) const { return ranges_[t][0] <= i && i < ranges_[t][1]; }

  std::vector<double> data_;
  std::vector<std::array<std::size_t, 2>> ranges_;
  bool ranged_ = false;
  std::size_t n_ = 0;
  int width_ = 0, threads_ = 1;
};

}  // namespace cf
