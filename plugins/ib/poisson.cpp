#include "poisson.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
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
template <int D>
[[gnu::noinline]] void sweep_row(double* __restrict me, const double* __restrict side, const double* __restrict up1, const double* __restrict down1,
                                 const double* __restrict up2, const double* __restrict down2, const double* __restrict b, int n, double h2) {
  constexpr double w = omega<D>;
  for (int i = 0; i < n; ++i) {
    double sum = side[i] + side[i - 1];
    sum += up1[i] + down1[i];
    if constexpr (D == 3) sum += up2[i] + down2[i];
    me[i] += w * ((sum - h2 * b[i]) * (1.0 / (2 * D)) - me[i]);
  }
}

// The residual b - L p along one half of a row, the same neighbours as sweep_row.
template <int D>
[[gnu::noinline]] void residual_row(double* __restrict r, const double* __restrict me, const double* __restrict side, const double* __restrict up1,
                                    const double* __restrict down1, const double* __restrict up2, const double* __restrict down2,
                                    const double* __restrict b, int n, double inv_h2) {
  for (int i = 0; i < n; ++i) {
    double lap = -2 * D * me[i];
    lap += side[i] + side[i - 1];
    lap += up1[i] + down1[i];
    if constexpr (D == 3) lap += up2[i] + down2[i];
    r[i] = b[i] - lap * inv_h2;
  }
}
}  // namespace

