#include "poisson.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace fish::ib {

namespace {
// Over-relaxed red-black Gauss-Seidel (Yavneh, SIAM J. Sci. Comput. 17 (1996) 180): omega
// chosen by measurement on the 2D and 3D benchmarks (V-cycles per step, 2D: 8.1 at 1, 6.5 at
// 1.1, 6.2 at 1.15, 8.1 at 1.3; 3D: 9.6 at 1, 7.7 at 1.15, 7.1 at 1.25, 7.25 at 1.35).
template <int D>
constexpr double omega = D == 2 ? 1.15 : 1.25;

// One colour's constant-coefficient update along a row in the split layout: the cells me[0 .. n),
// their x neighbours side[i] (right) and side[i - 1] (left), the neighbours along the other axes
// at me +- stride (up and down, the same half of the next rows). Its own function so that the
// pointers can be __restrict: the loop then runs on whole vectors.
template <int D, class T>
[[gnu::noinline]] void sweep_row(T* __restrict me, const T* __restrict side, const T* __restrict up1, const T* __restrict down1,
                                 const T* __restrict up2, const T* __restrict down2, const T* __restrict b, int n, T h2) {
  constexpr T w = static_cast<T>(omega<D>), per_neighbour = static_cast<T>(1.0 / (2 * D));
  for (int i = 0; i < n; ++i) {
    T sum = side[i] + side[i - 1];
    sum += up1[i] + down1[i];
    if constexpr (D == 3) sum += up2[i] + down2[i];
    me[i] += w * ((sum - h2 * b[i]) * per_neighbour - me[i]);
  }
}

// The residual b - L p along one half of a row, the same neighbours as sweep_row, in p's
// precision, stored in r's (without b: b = 0).
template <int D, bool with_b, class T, class Out>
[[gnu::noinline]] void residual_row(Out* __restrict r, const T* __restrict me, const T* __restrict side, const T* __restrict up1,
                                    const T* __restrict down1, const T* __restrict up2, const T* __restrict down2,
                                    const T* __restrict b, int n, T inv_h2) {
  for (int i = 0; i < n; ++i) {
    T lap = -2 * D * me[i];
    lap += side[i] + side[i - 1];
    lap += up1[i] + down1[i];
    if constexpr (D == 3) lap += up2[i] + down2[i];
    if constexpr (with_b) r[i] = static_cast<Out>(b[i] - lap * inv_h2);
    else r[i] = static_cast<Out>(-lap * inv_h2);
  }
}
}  // namespace

// Each padded row into the split layout (its even samples to the first half, its odd ones to the
// second: split) or back (!split): sample i of a half is sample 2 i (even) or 2 i + 1 (odd) of
// the usual row.
template <int D>
template <bool split, class In, class Out>
void Multigrid<D>::reorder(const Grid<D>& g, const In* in, Out* out) {
  const Split sp(g);
  const std::ptrdiff_t rows = static_cast<std::ptrdiff_t>(g.size / sp.row);
  constexpr std::size_t to = split ? 1 : 2, from = split ? 2 : 1;  // the strides written and read
  const std::size_t odd_to = split ? sp.half : 1, odd_from = split ? 1 : sp.half, odd = sp.row / 2;
  parallel_region(g.cells() >= parallel_min_cells, [&] {
#pragma omp for schedule(static) nowait
    for (std::ptrdiff_t row = 0; row < rows; ++row) {
      const In* a = in + static_cast<std::size_t>(row) * sp.row;
      Out* z = out + static_cast<std::size_t>(row) * sp.row;
      for (std::size_t i = 0; i < sp.half; ++i) z[to * i] = static_cast<Out>(a[from * i]);
      for (std::size_t i = 0; i < odd; ++i) z[odd_to + to * i] = static_cast<Out>(a[odd_from + from * i]);
    }
  });
}

// parallel_cells and parallel_reduce (the same rows to the same threads, the same order), each
// cell's split index found from its x without a division.
template <int D>
template <class F>
void Multigrid<D>::split_cells(const Grid<D>& g, F&& f) {
  const Split sp(g);
  parallel_cells(g, [&](const Cell<D>& c, std::size_t k) {
    const std::size_t x = static_cast<std::size_t>(c[0] + Grid<D>::ghosts);
    f(k, sp.at(x, k - x));
  });
}

template <int D>
template <class F, class Combine>
double Multigrid<D>::split_reduce(const Grid<D>& g, double identity, Combine combine, F&& f) {
  const Split sp(g);
  return parallel_reduce(g, identity, combine, [&](const Cell<D>& c, std::size_t k) {
    const std::size_t x = static_cast<std::size_t>(c[0] + Grid<D>::ghosts);
    return f(k, sp.at(x, k - x));
  });
}

template <int D>
template <class F>
double Multigrid<D>::split_sum(const Grid<D>& g, F&& f) {
  return split_reduce(g, 0.0, [](double a, double b) { return a + b; }, f);
}

template <int D>
template <class F>
double Multigrid<D>::split_max(const Grid<D>& g, F&& f) {
  return split_reduce(g, -HUGE_VAL, [](double a, double b) { return a > b ? a : b; }, f);
}

