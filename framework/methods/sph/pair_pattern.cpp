#include "methods/sph/pair_pattern.hpp"

#include <algorithm>
#include <utility>

namespace cf {

template <int C>
void build_pair_pattern(const NeighborSearch& search, std::size_t n_fluid, ComponentMatrix<C>& matrix, PairPattern& pattern) {
  const std::uint32_t* list0 = search.begin(0);
  std::vector<std::uint32_t>& row_start = matrix.row_start;
  row_start.assign(n_fluid + 1, 0);
  for (std::size_t i = 0; i < n_fluid; ++i)
    for (const std::uint32_t* it = search.begin(i); it != search.end(i); ++it)
      if (*it < n_fluid) ++row_start[i + 1], ++row_start[*it + 1];
  for (std::size_t i = 0; i < n_fluid; ++i) row_start[i + 1] += row_start[i];
  pattern.cols.resize(row_start[n_fluid]);
  pattern.entry.resize(row_start[n_fluid]);
  std::vector<std::uint32_t> fill(row_start.begin(), row_start.end() - 1);
  for (std::size_t i = 0; i < n_fluid; ++i)
    for (const std::uint32_t* it = search.begin(i); it != search.end(i); ++it) {
      const std::uint32_t j = *it, e = static_cast<std::uint32_t>(it - list0);
      if (j >= n_fluid) continue;
      pattern.cols[fill[i]] = j, pattern.entry[fill[i]++] = e;
      pattern.cols[fill[j]] = static_cast<std::uint32_t>(i), pattern.entry[fill[j]++] = e;
    }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> row;
  for (std::size_t i = 0; i < n_fluid; ++i) {
    row.clear();
    for (std::uint32_t q = row_start[i]; q < row_start[i + 1]; ++q) row.emplace_back(pattern.cols[q], pattern.entry[q]);
    std::sort(row.begin(), row.end());
    for (std::size_t k = 0; k < row.size(); ++k)
      pattern.cols[row_start[i] + k] = row[k].first, pattern.entry[row_start[i] + k] = row[k].second;
  }
  matrix.rows = n_fluid;
  matrix.row_end.resize(n_fluid);
  matrix.cols.resize(pattern.cols.size());
  matrix.vals.resize(pattern.cols.size());
  pattern.builds = search.builds();
}

template void build_pair_pattern<1>(const NeighborSearch&, std::size_t, ComponentMatrix<1>&, PairPattern&);
template void build_pair_pattern<2>(const NeighborSearch&, std::size_t, ComponentMatrix<2>&, PairPattern&);
template void build_pair_pattern<3>(const NeighborSearch&, std::size_t, ComponentMatrix<3>&, PairPattern&);

}  // namespace cf