// Each padded row into the split layout (its even samples to the first half, its odd ones to the
// second: split) or back (!split): sample i of a half is sample 2 i (even) or 2 i + 1 (odd) of
// the usual row.
template <int D>
template <bool split>
void Multigrid<D>::reorder(const Grid<D>& g, const double* in, double* out) {
  const Split sp(g);
  const std::ptrdiff_t rows = static_cast<std::ptrdiff_t>(g.size / sp.row);
  constexpr std::size_t to = split ? 1 : 2, from = split ? 2 : 1;  // the strides written and read
  const std::size_t odd_to = split ? sp.half : 1, odd_from = split ? 1 : sp.half, odd = sp.row / 2;
#pragma omp parallel for schedule(static) if (g.cells() >= parallel_min_cells)
  for (std::ptrdiff_t row = 0; row < rows; ++row) {
    const double* a = in + static_cast<std::size_t>(row) * sp.row;
    double* z = out + static_cast<std::size_t>(row) * sp.row;
    for (std::size_t i = 0; i < sp.half; ++i) z[to * i] = a[from * i];
    for (std::size_t i = 0; i < odd; ++i) z[odd_to + to * i] = a[odd_from + from * i];
  }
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
Multigrid<D>::Multigrid(const Grid<D>& g, std::array<bool, D> periodic) : periodic_(periodic), usual_shell_(shell(g)) {
  Grid<D> level = g;
  while (true) {
    auto [pairs, groups] = grouped_shell(level);
    levels_.push_back({level, Field(level.size, 0.0), Field(level.size, 0.0),
                       Field(level.size, 0.0), std::move(pairs), std::move(groups), {}, {}, {}, {}, {}});
    bool halves = true;
    for (int d = 0; d < D; ++d) halves = halves && level.n[d] % 2 == 0 && level.n[d] >= 4;
    if (!halves) break;
    Cell<D> n;
    for (int d = 0; d < D; ++d) n[d] = level.n[d] / 2;
    level = Grid<D>(n, 2 * level.h, level.origin);
  }
}

template <int D>
void Multigrid<D>::set_solid(const std::array<Field, D>* chi) {
  variable_ = chi != nullptr;
  if (!variable_) return;
  for (int d = 0; d < D; ++d) {
    Field& b0 = levels_[0].beta[d];
    b0.resize((*chi)[d].size());
    const double* c = (*chi)[d].data();
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(b0.size());
#pragma omp parallel for schedule(static) if (static_cast<std::size_t>(n) >= parallel_min_cells)
    for (std::ptrdiff_t k = 0; k < n; ++k) b0[static_cast<std::size_t>(k)] = 1.0 - c[k];
  }
  for (std::size_t l = 1; l < levels_.size(); ++l) {
    const Level& fine = levels_[l - 1];
    Level& coarse = levels_[l];
    for (int d = 0; d < D; ++d) {
      coarse.beta[d].assign(coarse.g.size, 1.0);
      // Each coarse face (the low face of a coarse cell along d, the high boundary's ghost cell
      // included): the mean of the 2^(D-1) fine faces it covers. Slabs of the last axis to the
      // threads.
      const int slabs = coarse.g.n[D - 1] + 1;
#pragma omp parallel for schedule(static) if (coarse.g.cells() >= parallel_min_cells)
      for (int m = 0; m < slabs; ++m) {
        Cell<D> lo, hi;
        for (int e = 0; e < D; ++e) lo[e] = 0, hi[e] = coarse.g.n[e];
        lo[D - 1] = hi[D - 1] = m;
        for_each_in_box<D>(lo, hi, [&](const Cell<D>& c) {
          double sum = 0;
          int count = 0;
          for (int child = 0; child < (1 << D); ++child) {
            if ((child >> d) & 1) continue;
            Cell<D> f;
            for (int e = 0; e < D; ++e) f[e] = 2 * c[e] + ((child >> e) & 1);
            bool inside = true;
            for (int e = 0; e < D; ++e) inside = inside && f[e] < fine.g.n[e] + Grid<D>::ghosts;
            if (!inside) continue;
            sum += fine.beta[d][fine.g.at(f)], ++count;
          }
          if (count) coarse.beta[d][coarse.g.at(c)] = sum / count;
        });
      }
    }
  }
  // Per cell the sum of its faces' beta and whether every one is 1 (in parallel), then the
  // irregular cells listed per colour in cell order (one pass over the flags).
  std::vector<char> regular;
  for (Level& l : levels_) {
    l.diag.assign(l.g.size, 0.0);
    regular.assign(l.g.size, 1);
    parallel_cells(l.g, [&](const Cell<D>&, std::size_t k) {
      double diag = 0;
      bool all_open = true;
      for (int d = 0; d < D; ++d) {
        const double lo = l.beta[d][k], hi = l.beta[d][k + static_cast<std::size_t>(l.g.stride[d])];
        diag += lo + hi;
        all_open = all_open && lo == 1.0 && hi == 1.0;
      }
      l.diag[k] = diag;
      regular[k] = all_open;
    });
    for (auto& list : l.irregular) list.clear();
    for_each_cell(l.g, [&](const Cell<D>& c, std::size_t k) {
      if (regular[k]) return;
      int parity = 0;
      for (int d = 0; d < D; ++d) parity += c[d];
      l.irregular[static_cast<std::size_t>(parity & 1)].push_back(k);
    });
    // Where each plane's cells start in the lists (they are in cell order, the last axis outermost).
    const int planes = l.g.n[D - 1];
    for (std::size_t colour = 0; colour < 2; ++colour) {
      std::vector<std::size_t>& starts = l.irregular_plane[colour];
      starts.assign(static_cast<std::size_t>(planes) + 1, 0);
      for (const std::size_t k : l.irregular[colour]) ++starts[static_cast<std::size_t>(k / static_cast<std::size_t>(l.g.stride[D - 1])) - Grid<D>::ghosts + 1];
      for (int m = 0; m < planes; ++m) starts[static_cast<std::size_t>(m) + 1] += starts[static_cast<std::size_t>(m)];
    }
    l.update.resize(std::max(l.irregular[0].size(), l.irregular[1].size()));
  }
  // The finest grid's open cells in the usual layout, for solve's mean of b.
  {
    const Level& top = levels_.front();
    open_.assign(top.g.size, 0);
    for_each_cell(top.g, [&](const Cell<D>&, std::size_t k) { open_[k] = top.diag[k] > 0; });
    open_count_ = parallel_sum(top.g, [&](const Cell<D>&, std::size_t k) { return open_[k] ? 1.0 : 0.0; });
  }
  // Into the split layout (built in the usual one: the coarse faces from the fine ones).
  Field usual;
  for (Level& l : levels_) {
    const Split sp(l.g);
    for (int d = 0; d < D; ++d) {
      usual.swap(l.beta[d]);
      l.beta[d].resize(usual.size());
      reorder<true>(l.g, usual.data(), l.beta[d].data());
    }
    usual.swap(l.diag);
    l.diag.resize(usual.size());
    reorder<true>(l.g, usual.data(), l.diag.data());
    for (auto& list : l.irregular)
      for (std::size_t& k : list) k = sp(k);
  }
}

// One ghost layer is enough for the operator and the prolongation. A ghost takes the sample
// each of its outside coordinates maps to: wrapped on periodic axes, mirrored (zero gradient) on
// the others; corners too. The (ghost, source) pairs of each level are listed once.
template <int D>
std::vector<std::pair<std::size_t, std::size_t>> Multigrid<D>::shell(const Grid<D>& g) const {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  Cell<D> c;
  for (int d = 0; d < D; ++d) c[d] = -1;
  while (true) {
    bool outside_rest = false;
    for (int d = 1; d < D; ++d) outside_rest = outside_rest || c[d] < 0 || c[d] >= g.n[d];
    Cell<D> src = c;
    for (int d = 0; d < D; ++d) {
      if (src[d] < 0) src[d] = periodic_[d] ? g.n[d] - 1 : 0;
      else if (src[d] >= g.n[d]) src[d] = periodic_[d] ? 0 : g.n[d] - 1;
    }
    if (src != c) pairs.emplace_back(g.at(c), g.at(src));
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

template <int D>
std::pair<std::vector<std::pair<std::size_t, std::size_t>>, std::vector<std::size_t>> Multigrid<D>::grouped_shell(const Grid<D>& g) const {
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
  for (const auto& pair : pairs) ++starts[group(pair.second) + 1];
  for (std::size_t i = 1; i < starts.size(); ++i) starts[i] += starts[i - 1];
  std::vector<std::pair<std::size_t, std::size_t>> sorted(pairs.size());
  std::vector<std::size_t> next(starts.begin(), starts.end() - 1);
  const Split sp(g);
  for (const auto& pair : pairs) sorted[next[group(pair.second)]++] = {sp(pair.first), sp(pair.second)};
  return {std::move(sorted), std::move(starts)};
}

template <int D>
void Multigrid<D>::fill_ghosts(const Grid<D>& g, Field& f) const {
  if (g.size != levels_.front().g.size || g.n != levels_.front().g.n) {
    for (const auto& [ghost, source] : shell(g)) f[ghost] = f[source];
    return;
  }
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(usual_shell_.size());
  const auto* pairs = usual_shell_.data();
#pragma omp parallel for schedule(static) if (n >= 8192)
  for (std::ptrdiff_t i = 0; i < n; ++i) f[pairs[i].first] = f[pairs[i].second];
}

template <int D>
void Multigrid<D>::refresh(const Level& l, Field& f) const {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(l.shell.size());
  const auto* pairs = l.shell.data();
#pragma omp parallel for schedule(static) if (n >= 8192)
  for (std::ptrdiff_t i = 0; i < n; ++i) f[pairs[i].first] = f[pairs[i].second];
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
#pragma omp parallel if (g.cells() >= parallel_min_cells)
    {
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
    }
  }
}

// Variable coefficients: the plane's cells of this colour next to a solid first, into l.update
// (they read only the other colour, which the half-sweep leaves alone); the constant stencil on
// every cell of the colour; then their values put back. p += omega ((sum_faces beta p_n - h^2 b)
// / sum_faces beta - p); a closed cell is set to 0.
template <int D>
void Multigrid<D>::half_sweep(Level& l, int m, int colour) const {
  const Grid<D>& g = l.g;
  const double h2 = g.h * g.h;
  double* p = l.p.data();
  const double* b = l.b.data();
  constexpr double w = omega<D>;
  const std::size_t c = static_cast<std::size_t>(colour), plane = static_cast<std::size_t>(m);
  const std::size_t first = variable_ ? l.irregular_plane[c][plane] : 0, last = variable_ ? l.irregular_plane[c][plane + 1] : 0;
  for (std::size_t i = first; i < last; ++i) {
    const std::size_t q = l.irregular[c][i];
    const double diag = l.diag[q];
    l.update[i] = diag > 0 ? p[q] + w * ((flux(l, p, q) - h2 * b[q]) / diag - p[q]) : 0.0;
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
    sweep_row<D>(p + me, p + side, p + me + s1, p + me - s1, p + me + s2, p + me - s2, b + me, n, h2);
  }
  for (std::size_t i = first; i < last; ++i) p[l.irregular[c][i]] = l.update[i];
  const std::size_t group = 2 * plane + c;
  for (std::size_t i = l.shell_group[group]; i < l.shell_group[group + 1]; ++i) p[l.shell[i].first] = p[l.shell[i].second];
}

// The even sample X = 2 i of a split row has its x neighbours at the odd samples i - 1 and i;
// the odd X = 2 i + 1 at the even i and i + 1.
template <int D>
std::pair<std::size_t, std::size_t> Multigrid<D>::x_neighbours(const Level& l, std::size_t s) {
  const Split sp(l.g);
  const std::size_t at = s % sp.row, base = s - at;
  if (at < sp.half) return {base + sp.half + at - 1, base + sp.half + at};
  return {base + at - sp.half, base + at - sp.half + 1};
}

// sum_faces beta x_n at cell k of level l (variable coefficients; x's ghosts filled), x the
// level's p or the coarsest solve's search direction: the flux into the cell is this less diag x.
template <int D>
double Multigrid<D>::flux(const Level& l, const double* x, std::size_t k) const {
  const auto [left, right] = x_neighbours(l, k);
  double sum = 0;
  sum += l.beta[0][right] * x[right] + l.beta[0][k] * x[left];
  for (int d = 1; d < D; ++d) {
    const std::size_t sd = static_cast<std::size_t>(l.g.stride[d]);
    sum += l.beta[d][k + sd] * x[k + sd] + l.beta[d][k] * x[k - sd];
  }
  return sum;
}

template <int D>
double Multigrid<D>::compute_residual(Level& l, bool want_max, bool fill) const {
  const Grid<D>& g = l.g;
  const double inv_h2 = 1 / (g.h * g.h);
  if (fill) refresh(l, l.p);
  const double* p = l.p.data();
  const double* b = l.b.data();
  double* r = l.r.data();
  const Split sp(g);
  const std::ptrdiff_t s1 = g.stride[1], s2 = g.stride[D - 1];
  const int rows = g.rows();
  // Row by row, each half of a split row as one loop (as in half_sweep).
#pragma omp parallel for schedule(static) if (g.cells() >= parallel_min_cells)
  for (int row = 0; row < rows; ++row) {
    const std::size_t base = g.row_start(row) - Grid<D>::ghosts;
    for (int x0 = 0; x0 < 2; ++x0) {
      const std::size_t me = base + (x0 ? sp.half : 0) + 1, side = base + (x0 ? 0 : sp.half) + 1 + static_cast<std::size_t>(x0);
      const int n = x0 ? g.n[0] / 2 : (g.n[0] + 1) / 2;
      residual_row<D>(r + me, p + me, p + side, p + me + s1, p + me - s1, p + me + s2, p + me - s2, b + me, n, inv_h2);
    }
  }
  // Variable coefficients: the cells next to a solid again, with their own stencil.
  if (variable_)
    for (const std::vector<std::size_t>& irregular : l.irregular) {
      const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(irregular.size());
#pragma omp parallel for schedule(static) if (count >= 4096)
      for (std::ptrdiff_t i = 0; i < count; ++i) {
        const std::size_t k = irregular[static_cast<std::size_t>(i)];
        r[k] = l.diag[k] > 0 ? b[k] - (flux(l, p, k) - l.diag[k] * p[k]) * inv_h2 : 0.0;
      }
    }
  if (!want_max) return 0;
  // The max apart from the stencils (which then vectorise), per row in four independent lanes;
  // exact in any order.
  double largest = 0;
#pragma omp parallel for schedule(static) reduction(max : largest) if (g.cells() >= parallel_min_cells)
  for (int row = 0; row < rows; ++row) {
    const std::size_t base = g.row_start(row) - Grid<D>::ghosts;
    double m[4] = {0, 0, 0, 0};
    for (int x0 = 0; x0 < 2; ++x0) {
      const double* half = r + base + (x0 ? sp.half : 0) + 1;
      const int n = x0 ? g.n[0] / 2 : (g.n[0] + 1) / 2;
      int i = 0;
      for (; i + 4 <= n; i += 4)
        for (int lane = 0; lane < 4; ++lane) m[lane] = std::max(m[lane], std::abs(half[i + lane]));
      for (; i < n; ++i) m[0] = std::max(m[0], std::abs(half[i]));
    }
    largest = std::max({largest, m[0], m[1], m[2], m[3]});
  }
  return largest;
}

// Whether cell k of level l has an open face (variable coefficients).
template <int D>
bool Multigrid<D>::open_cell(const Level& l, std::size_t k) const {
  return l.diag[k] > 0;
}

// The coarsest grid (a few cells a side, or more along an axis that cannot be halved further):
// conjugate gradients on -L p = -b (symmetric, positive semi-definite; b has zero mean) to a
// residual 1e-3 of b's, from p = 0.
template <int D>
void Multigrid<D>::coarsest(Level& l) const {
  const Grid<D>& g = l.g;
  const double inv_h2 = 1 / (g.h * g.h);
  std::fill(l.p.begin(), l.p.end(), 0.0);
  Field r(g.size, 0.0), d(g.size, 0.0), q(g.size, 0.0);
  // The interior cells' split indices in the usual order (every sum below is taken in it).
  std::vector<std::size_t> cells;
  cells.reserve(g.cells());
  const Split sp(g);
  for_each_cell(g, [&](const Cell<D>&, std::size_t k) { cells.push_back(sp(k)); });
  const auto open = [&](std::size_t k) { return !variable_ || open_cell(l, k); };
  double mean = 0, count = 0;
  for (const std::size_t k : cells)
    if (open(k)) mean += l.b[k], count += 1;
  if (count > 0) mean /= count;
  double rr = 0;
  for (const std::size_t k : cells) {
    r[k] = open(k) ? -(l.b[k] - mean) : 0.0, d[k] = r[k];
    rr += r[k] * r[k];
  }
  const double stop = 1e-6 * rr;  // (1e-3)^2
  for (std::size_t it = 0; it < 4 * g.cells() && rr > stop && rr > 0; ++it) {
    refresh(l, d);
    double dq = 0;
    for (const std::size_t k : cells) {
      double lap = 0;
      if (variable_) {
        lap = flux(l, d.data(), k) - l.diag[k] * d[k];
      } else {
        const auto [left, right] = x_neighbours(l, k);
        lap = -2 * D * d[k];
        lap += d[right] + d[left];
        for (int e = 1; e < D; ++e) lap += d[k + g.stride[e]] + d[k - g.stride[e]];
      }
      q[k] = -lap * inv_h2;
      dq += d[k] * q[k];
    }
    if (!(dq > 0)) break;
    const double alpha = rr / dq;
    double next = 0;
    for (const std::size_t k : cells) {
      l.p[k] += alpha * d[k];
      r[k] -= alpha * q[k];
      next += r[k] * r[k];
    }
    const double beta = next / rr;
    rr = next;
    for (const std::size_t k : cells) d[k] = r[k] + beta * d[k];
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
  compute_residual(fine, false, false);
  Level& coarse = levels_[k + 1];
  std::fill(coarse.p.begin(), coarse.p.end(), 0.0);
  const double share = 1.0 / (1 << D);
  const Split fine_split(fine.g), coarse_split(coarse.g);
  // Restriction, coarse row by coarse row. The children of coarse cell x: fine cells 2 x + (child
  // & 1) of the fine rows (child >> 1) & 1 and (child >> 2) & 1 above the coarse row's doubled
  // one; in the split layout each child kind is a contiguous run (x + 1 in its half), summed in
  // the child order.
  const int coarse_rows = coarse.g.rows();
#pragma omp parallel for schedule(static) if (coarse.g.cells() >= parallel_min_cells)
  for (int row = 0; row < coarse_rows; ++row) {
    Cell<D> c{};
    c[0] = -Grid<D>::ghosts, c[1] = row % coarse.g.n[1];
    if constexpr (D == 3) c[2] = row / coarse.g.n[1];
    std::array<const double*, 1 << D> child;
    for (int ch = 0; ch < (1 << D); ++ch) {
      Cell<D> f = c;
      for (int d = 1; d < D; ++d) f[d] = 2 * c[d] + ((ch >> d) & 1);
      child[static_cast<std::size_t>(ch)] = fine.r.data() + fine.g.at(f) + ((ch & 1) ? fine_split.half : 0) + 1;
    }
    const std::size_t base = coarse.g.at(c);
    for (int x = 0; x < coarse.g.n[0]; ++x) {
      double sum = 0;
      for (int ch = 0; ch < (1 << D); ++ch) sum += child[static_cast<std::size_t>(ch)][x];
      coarse.b[coarse_split.at(static_cast<std::size_t>(x + Grid<D>::ghosts), base)] = sum * share;
    }
  }
  vcycle(k + 1);
  refresh(coarse, coarse.p);
  // Linear prolongation: weights 3/4 (the parent) and 1/4 (its neighbour towards the child) per
  // axis. Per fine row, the coarse rows around it are first combined across the other axes
  // (3/4 and 1/4 per axis) into one row, then spread along x, two fine cells per coarse cell:
  // loops with fixed offsets, so they vectorise.
  const double* cp = coarse.p.data();
  double* fp = fine.p.data();
  const int nc = coarse.g.n[0];
  const auto row = [&](int j, int k, std::vector<double>& line) {
    Cell<D> f{}, parent{};
    f[0] = parent[0] = -Grid<D>::ghosts;
    f[1] = j, parent[1] = j >> 1;
    if constexpr (D == 3) f[2] = k, parent[2] = k >> 1;
    const double* c0 = cp + coarse.g.at(parent);  // the parent's split row
    const std::ptrdiff_t sy = ((j & 1) ? 1 : -1) * coarse.g.stride[1];
    const auto across = [&](const double* c) {
      if constexpr (D == 2) {
        return 0.75 * c[0] + 0.25 * c[sy];
      } else {
        const std::ptrdiff_t sz = ((k & 1) ? 1 : -1) * coarse.g.stride[2];
        return 0.75 * (0.75 * c[0] + 0.25 * c[sy]) + 0.25 * (0.75 * c[sz] + 0.25 * c[sy + sz]);
      }
    };
    // t[i] for coarse x = i - 1 (from the ghost at x = -1; X = i + 1): even i from the odd half
    // (at i / 2), odd i from the even one (at (i + 1) / 2).
    double* t = line.data();
    for (int i = 0; i < nc + 2; i += 2) t[i] = across(c0 + coarse_split.half + i / 2);
    for (int i = 1; i < nc + 2; i += 2) t[i] = across(c0 + (i + 1) / 2);
    // Fine x = 2 i (X = 2 i + 2) is even sample i + 1, x = 2 i + 1 odd sample i + 1.
    double* even = fp + fine.g.at(f) + 1;
    double* odd = even + fine_split.half;
    for (int i = 0; i < nc; ++i) {
      even[i] += 0.75 * t[i + 1] + 0.25 * t[i];
      odd[i] += 0.75 * t[i + 1] + 0.25 * t[i + 2];
    }
  };
  if constexpr (D == 2) {
#pragma omp parallel if (fine.g.cells() >= parallel_min_cells)
    {
      std::vector<double> line(static_cast<std::size_t>(nc) + 2);
#pragma omp for schedule(static)
      for (int j = 0; j < fine.g.n[1]; ++j) row(j, 0, line);
    }
  } else {
#pragma omp parallel if (fine.g.cells() >= parallel_min_cells)
    {
      std::vector<double> line(static_cast<std::size_t>(nc) + 2);
#pragma omp for schedule(static)
      for (int k = 0; k < fine.g.n[2]; ++k)
        for (int j = 0; j < fine.g.n[1]; ++j) row(j, k, line);
    }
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
// (r.z)_old, with -Ld kept (the residual of L x = 0 at d, so it is swapped out, not copied).
// Starts from top.p, leaves the answer there and the final residual's max in last_; returns the
// V-cycles taken.
template <int D>
int Multigrid<D>::krylov(double stop, int max_cycles) {
  Level& top = levels_.front();
  const Grid<D>& g = top.g;
  for (auto* v : {&z_, &d_, &nld_}) v->resize(g.size);
  x_ = top.p;
  b_ = top.b;
  last_ = compute_residual(top);
  r_ = top.r;
  // z = V(r): one V-cycle on L z = r from zero (the level's b and p swapped in and out).
  const auto precondition = [&] {
    std::swap(top.b, r_);
    std::fill(top.p.begin(), top.p.end(), 0.0);
    vcycle(0);
    std::swap(top.b, r_);
    std::swap(top.p, z_);
  };
  // nld = -L d (the residual of L x = 0 at x = d).
  const auto apply = [&] {
    std::swap(top.p, d_);
    std::fill(top.b.begin(), top.b.end(), 0.0);
    compute_residual(top, false);
    std::swap(top.p, d_);
    std::swap(top.r, nld_);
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
    apply();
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
  std::swap(top.p, x_);
  // The recurrence's residual drifts from b - L x by rounding only; the true one is reported.
  std::swap(top.b, b_);
  last_ = compute_residual(top);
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
  // Singular (no fixed value anywhere): b's mean out. With variable coefficients only over the
  // cells with an open face: a cell wholly inside a body has no equation (its residual is held
  // at 0), and the divergence a deforming or articulated body's own velocity field has there
  // (links overlapping at a joint) must not enter the open cells' compatibility condition.
  const double count = variable_ ? open_count_ : cells;
  const double mean = count > 0 ? parallel_sum(g, [&](const Cell<D>&, std::size_t k) { return !variable_ || open_[k] ? b[k] : 0.0; }) / count : 0.0;
  // b less its mean into the level (split), and its largest magnitude: row by row, each half of
  // the split row from every other sample of b's.
  const Split sp(g);
  const int rows = g.rows();
  double scale = 0;
#pragma omp parallel for schedule(static) reduction(max : scale) if (g.cells() >= parallel_min_cells)
  for (int row = 0; row < rows; ++row) {
    const std::size_t start = g.row_start(row), base = start - Grid<D>::ghosts;
    for (int x0 = 0; x0 < 2; ++x0) {
      const double* from = b.data() + start + x0;
      const std::size_t to = base + (x0 ? sp.half : 0) + 1;
      const int n = x0 ? g.n[0] / 2 : (g.n[0] + 1) / 2;
      for (int i = 0; i < n; ++i) {
        const std::size_t s = to + static_cast<std::size_t>(i);
        top.b[s] = !variable_ || open_cell(top, s) ? from[2 * i] - mean : 0.0;
        scale = std::max(scale, std::abs(top.b[s]));
      }
    }
  }
  reorder<true>(g, p.data(), top.p.data());  // every sample of the first guess
  int cycles = 0;
  last_ = compute_residual(top);
  while (last_ > tolerance * scale && cycles < max_cycles) {
    const double before = last_;
    vcycle(0);
    ++cycles;
    last_ = compute_residual(top, true, false);  // a V-cycle leaves the ghosts filled
    // Variable coefficients: a V-cycle that did not halve the residual hands over to krylov.
    if (variable_ && last_ > tolerance * scale && last_ > 0.5 * before) {
      cycles += krylov(tolerance * scale, max_cycles - cycles);
      break;
    }
  }
  reorder<false>(g, top.p.data(), p.data());
  const double pmean = parallel_sum(g, [&](const Cell<D>&, std::size_t k) { return p[k]; }) / cells;
  parallel_cells(g, [&](const Cell<D>&, std::size_t k) { p[k] -= pmean; });
  fill_ghosts(g, p);
  return cycles;
}

template class Multigrid<2>;
template class Multigrid<3>;

}  // namespace fish::ib