template <int D>
Multigrid<D>::Multigrid(const Grid<D>& g, std::array<bool, D> periodic, FixedEnds<D> fixed)
    : periodic_(periodic), fixed_(fixed), singular_(true), usual_shell_() {
  for (int d = 0; d < D; ++d) {
    if (periodic_[d] && (fixed_[d][0] || fixed_[d][1])) throw std::invalid_argument("Multigrid: a periodic axis has no fixed end");
    singular_ = singular_ && !fixed_[d][0] && !fixed_[d][1];
  }
  usual_shell_ = shell(g);
  Grid<D> level = g;
  while (true) {
    auto [pairs, groups] = grouped_shell(level);
    levels_.push_back({level, Fine(level.size, 0), Fine(level.size, 0), Fine(level.size, 0), std::move(pairs), std::move(groups), {}, {}, {}, {}, {}});
    if (!halves<D>(level.n)) break;
    Cell<D> n;
    for (int d = 0; d < D; ++d) n[d] = level.n[d] / 2;
    level = Grid<D>(n, 2 * level.h, level.origin);
  }
  x_.assign(g.size, 0.0);
  b_.assign(g.size, 0.0);
}

template <int D>
void Multigrid<D>::set_solid(const std::array<Field, D>* chi) {
  variable_ = chi != nullptr;
  if (!variable_) return;
  // Each level built in double and the usual layout, the coarse faces from the fine ones (the
  // finest read from chi), then copied into the split layout in the V-cycles' precision; the
  // finest grid's also in double, for the residual.
  const std::size_t count = levels_.size();
  usual_beta_.resize(count);
  const auto beta_at = [&](std::size_t i, int d, std::size_t k) { return i == 0 ? 1.0 - (*chi)[d][k] : usual_beta_[i][d][k]; };
  std::vector<char> regular;
  for (std::size_t i = 0; i < count; ++i) {
    Level& l = levels_[i];
    const Grid<D>& g = l.g;
    const Split sp(g);
    if (i > 0) {
      const Grid<D>& fine = levels_[i - 1].g;
      for (int d = 0; d < D; ++d) {
        Field& coarse_beta = usual_beta_[i][d];
        coarse_beta.assign(g.size, 1.0);
        // Each coarse face (the low face of a coarse cell along d, the high boundary's ghost cell
        // included): the mean of the 2^(D-1) fine faces it covers. Slabs of the last axis to the
        // threads.
        const int slabs = g.n[D - 1] + 1;
        parallel_region(g.cells() >= parallel_min_cells, [&] {
#pragma omp for schedule(static) nowait
          for (int m = 0; m < slabs; ++m) {
            Cell<D> lo, hi;
            for (int e = 0; e < D; ++e) lo[e] = 0, hi[e] = g.n[e];
            lo[D - 1] = hi[D - 1] = m;
            for_each_in_box<D>(lo, hi, [&](const Cell<D>& c) {
              double sum = 0;
              int faces = 0;
              for (int child = 0; child < (1 << D); ++child) {
                if ((child >> d) & 1) continue;
                Cell<D> f;
                for (int e = 0; e < D; ++e) f[e] = 2 * c[e] + ((child >> e) & 1);
                bool inside = true;
                for (int e = 0; e < D; ++e) inside = inside && f[e] < fine.n[e] + Grid<D>::ghosts;
                if (!inside) continue;
                sum += beta_at(i - 1, d, fine.at(f)), ++faces;
              }
              if (faces) coarse_beta[g.at(c)] = sum / faces;
            });
          }
        });
      }
    }
    // Per cell the sum of its faces' beta and whether every one is 1 (in parallel), then the
    // irregular cells listed per colour in cell order (one pass over the flags).
    usual_diag_.assign(g.size, 0.0);
    regular.assign(g.size, 1);
    parallel_cells(g, [&](const Cell<D>&, std::size_t k) {
      double sum = 0;
      bool all_open = true;
      for (int d = 0; d < D; ++d) {
        const double lo = beta_at(i, d, k), hi = beta_at(i, d, k + static_cast<std::size_t>(g.stride[d]));
        sum += lo + hi;
        all_open = all_open && lo == 1.0 && hi == 1.0;
      }
      usual_diag_[k] = sum;
      regular[k] = all_open;
    });
    for (auto& list : l.irregular) list.clear();
    for_each_cell(g, [&](const Cell<D>& c, std::size_t k) {
      if (regular[k]) return;
      int parity = 0;
      for (int d = 0; d < D; ++d) parity += c[d];
      l.irregular[static_cast<std::size_t>(parity & 1)].push_back(sp(k));
    });
    // Where each plane's cells start in the lists (they are in cell order, the last axis outermost).
    const int planes = g.n[D - 1];
    for (std::size_t colour = 0; colour < 2; ++colour) {
      std::vector<std::size_t>& starts = l.irregular_plane[colour];
      starts.assign(static_cast<std::size_t>(planes) + 1, 0);
      for (const std::size_t k : l.irregular[colour]) ++starts[static_cast<std::size_t>(k / static_cast<std::size_t>(g.stride[D - 1])) - Grid<D>::ghosts + 1];
      for (int m = 0; m < planes; ++m) starts[static_cast<std::size_t>(m) + 1] += starts[static_cast<std::size_t>(m)];
    }
    // One slot per irregular cell of either colour: a thread's red half-sweep and another's
    // black one run at once (smooth), so the colours must not share slots.
    l.update.resize(l.irregular[0].size() + l.irregular[1].size());
    // Into the split layout. A cell open in double stays open in single (a positive sum of beta
    // below float's range would round to a closed cell).
    l.diag.resize(g.size);
    reorder<true>(g, usual_diag_.data(), l.diag.data());
    if (i == 0) {
      // The finest grid's open cells in the usual layout, for solve's mean of b; its beta and
      // diag in double.
      open_.assign(g.size, 0);
      for_each_cell(g, [&](const Cell<D>&, std::size_t k) { open_[k] = usual_diag_[k] > 0; });
      open_count_ = parallel_sum(g, [&](const Cell<D>&, std::size_t k) { return open_[k] ? 1.0 : 0.0; });
      diag_.resize(g.size);
      reorder<true>(g, usual_diag_.data(), diag_.data());
      const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(g.size);
      for (int d = 0; d < D; ++d) {
        beta_[d].resize(g.size);
        reorder<true>(g, (*chi)[d].data(), beta_[d].data());
        l.beta[d].resize(g.size);
        double* exact = beta_[d].data();
        Real* single = l.beta[d].data();
        parallel_region(g.cells() >= parallel_min_cells, [&] {
#pragma omp for schedule(static) nowait
          for (std::ptrdiff_t s = 0; s < n; ++s) exact[s] = 1.0 - exact[s], single[s] = static_cast<Real>(exact[s]);
        });
      }
      Real* single = l.diag.data();
      parallel_region(g.cells() >= parallel_min_cells, [&] {
#pragma omp for schedule(static) nowait
        for (std::ptrdiff_t s = 0; s < n; ++s)
          if (diag_[static_cast<std::size_t>(s)] > 0 && !(single[s] > 0)) single[s] = std::numeric_limits<Real>::min();
      });
    } else {
      for (int d = 0; d < D; ++d) {
        l.beta[d].resize(g.size);
        reorder<true>(g, usual_beta_[i][d].data(), l.beta[d].data());
      }
      for_each_cell(g, [&](const Cell<D>&, std::size_t k) {
        if (usual_diag_[k] > 0 && !(l.diag[sp(k)] > 0)) l.diag[sp(k)] = std::numeric_limits<Real>::min();
      });
    }
  }
}

