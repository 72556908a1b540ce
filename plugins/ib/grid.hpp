// The uniform Cartesian grid of the ib backend, one code for 2D and 3D (D a template parameter):
// n[d] cells of side h from origin, G ghost layers around, and fields on it stored flat with the
// ghosts. A staggered (MAC) velocity keeps component d on the faces at the low side of each cell
// in direction d (cell i's face at x_d = origin_d + i h); scalars (pressure) at cell centres.
#pragma once

#include <omp.h>
#include <sys/mman.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

namespace fish::ib {

// Loops over fewer cells (or samples) than this run on one thread: a parallel region's start and
// end barriers cost more than such a loop gains (a few microseconds a region). Every loop gives
// the same bits on any number of threads, so this changes only the time.
inline constexpr std::size_t parallel_min_cells = 16384;

// Runs region() as an OpenMP parallel region where `shared` and more than one thread may run,
// else once on this thread. Its loops are orphaned worksharing constructs (`#pragma omp for`,
// `nowait` where the region's end is their barrier): alone on this thread they bind to a team of
// one and cost nanoseconds, where entering a region costs a system call even for a team of one
// or under a false `if` clause (libgomp wakes the team's futex at the end: 1.2 us a region on
// this machine, 3.0 us with two threads, against 0.01 us for the branch; a 2D step with the
// multigrid entered about 430, a third of the cylinder-wake example's time on one thread). Called
// inside a region (not done today) it keeps a nested region's meaning, a team of one.
template <class F>
void parallel_region(bool shared, F&& region) {
  if (omp_in_parallel()) {
#pragma omp parallel num_threads(1)
    region();
  } else if (shared && omp_get_max_threads() > 1) {
#pragma omp parallel
    region();
  } else {
    region();
  }
}

template <int D>
using Cell = std::array<int, D>;

// The memory of the grid's arrays: an array of 2 MiB or more starts on a 2 MiB boundary and its
// whole 2 MiB pages are advised to the kernel as transparent huge pages (madvise; a no-op where
// they are off); the partial page at its end keeps ordinary pages, so no memory is added (the
// alignment's slack before it is address space only, never touched). Touching a 3D field page by
// page costs a fault each 4 KiB, on a virtual machine several microseconds. Only where the
// memory comes from changes, not any value.
template <class T>
struct FieldAllocator {
  using value_type = T;
  static constexpr std::size_t huge_page = std::size_t{2} << 20;
  FieldAllocator() = default;
  template <class U>
  FieldAllocator(const FieldAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    if (n > std::allocator_traits<std::allocator<T>>::max_size(std::allocator<T>{})) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < huge_page) return std::allocator<T>{}.allocate(n);
    void* p = nullptr;
    if (::posix_memalign(&p, huge_page, bytes) != 0) throw std::bad_alloc();
    ::madvise(p, bytes / huge_page * huge_page, MADV_HUGEPAGE);  // advice: its failure leaves ordinary pages
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < huge_page) return std::allocator<T>{}.deallocate(p, n);
    std::free(p);
  }
  template <class U>
  bool operator==(const FieldAllocator<U>&) const noexcept { return true; }
};
// A field's samples (and any other array of a grid's size).
using Field = std::vector<double, FieldAllocator<double>>;
template <class T>
using FieldOf = std::vector<T, FieldAllocator<T>>;

// A cell index from a whole number of cells v (a floor or a ceil of a position over h), held
// within +-2^30 so that a position far off the grid (a body placed 2e9 m away, a stray vertex)
// converts without overflowing an int; NaN gives the low end. Callers clamp to the grid after.
inline int cell_index(double v) {
  constexpr double big = 1 << 30;
  return static_cast<int>(v > -big ? (v < big ? v : big) : -big);
}

template <int D>
struct Grid {
  static constexpr int ghosts = 2;
  Cell<D> n{};                        // cells along each axis
  double h = 1;                       // cell side, m
  std::array<double, D> origin{};     // the low corner of cell 0, m
  std::array<std::ptrdiff_t, D> stride{};
  std::size_t size = 0;               // samples with the ghosts

  Grid() = default;
  Grid(Cell<D> cells, double spacing, std::array<double, D> low = {}) : n(cells), h(spacing), origin(low) {
    std::ptrdiff_t s = 1;
    for (int d = 0; d < D; ++d) stride[d] = s, s *= n[d] + 2 * ghosts;
    size = static_cast<std::size_t>(s);
  }
  // Flat index of cell c (each c[d] in [-ghosts, n[d] + ghosts)).
  std::size_t at(const Cell<D>& c) const {
    std::ptrdiff_t k = 0;
    for (int d = 0; d < D; ++d) k += (c[d] + ghosts) * stride[d];
    return static_cast<std::size_t>(k);
  }
  // The interior as rows along axis 0: their count, and the flat index of row r's first cell
  // (r = j + n[1] k for the row of cells (., j, k)).
  int rows() const { return D == 2 ? n[1] : n[1] * n[D - 1]; }
  std::size_t row_start(int r) const {
    Cell<D> c{};
    c[1] = r % n[1];
    if constexpr (D == 3) c[2] = r / n[1];
    return at(c);
  }
  std::size_t cells() const {
    std::size_t k = 1;
    for (int d = 0; d < D; ++d) k *= static_cast<std::size_t>(n[d]);
    return k;
  }
};

