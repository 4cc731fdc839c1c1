// The sparsity of an SPH operator over the fluid's pairs (the implicit viscosity's and the implicit
// pressure's matrices): built once per neighbour list, kept while the list is.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "neighbors/neighbor_search.hpp"
#include "solvers/linear_solver.hpp"

namespace cf {

// Per matrix entry, its column and the entry of the half neighbour list it comes from; `builds` is
// the list's build count it was made for.
struct PairPattern {
  std::vector<std::uint32_t> cols, entry;
  std::size_t builds = 0;
  bool current(const NeighborSearch& search, std::size_t rows, std::size_t matrix_rows) const {
    return builds == search.builds() && matrix_rows == rows;
  }
  std::size_t bytes() const { return (cols.capacity() + entry.capacity()) * sizeof(std::uint32_t); }
};

// The rows of every fluid pair the list holds, both ways (the half list holds each pair once, in
// the row of its lower index), columns ascending (the incomplete factorisation reads a row's lower
// triangle); sizes the matrix's rows, row ends, columns and values for them.
template <int C>
void build_pair_pattern(const NeighborSearch& search, std::size_t n_fluid, ComponentMatrix<C>& matrix, PairPattern& pattern);

}  // namespace cf