// One ghost layer is enough for the operator and the prolongation (and the coarse end faces are
// the fine ones, so a fixed end's rule holds at every level). The (ghost, source, sign) of each
// level are listed once.
template <int D>
std::vector<Mirror> ghost_mirrors(const Grid<D>& g, const std::array<bool, D>& periodic, const FixedEnds<D>& fixed) {
  std::vector<Mirror> pairs;
  Cell<D> c;
  for (int d = 0; d < D; ++d) c[d] = -1;
  while (true) {
    bool outside_rest = false;
    for (int d = 1; d < D; ++d) outside_rest = outside_rest || c[d] < 0 || c[d] >= g.n[d];
    Cell<D> src = c;
    double sign = 1;
    for (int d = 0; d < D; ++d) {
      if (src[d] < 0) src[d] = periodic[d] ? g.n[d] - 1 : 0, sign *= fixed[d][0] ? -1 : 1;
      else if (src[d] >= g.n[d]) src[d] = periodic[d] ? 0 : g.n[d] - 1, sign *= fixed[d][1] ? -1 : 1;
    }
    if (src != c) pairs.push_back({g.at(c), g.at(src), sign});
    // Next cell of the shell: along axis 0 an interior row jumps from its first ghost to its last.
    if (!outside_rest && c[0] == -1) c[0] = g.n[0];
    else ++c[0];
    int d = 0;
    while (d < D && c[d] > g.n[d]) {
      c[d] = -1;
      if (++d < D) ++c[d];
    }
    if (d == D) break;
  }
  return pairs;
}
template std::vector<Mirror> ghost_mirrors<2>(const Grid<2>&, const std::array<bool, 2>&, const FixedEnds<2>&);
template std::vector<Mirror> ghost_mirrors<3>(const Grid<3>&, const std::array<bool, 3>&, const FixedEnds<3>&);

template <int D>
std::vector<Mirror> Multigrid<D>::shell(const Grid<D>& g) const {
  return ghost_mirrors<D>(g, periodic_, fixed_);
}

template <int D>
std::pair<std::vector<Mirror>, std::vector<std::size_t>> Multigrid<D>::grouped_shell(const Grid<D>& g) const {
  const auto pairs = shell(g);
  const int planes = g.n[D - 1];
  // The group of a source: 2 x its plane + its colour (the parity of its coordinates' sum).
  const auto group = [&](std::size_t k) {
    int sum = 0, plane = 0;
    for (int d = D - 1; d >= 0; --d) {
      const int c = static_cast<int>(k / static_cast<std::size_t>(g.stride[d])) - Grid<D>::ghosts;
      k %= static_cast<std::size_t>(g.stride[d]);
      sum += c;
      if (d == D - 1) plane = c;
    }
    return static_cast<std::size_t>(2 * plane + (sum & 1));
  };
  std::vector<std::size_t> starts(2 * static_cast<std::size_t>(planes) + 1, 0);
  for (const Mirror& m : pairs) ++starts[group(m.source) + 1];
  for (std::size_t i = 1; i < starts.size(); ++i) starts[i] += starts[i - 1];
  std::vector<Mirror> sorted(pairs.size());
  std::vector<std::size_t> next(starts.begin(), starts.end() - 1);
  const Split sp(g);
  for (const Mirror& m : pairs) sorted[next[group(m.source)]++] = {sp(m.ghost), sp(m.source), m.sign};
  return {std::move(sorted), std::move(starts)};
}