// Calls f(c, flat index) for every interior cell, the last axis outermost.
template <int D, class F>
void for_each_cell(const Grid<D>& g, F&& f) {
  if constexpr (D == 2) {
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) f(Cell<2>{i, j}, g.at({i, j}));
  } else {
    for (int k = 0; k < g.n[2]; ++k)
      for (int j = 0; j < g.n[1]; ++j)
        for (int i = 0; i < g.n[0]; ++i) f(Cell<3>{i, j, k}, g.at({i, j, k}));
  }
}

// A scalar per cell (with ghosts).
template <int D>
struct Scalar {
  Field v;
  explicit Scalar(const Grid<D>& g, double value = 0) : v(g.size, value) {}
  double& operator[](std::size_t k) { return v[k]; }
  double operator[](std::size_t k) const { return v[k]; }
};

// A staggered vector: component d on the low faces in direction d.
template <int D>
struct Staggered {
  std::array<Field, D> u;
  explicit Staggered(const Grid<D>& g) {
    for (auto& c : u) c.assign(g.size, 0.0);
  }
};

// Calls f(c, flat index) for every cell of the grid with its ghosts.
template <int D, class F>
void for_each_sample(const Grid<D>& g, F&& f) {
  const int G = Grid<D>::ghosts;
  if constexpr (D == 2) {
    for (int j = -G; j < g.n[1] + G; ++j)
      for (int i = -G; i < g.n[0] + G; ++i) f(Cell<2>{i, j}, g.at({i, j}));
  } else {
    for (int k = -G; k < g.n[2] + G; ++k)
      for (int j = -G; j < g.n[1] + G; ++j)
        for (int i = -G; i < g.n[0] + G; ++i) f(Cell<3>{i, j, k}, g.at({i, j, k}));
  }
}

// The same over the interior, the rows of the outermost axis shared among OpenMP threads: f may
// write only to its own cell's samples.
template <int D, class F>
void parallel_cells(const Grid<D>& g, F&& f) {
  if constexpr (D == 2) {
    parallel_region(g.cells() >= parallel_min_cells, [&] {
#pragma omp for schedule(static) nowait
      for (int j = 0; j < g.n[1]; ++j)
        for (int i = 0; i < g.n[0]; ++i) f(Cell<2>{i, j}, g.at({i, j}));
    });
  } else {
    parallel_region(g.cells() >= parallel_min_cells, [&] {
#pragma omp for schedule(static) nowait
      for (int k = 0; k < g.n[2]; ++k)
        for (int j = 0; j < g.n[1]; ++j)
          for (int i = 0; i < g.n[0]; ++i) f(Cell<3>{i, j, k}, g.at({i, j, k}));
    });
  }
}

// A reduction over the interior that gives the same bits for any number of threads: each row of
// the outermost axis is reduced in order by one thread, then the rows in order. combine(a, b) is
// + or max; f(c, k) returns the cell's term.
template <int D, class F, class Combine>
double parallel_reduce(const Grid<D>& g, double identity, Combine combine, F&& f) {
  const int rows = g.n[D - 1];
  std::vector<double> partial(static_cast<std::size_t>(rows), identity);
  parallel_region(g.cells() >= parallel_min_cells, [&] {
#pragma omp for schedule(static) nowait
    for (int r = 0; r < rows; ++r) {
      double acc = identity;
      if constexpr (D == 2) {
        for (int i = 0; i < g.n[0]; ++i) acc = combine(acc, f(Cell<2>{i, r}, g.at({i, r})));
      } else {
        for (int j = 0; j < g.n[1]; ++j)
          for (int i = 0; i < g.n[0]; ++i) acc = combine(acc, f(Cell<3>{i, j, r}, g.at({i, j, r})));
      }
      partial[static_cast<std::size_t>(r)] = acc;
    }
  });
  double total = identity;
  for (double p : partial) total = combine(total, p);
  return total;
}

template <int D, class F>
double parallel_sum(const Grid<D>& g, F&& f) {
  return parallel_reduce(g, 0.0, [](double a, double b) { return a + b; }, f);
}

template <int D, class F>
double parallel_max(const Grid<D>& g, F&& f) {
  return parallel_reduce(g, -HUGE_VAL, [](double a, double b) { return a > b ? a : b; }, f);
}

// Calls f(c) for every cell c with lo <= c <= hi on each axis (inclusive; axis 0 fastest):
// a box of cells, which may reach past the grid (f checks what it needs).
template <int D, class F>
void for_each_in_box(const Cell<D>& lo, const Cell<D>& hi, F&& f) {
  for (int d = 0; d < D; ++d)
    if (hi[d] < lo[d]) return;
  Cell<D> c = lo;
  while (true) {
    f(static_cast<const Cell<D>&>(c));
    int d = 0;
    for (; d < D; ++d) {
      if (++c[d] <= hi[d]) break;
      c[d] = lo[d];
    }
    if (d == D) break;
  }
}

// Calls f(c, flat index) for every sample (ghosts included) whose coordinate on axis a is m.
template <int D, class F>
void for_each_in_slab(const Grid<D>& g, int a, int m, F&& f) {
  const int G = Grid<D>::ghosts;
  Cell<D> c;
  for (int d = 0; d < D; ++d) c[d] = d == a ? m : -G;
  while (true) {
    f(c, g.at(c));
    int d = 0;
    for (; d < D; ++d) {
      if (d == a) continue;
      if (++c[d] < g.n[d] + G) break;
      c[d] = -G;
    }
    if (d == D) break;
  }
}

}  // namespace fish::ib
