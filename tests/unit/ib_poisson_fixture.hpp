// Shared by the Poisson solvers' tests (ib_poisson_test, ib_fft_poisson_test): the discrete
// operator applied to a field whose ghosts are filled, and the largest difference of two fields.
#pragma once

#include <algorithm>
#include <cmath>

#include "grid.hpp"

namespace fish::ib::test {

// b = L_h q on the cells: the (2 D + 1)-point second difference over h^2, q's ghosts as they are.
template <int D>
Field laplacian(const Grid<D>& g, const Field& q) {
  Field b(g.size, 0.0);
  for_each_cell(g, [&](const Cell<D>&, std::size_t k) {
    double lap = -2 * D * q[k];
    for (int d = 0; d < D; ++d) lap += q[k + g.stride[d]] + q[k - g.stride[d]];
    b[k] = lap / (g.h * g.h);
  });
  return b;
}

// max |a - b| over the cells (ghosts left out).
template <int D>
double max_difference(const Grid<D>& g, const Field& a, const Field& b) {
  double e = 0;
  for_each_cell(g, [&](const Cell<D>&, std::size_t k) { e = std::max(e, std::abs(a[k] - b[k])); });
  return e;
}

}  // namespace fish::ib::test