template <int D>
void Multigrid<D>::fill_ghosts(const Grid<D>& g, Field& f) const {
  if (g.size != levels_.front().g.size || g.n != levels_.front().g.n) {
    for (const Mirror& m : shell(g)) f[m.ghost] = m.sign * f[m.source];
    return;
  }
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(usual_shell_.size());
  const auto* pairs = usual_shell_.data();
  parallel_region(n >= 8192, [&] {
#pragma omp for schedule(static) nowait
    for (std::ptrdiff_t i = 0; i < n; ++i) f[pairs[i].ghost] = pairs[i].sign * f[pairs[i].source];
  });
}

template <int D>
template <class T>
void Multigrid<D>::refresh(const Level& l, std::vector<T, FieldAllocator<T>>& f) const {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(l.shell.size());
  const auto* pairs = l.shell.data();
  parallel_region(n >= 8192, [&] {
#pragma omp for schedule(static) nowait
    for (std::ptrdiff_t i = 0; i < n; ++i) f[pairs[i].ghost] = static_cast<T>(pairs[i].sign) * f[pairs[i].source];
  });
}

// Red-black Gauss-Seidel: within a colour every update reads only the other colour, so the
// result does not depend on the order of the updates. A sweep goes once through memory instead
// of once per colour: plane m's red half-sweep, then plane m - 1's black one (which reads red
// planes m - 2 .. m, all done), each half-sweep then refreshing the ghosts its cells are the
// sources of. The threads take runs of planes; the black half-sweeps of each run's first and
// last plane, which read the neighbouring runs' red planes (and on a periodic last axis the far
// end's), wait for every thread's red ones. Each cell reads the same values as in two passes, so
// the result is the same, for any number of threads.
template <int D>
void Multigrid<D>::smooth(Level& l, int sweeps) const {
  const Grid<D>& g = l.g;
  const int planes = g.n[D - 1];
  refresh(l, l.p);  // the interior may have changed since (the prolongation): every ghost once
  for (int s = 0; s < sweeps; ++s) {
    parallel_region(g.cells() >= parallel_min_cells, [&] {
      const int threads = omp_get_num_threads(), t = omp_get_thread_num();
      const int a = planes * t / threads, z = planes * (t + 1) / threads;  // this thread's planes
      if (a < z) {
        half_sweep(l, a, 0);
        for (int m = a + 1; m < z; ++m) {
          half_sweep(l, m, 0);
          if (m - 1 > a) half_sweep(l, m - 1, 1);
        }
      }
#pragma omp barrier
      if (a < z) {
        half_sweep(l, a, 1);
        if (z - 1 > a) half_sweep(l, z - 1, 1);
      }
    });
  }
}

// Variable coefficients: the plane's cells of this colour next to a solid first, into l.update
// (they read only the other colour, which the half-sweep leaves alone); the constant stencil on
// every cell of the colour; then their values put back. p += omega ((sum_faces beta p_n - h^2 b)
// / sum_faces beta - p); a closed cell is set to 0.
template <int D>
void Multigrid<D>::half_sweep(Level& l, int m, int colour) const {
  const Grid<D>& g = l.g;
  const Real h2 = static_cast<Real>(g.h * g.h);
  Real* p = l.p.data();
  const Real* b = l.b.data();
  constexpr Real w = static_cast<Real>(omega<D>);
  const std::size_t c = static_cast<std::size_t>(colour), plane = static_cast<std::size_t>(m);
  const std::size_t first = variable_ ? l.irregular_plane[c][plane] : 0, last = variable_ ? l.irregular_plane[c][plane + 1] : 0;
  Real* update = l.update.data() + (c ? l.irregular[0].size() : 0);  // this colour's slots
  for (std::size_t i = first; i < last; ++i) {
    const std::size_t q = l.irregular[c][i];
    const Real diag = l.diag[q];
    update[i] = diag > 0 ? p[q] + w * ((flux(g, l.beta, p, q) - h2 * b[q]) / diag - p[q]) : Real(0);
  }
  // The colour's cells of a row: x of parity x0, so X = x + ghosts too (ghosts is even): the
  // half x0 of the split row from its second sample (X = 2 + x0), their x neighbours the other
  // half's samples from the first (x0 = 0: X - 1 and X + 1 at i - 1 and i) or second (x0 = 1).
  static_assert(Grid<D>::ghosts == 2);
  const Split sp(g);
  const std::ptrdiff_t s1 = g.stride[1], s2 = g.stride[D - 1];
  const int rows = D == 2 ? 1 : g.n[1];
  for (int j = 0; j < rows; ++j) {
    const int x0 = ((D == 2 ? m : j + m) + colour) & 1;
    Cell<D> cell{};
    if constexpr (D == 2) cell[1] = m;
    else cell[1] = j, cell[2] = m;
    const std::size_t base = g.at(cell) - Grid<D>::ghosts;
    const std::size_t me = base + (x0 ? sp.half : 0) + 1, side = base + (x0 ? 0 : sp.half) + 1 + static_cast<std::size_t>(x0);
    const int n = x0 ? g.n[0] / 2 : (g.n[0] + 1) / 2;
    sweep_row<D, Real>(p + me, p + side, p + me + s1, p + me - s1, p + me + s2, p + me - s2, b + me, n, h2);
  }
  for (std::size_t i = first; i < last; ++i) p[l.irregular[c][i]] = update[i];
  const std::size_t group = 2 * plane + c;
  for (std::size_t i = l.shell_group[group]; i < l.shell_group[group + 1]; ++i) p[l.shell[i].ghost] = static_cast<Real>(l.shell[i].sign) * p[l.shell[i].source];
}

// The even sample X = 2 i of a split row has its x neighbours at the odd samples i - 1 and i;
// the odd X = 2 i + 1 at the even i and i + 1.
template <int D>
std::pair<std::size_t, std::size_t> Multigrid<D>::x_neighbours(const Grid<D>& g, std::size_t s) {
  const Split sp(g);
  const std::size_t at = s % sp.row, base = s - at;
  if (at < sp.half) return {base + sp.half + at - 1, base + sp.half + at};
  return {base + at - sp.half, base + at - sp.half + 1};
}

// sum_faces beta x_n at cell k of grid g (variable coefficients; x's ghosts filled), x a level's
// p, the coarsest solve's search direction or the finest grid's double answer: the flux into the
// cell is this less diag x.
template <int D>
template <class B, class X>
std::common_type_t<B, X> Multigrid<D>::flux(const Grid<D>& g, const std::array<std::vector<B, FieldAllocator<B>>, D>& beta, const X* x, std::size_t k) {
  const auto [left, right] = x_neighbours(g, k);
  std::common_type_t<B, X> sum = 0;
  sum += beta[0][right] * x[right] + beta[0][k] * x[left];
  for (int d = 1; d < D; ++d) {
    const std::size_t sd = static_cast<std::size_t>(g.stride[d]);
    sum += beta[d][k + sd] * x[k + sd] + beta[d][k] * x[k - sd];
  }
  return sum;
}

namespace {
// r = b - L p (without b: -L p) on every cell of grid g in the split layout, the constant
// stencil: row by row, each half of a split row as one loop (as in half_sweep).
template <int D, bool with_b, class T, class Out>
void residual_rows(const Grid<D>& g, std::size_t half, const T* p, const T* b, Out* r) {
  const T inv_h2 = static_cast<T>(1 / (g.h * g.h));
  const std::ptrdiff_t s1 = g.stride[1], s2 = g.stride[D - 1];
  const int rows = g.rows();
  parallel_region(g.cells() >= parallel_min_cells, [&] {
#pragma omp for schedule(static) nowait
    for (int row = 0; row < rows; ++row) {
      const std::size_t base = g.row_start(row) - Grid<D>::ghosts;
      for (int x0 = 0; x0 < 2; ++x0) {
        const std::size_t me = base + (x0 ? half : 0) + 1, side = base + (x0 ? 0 : half) + 1 + static_cast<std::size_t>(x0);
        const int n = x0 ? g.n[0] / 2 : (g.n[0] + 1) / 2;
        residual_row<D, with_b, T, Out>(r + me, p + me, p + side, p + me + s1, p + me - s1, p + me + s2, p + me - s2, with_b ? b + me : nullptr, n, inv_h2);
      }
    }
  });
}
}  // namespace

template <int D>
void Multigrid<D>::compute_residual(Level& l) const {
  const Grid<D>& g = l.g;
  const Real* p = l.p.data();
  const Real* b = l.b.data();
  Real* r = l.r.data();
  residual_rows<D, true>(g, Split(g).half, p, b, r);
  if (variable_) irregular_residual(l, l.beta, l.diag, p, b, r);
}

// Variable coefficients: the cells next to a solid again, with their own stencil (b == nullptr:
// b = 0), in beta's precision.
template <int D>
template <class B, class Out>
void Multigrid<D>::irregular_residual(const Level& l, const std::array<std::vector<B, FieldAllocator<B>>, D>& beta,
                                      const std::vector<B, FieldAllocator<B>>& diag, const B* x, const B* b, Out* r) {
  const B inv_h2 = static_cast<B>(1 / (l.g.h * l.g.h));
  for (const std::vector<std::size_t>& irregular : l.irregular) {
    const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(irregular.size());
    parallel_region(count >= 4096, [&] {
#pragma omp for schedule(static) nowait
      for (std::ptrdiff_t i = 0; i < count; ++i) {
        const std::size_t k = irregular[static_cast<std::size_t>(i)];
        const B rhs = b ? b[k] : B(0);
        r[k] = static_cast<Out>(diag[k] > 0 ? rhs - (flux(l.g, beta, x, k) - diag[k] * x[k]) * inv_h2 : B(0));
      }
    });
  }
}

template <int D>
template <class Out>
double Multigrid<D>::residual(Field& x, const Field* b, std::vector<Out, FieldAllocator<Out>>& r) const {
  const Level& top = levels_.front();
  const Grid<D>& g = top.g;
  refresh(top, x);
  const Split sp(g);
  if (b) residual_rows<D, true>(g, sp.half, x.data(), b->data(), r.data());
  else residual_rows<D, false>(g, sp.half, x.data(), static_cast<const double*>(nullptr), r.data());
  if (variable_) irregular_residual(top, beta_, diag_, x.data(), b ? b->data() : nullptr, r.data());
  // The max apart from the stencils (which then vectorise), per row in four independent lanes;
  // exact in any order.
  const int rows = g.rows();
  double largest = 0;
  parallel_region(g.cells() >= parallel_min_cells, [&] {
#pragma omp for schedule(static) reduction(max : largest) nowait
    for (int row = 0; row < rows; ++row) {
      const std::size_t base = g.row_start(row) - Grid<D>::ghosts;
      Out m[4] = {0, 0, 0, 0};
      for (int x0 = 0; x0 < 2; ++x0) {
        const Out* half = r.data() + base + (x0 ? sp.half : 0) + 1;
        const int n = x0 ? g.n[0] / 2 : (g.n[0] + 1) / 2;
        int i = 0;
        for (; i + 4 <= n; i += 4)
          for (int lane = 0; lane < 4; ++lane) m[lane] = std::max(m[lane], std::abs(half[i + lane]));
        for (; i < n; ++i) m[0] = std::max(m[0], std::abs(half[i]));
      }
      largest = std::max({largest, static_cast<double>(m[0]), static_cast<double>(m[1]), static_cast<double>(m[2]), static_cast<double>(m[3])});
    }
  });
  return largest;
}

template <int D>
void Multigrid<D>::correct(Field& x, bool add) {
  Level& top = levels_.front();
  Real* e = top.p.data();
  double* to = x.data();
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(x.size());
  parallel_region(top.g.cells() >= parallel_min_cells, [&] {
#pragma omp for schedule(static) nowait
    for (std::ptrdiff_t k = 0; k < n; ++k) {
      to[k] = (add ? to[k] : 0.0) + static_cast<double>(e[k]);
      e[k] = 0;
    }
  });
}

// Whether cell k of level l has an open face (variable coefficients).
template <int D>
bool Multigrid<D>::open_cell(const Level& l, std::size_t k) const {
  return l.diag[k] > 0;
}

// The coarsest grid (a few cells a side, or more along an axis that cannot be halved further):
// conjugate gradients on -L p = -b (symmetric, positive semi-definite, b of zero mean; or
// definite, with a fixed end) to a residual 1e-3 of b's, from p = 0.
template <int D>
void Multigrid<D>::coarsest(Level& l) const {
  const Grid<D>& g = l.g;
  const double inv_h2 = 1 / (g.h * g.h);
  std::fill(l.p.begin(), l.p.end(), Real(0));
  Fine r(g.size, 0), d(g.size, 0), q(g.size, 0);
  // The interior cells' split indices in the usual order (every sum below is taken in it).
  std::vector<std::size_t> cells;
  cells.reserve(g.cells());
  const Split sp(g);
  for_each_cell(g, [&](const Cell<D>&, std::size_t k) { cells.push_back(sp(k)); });
  const auto open = [&](std::size_t k) { return !variable_ || open_cell(l, k); };
  double mean = 0, count = 0;
  for (const std::size_t k : cells)
    if (open(k)) mean += l.b[k], count += 1;
  mean = singular_ && count > 0 ? mean / count : 0.0;
  double rr = 0;
  for (const std::size_t k : cells) {
    r[k] = open(k) ? static_cast<Real>(-(l.b[k] - mean)) : Real(0), d[k] = r[k];
    rr += r[k] * r[k];
  }
  const double stop = 1e-6 * rr;  // (1e-3)^2
  for (std::size_t it = 0; it < 4 * g.cells() && rr > stop && rr > 0; ++it) {
    refresh(l, d);
    double dq = 0;
    for (const std::size_t k : cells) {
      Real lap = 0;
      if (variable_) {
        lap = flux(g, l.beta, d.data(), k) - l.diag[k] * d[k];
      } else {
        const auto [left, right] = x_neighbours(g, k);
        lap = -2 * D * d[k];
        lap += d[right] + d[left];
        for (int e = 1; e < D; ++e) lap += d[k + g.stride[e]] + d[k - g.stride[e]];
      }
      q[k] = static_cast<Real>(-lap * inv_h2);
      dq += d[k] * q[k];
    }
    if (!(dq > 0)) break;
    const double alpha = rr / dq;
    double next = 0;
    for (const std::size_t k : cells) {
      l.p[k] += static_cast<Real>(alpha * d[k]);
      r[k] -= static_cast<Real>(alpha * q[k]);
      next += r[k] * r[k];
    }
    const double beta = next / rr;
    rr = next;
    for (const std::size_t k : cells) d[k] = static_cast<Real>(r[k] + beta * d[k]);
  }
  refresh(l, l.p);
}

template <int D>
void Multigrid<D>::vcycle(std::size_t k) {
  Level& fine = levels_[k];
  if (k + 1 == levels_.size()) {
    coarsest(fine);
    return;
  }
  smooth(fine, 2);
  compute_residual(fine);
  Level& coarse = levels_[k + 1];
  std::fill(coarse.p.begin(), coarse.p.end(), Real(0));
  constexpr Real share = Real(1) / (1 << D);
  const Split fine_split(fine.g), coarse_split(coarse.g);
  // Restriction, coarse row by coarse row. The children of coarse cell x: fine cells 2 x + (child
  // & 1) of the fine rows (child >> 1) & 1 and (child >> 2) & 1 above the coarse row's doubled
  // one; in the split layout each child kind is a contiguous run (x + 1 in its half), summed in
  // the child order.
  const int coarse_rows = coarse.g.rows();
  parallel_region(coarse.g.cells() >= parallel_min_cells, [&] {
#pragma omp for schedule(static) nowait
    for (int row = 0; row < coarse_rows; ++row) {
      Cell<D> c{};
      c[0] = -Grid<D>::ghosts, c[1] = row % coarse.g.n[1];
      if constexpr (D == 3) c[2] = row / coarse.g.n[1];
      std::array<const Real*, 1 << D> child;
      for (int ch = 0; ch < (1 << D); ++ch) {
        Cell<D> f = c;
        for (int d = 1; d < D; ++d) f[d] = 2 * c[d] + ((ch >> d) & 1);
        child[static_cast<std::size_t>(ch)] = fine.r.data() + fine.g.at(f) + ((ch & 1) ? fine_split.half : 0) + 1;
      }
      const std::size_t base = coarse.g.at(c);
      for (int x = 0; x < coarse.g.n[0]; ++x) {
        Real sum = 0;
        for (int ch = 0; ch < (1 << D); ++ch) sum += child[static_cast<std::size_t>(ch)][x];
        coarse.b[coarse_split.at(static_cast<std::size_t>(x + Grid<D>::ghosts), base)] = sum * share;
      }
    }
  });
  vcycle(k + 1);
  refresh(coarse, coarse.p);
  // Linear prolongation: weights 3/4 (the parent) and 1/4 (its neighbour towards the child) per
  // axis. Per fine row, the coarse rows around it are first combined across the other axes
  // (3/4 and 1/4 per axis) into one row, then spread along x, two fine cells per coarse cell:
  // loops with fixed offsets, so they vectorise.
  const Real* cp = coarse.p.data();
  Real* fp = fine.p.data();
  constexpr Real near = 0.75, far = 0.25;
  const int nc = coarse.g.n[0];
  const auto row = [&](int j, int k, std::vector<Real>& line) {
    Cell<D> f{}, parent{};
    f[0] = parent[0] = -Grid<D>::ghosts;
    f[1] = j, parent[1] = j >> 1;
    if constexpr (D == 3) f[2] = k, parent[2] = k >> 1;
    const Real* c0 = cp + coarse.g.at(parent);  // the parent's split row
    const std::ptrdiff_t sy = ((j & 1) ? 1 : -1) * coarse.g.stride[1];
    const auto across = [&](const Real* c) {
      if constexpr (D == 2) {
        return near * c[0] + far * c[sy];
      } else {
        const std::ptrdiff_t sz = ((k & 1) ? 1 : -1) * coarse.g.stride[2];
        return near * (near * c[0] + far * c[sy]) + far * (near * c[sz] + far * c[sy + sz]);
      }
    };
    // t[i] for coarse x = i - 1 (from the ghost at x = -1; X = i + 1): even i from the odd half
    // (at i / 2), odd i from the even one (at (i + 1) / 2).
    Real* t = line.data();
    for (int i = 0; i < nc + 2; i += 2) t[i] = across(c0 + coarse_split.half + i / 2);
    for (int i = 1; i < nc + 2; i += 2) t[i] = across(c0 + (i + 1) / 2);
    // Fine x = 2 i (X = 2 i + 2) is even sample i + 1, x = 2 i + 1 odd sample i + 1.
    Real* even = fp + fine.g.at(f) + 1;
    Real* odd = even + fine_split.half;
    for (int i = 0; i < nc; ++i) {
      even[i] += near * t[i + 1] + far * t[i];
      odd[i] += near * t[i + 1] + far * t[i + 2];
    }
  };
  if constexpr (D == 2) {
    parallel_region(fine.g.cells() >= parallel_min_cells, [&] {
      std::vector<Real> line(static_cast<std::size_t>(nc) + 2);
#pragma omp for schedule(static)
      for (int j = 0; j < fine.g.n[1]; ++j) row(j, 0, line);
    });
  } else {
    parallel_region(fine.g.cells() >= parallel_min_cells, [&] {
      std::vector<Real> line(static_cast<std::size_t>(nc) + 2);
#pragma omp for schedule(static)
      for (int k = 0; k < fine.g.n[2]; ++k)
        for (int j = 0; j < fine.g.n[1]; ++j) row(j, k, line);
    });
  }
  smooth(fine, 2);
}

// Variable coefficients, when a V-cycle converges slowly: flexible conjugate gradients (Notay,
// SIAM J. Sci. Comput. 22 (2000) 1444; beta of Polak-Ribiere form) preconditioned by one V-cycle
// from zero. Around a thin body the coarse grids' mean coefficients hardly see it and V-cycles
// alone converge slowly (a 5-cell thick moving ellipse: 30 a step); the Krylov space takes the
// few modes they miss. Around a thick one V-cycles alone are cheaper (each Krylov step adds an
// operator, three dot products and copies: 30-45 % more time at 8 cycles a step), so solve tries
// them first. The operator L is negative definite on the open cells, so CG runs on A = -L: with
// r = b - L x and z = V(r) (z ~ L^-1 r), alpha = (r.z) / (d.Ld), beta = -alpha (Ld.z_new) /
// (r.z)_old, with -Ld kept. The vectors and the operator are double; the preconditioner is a
// single-precision V-cycle (flexible CG allows a preconditioner that is not exactly linear).
// Starts from x_, leaves the answer there and the final residual's max in last_; returns the
// V-cycles taken.
template <int D>
int Multigrid<D>::krylov(double stop, int max_cycles) {
  Level& top = levels_.front();
  const Grid<D>& g = top.g;
  for (auto* v : {&r_, &z_, &d_, &nld_}) v->resize(g.size);
  last_ = residual(x_, &b_, r_);
  // Handed an answer at the round-off floor (V-cycles stop halving the residual there too), the
  // conjugate gradients' directions are noise and the residual grows (measured: 5e-15 to 3e-7 in
  // 12 iterations, the weighted projection asked for 1e-30): the answer it was handed is kept when it
  // ends worse. A solve that reaches its tolerance ends below the residual it started from, so
  // this never touches one.
  const double entry = last_;
  x_entry_ = x_;
  // z = V(r): one V-cycle on L z = r from zero (the finest level's correction is 0 between
  // cycles, and is set back to 0 after).
  const auto precondition = [&] {
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(g.size);
    parallel_region(g.cells() >= parallel_min_cells, [&] {
#pragma omp for schedule(static) nowait
      for (std::ptrdiff_t k = 0; k < n; ++k) top.b[static_cast<std::size_t>(k)] = static_cast<Real>(r_[static_cast<std::size_t>(k)]);
    });
    vcycle(0);
    correct(z_, false);
  };
  const auto dot = [&](const Field& a, const Field& b) {
    return split_sum(g, [&](std::size_t, std::size_t s) { return a[s] * b[s]; });
  };
  int cycles = 0;
  if (last_ > stop && cycles < max_cycles) {
    precondition();
    ++cycles;
    d_ = z_;
  }
  double rz = dot(r_, z_);
  while (last_ > stop && cycles < max_cycles) {
    residual(d_, nullptr, nld_);  // nld = -L d
    const double alpha = rz / -dot(d_, nld_);
    if (!(std::isfinite(alpha) && alpha > 0)) break;  // not a descent direction: stop where it is
    split_cells(g, [&](std::size_t, std::size_t s) {
      x_[s] += alpha * d_[s];
      r_[s] += alpha * nld_[s];
    });
    last_ = split_max(g, [&](std::size_t, std::size_t s) { return std::abs(r_[s]); });
    if (!(last_ > stop) || cycles >= max_cycles) break;
    precondition();
    ++cycles;
    const double beta = alpha * dot(nld_, z_) / rz;
    rz = dot(r_, z_);
    split_cells(g, [&](std::size_t, std::size_t s) { d_[s] = z_[s] + beta * d_[s]; });
  }
  // The recurrence's residual drifts from b - L x by rounding only; the true one is reported.
  last_ = residual(x_, &b_, r_);
  if (last_ > entry) {
    x_.swap(x_entry_);
    last_ = entry;
  }
  return cycles;
}

template <int D>
int Multigrid<D>::solve(Field& p, const Field& b, double tolerance, int max_cycles) {
  Level& top = levels_.front();
  const Grid<D>& g = top.g;
  if (p.size() != g.size || b.size() != g.size)
    throw std::invalid_argument("Multigrid::solve: p and b need " + std::to_string(g.size) + " samples each (the grid with its ghosts), got " +
                                std::to_string(p.size()) + " and " + std::to_string(b.size()));
  const double cells = static_cast<double>(g.cells());
  // Singular (no fixed end): b's mean out. With variable coefficients only over the
  // cells with an open face: a cell wholly inside a body has no equation (its residual is held
  // at 0), and the divergence a deforming or articulated body's own velocity field has there
  // (links overlapping at a joint) must not enter the open cells' compatibility condition.
  const double count = variable_ ? open_count_ : cells;
  const double mean = singular_ && count > 0 ? parallel_sum(g, [&](const Cell<D>&, std::size_t k) { return !variable_ || open_[k] ? b[k] : 0.0; }) / count : 0.0;
  // b less its mean into b_ (split), and its largest magnitude: row by row, each half of the
  // split row from every other sample of b's.
  const Split sp(g);
  const int rows = g.rows();
  double scale = 0;
  parallel_region(g.cells() >= parallel_min_cells, [&] {
#pragma omp for schedule(static) reduction(max : scale) nowait
    for (int row = 0; row < rows; ++row) {
      const std::size_t start = g.row_start(row), base = start - Grid<D>::ghosts;
      for (int x0 = 0; x0 < 2; ++x0) {
        const double* from = b.data() + start + x0;
        const std::size_t to = base + (x0 ? sp.half : 0) + 1;
        const int n = x0 ? g.n[0] / 2 : (g.n[0] + 1) / 2;
        for (int i = 0; i < n; ++i) {
          const std::size_t s = to + static_cast<std::size_t>(i);
          b_[s] = !variable_ || diag_[s] > 0 ? from[2 * i] - mean : 0.0;
          scale = std::max(scale, std::abs(b_[s]));
        }
      }
    }
  });
  reorder<true>(g, p.data(), x_.data());  // every sample of the first guess
  std::fill(top.p.begin(), top.p.end(), Real(0));  // the correction, 0 before each V-cycle
  int cycles = 0;
  last_ = residual(x_, &b_, top.b);  // into the first V-cycle's right-hand side
  while (last_ > tolerance * scale && cycles < max_cycles) {
    const double before = last_;
    vcycle(0);
    correct(x_, true);
    ++cycles;
    last_ = residual(x_, &b_, top.b);
    // Variable coefficients: a V-cycle that did not halve the residual hands over to krylov.
    if (variable_ && last_ > tolerance * scale && last_ > 0.5 * before) {
      cycles += krylov(tolerance * scale, max_cycles - cycles);
      break;
    }
  }
  converged_ = !(last_ > tolerance * scale);
  relative_ = scale > 0 ? last_ / scale : 0;
  reorder<false>(g, x_.data(), p.data());
  if (singular_) {
    const double pmean = parallel_sum(g, [&](const Cell<D>&, std::size_t k) { return p[k]; }) / cells;
    parallel_cells(g, [&](const Cell<D>&, std::size_t k) { p[k] -= pmean; });
  }
  fill_ghosts(g, p);
  return cycles;
}

template class Multigrid<2>;
template class Multigrid<3>;

}  // namespace fish::ib
