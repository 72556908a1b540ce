#include "fft_poisson.hpp"

#include <fftw3.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <stdexcept>
#include <string>

namespace fish::ib {

namespace {
constexpr double pi = 3.14159265358979323846;
}  // namespace

template <int D>
FftPoisson<D>::Scratch::Scratch(std::size_t doubles) : p(fftw_alloc_real(std::max<std::size_t>(doubles, 1))) {
  if (!p) throw std::bad_alloc();
}
template <int D>
FftPoisson<D>::Scratch::~Scratch() {
  fftw_free(p);
}

template <int D>
FftPoisson<D>::FftPoisson(const Grid<D>& g, std::array<bool, D> periodic, FixedEnds<D> fixed)
    : g_(g), mirrors_(ghost_mirrors<D>(g, periodic, fixed)), w_(g.cells(), 0.0) {
  for_each_sample(g, [&](const Cell<D>& c, std::size_t k) {
    for (int d = 0; d < D; ++d)
      if (c[d] < -1 || c[d] > g.n[d]) {
        beyond_.push_back(k);
        return;
      }
  });
  const std::ptrdiff_t cells = static_cast<std::ptrdiff_t>(g.cells());
  std::ptrdiff_t below = 1;  // the samples of the axes below (the dense layout's stride)
  tridiagonal_ = !periodic[D - 1];
  for (int d = 0; d < D; ++d) {
    if (periodic[d] && (fixed[d][0] || fixed[d][1])) throw std::invalid_argument("FftPoisson: a periodic axis has no fixed end");
    singular_ = singular_ && !fixed[d][0] && !fixed[d][1];
    Axis& a = axes_[static_cast<std::size_t>(d)];
    const int n = g.n[d];
    a.n = n;
    if (d == D - 1 && tridiagonal_) break;  // swept, not transformed: factored below
    // Axis 0's lines are the rows (n apart); another axis's lines are the samples of the axes
    // below it (stride 1 apart, in groups of that many per coordinate of the axes above).
    a.stride = below;
    a.dist = d == 0 ? n : 1;
    const std::ptrdiff_t dist = a.dist;
    a.lines = d == 0 ? cells / n : below;
    a.outer = d == 0 ? 1 : cells / (below * n);
    LineKind fwd, bwd;
    double scale = 2.0 * n;
    a.lambda.resize(static_cast<std::size_t>(n));
    const double inv_h2 = 1 / (g.h * g.h);
    for (int k = 0; k < n; ++k) {
      double theta;
      if (periodic[d]) theta = 2 * pi * std::min(k, n - k) / n;  // halfcomplex: r_k, then i_(n-k)
      else if (fixed[d][0] == fixed[d][1]) theta = pi * (fixed[d][0] ? k + 1 : k) / n;
      else theta = pi * (k + 0.5) / n;
      a.lambda[static_cast<std::size_t>(k)] = (2 * std::cos(theta) - 2) * inv_h2;
    }
    if (periodic[d]) fwd = LineKind::r2hc, bwd = LineKind::hc2r, scale = n;
    else if (!fixed[d][0] && !fixed[d][1]) fwd = LineKind::dct2, bwd = LineKind::dct3;
    else if (fixed[d][0] && fixed[d][1]) fwd = LineKind::dst2, bwd = LineKind::dst3;
    else if (fixed[d][1]) fwd = bwd = LineKind::dct4;  // zero gradient low, p = 0 high
    else fwd = bwd = LineKind::dst4;
    norm_ *= scale;
    const std::ptrdiff_t whole = a.lines >= block ? block : 0, rest = a.lines % block;
    for (std::size_t i = 0; i < 2; ++i) {
      const std::ptrdiff_t count = i == 0 ? whole : rest;
      if (count == 0) continue;
      a.forward[i] = std::make_unique<LineTransform>(fwd, n, a.stride, dist, count);
      a.backward[i] = std::make_unique<LineTransform>(bwd, n, a.stride, dist, count);
      scratch_size_ = std::max({scratch_size_, a.forward[i]->scratch_size(), a.backward[i]->scratch_size()});
    }
    below *= n;
  }
  if (!tridiagonal_) return;
  // The last axis: for each mode m of the others (eigenvalue lambda_m, over h^2) the system
  // p_(j-1) + (delta_j + h^2 lambda_m) p_j + p_(j+1) = h^2 b_j, delta_j = -2 but at an end, where the
  // ghost adds +1 (zero gradient: ghost = p) or -1 (p = 0 on the end face: ghost = -p). Thomas's
  // pivots beta'_0 = beta_0, beta'_j = beta_j - 1 / beta'_(j-1) (diagonally dominant but for the
  // singular problem's constant mode: kept as 1 / beta'_j). That mode (lambda_m = 0 with zero
  // gradient at both ends) is singular: its last sample is pinned to 0 (1 / beta' = 0 there) and
  // the rest solved from the others, which b less its mean makes consistent.
  const int n = g.n[D - 1];
  const std::ptrdiff_t plane = cells / n;
  pivot_.assign(g.cells(), 0.0);
  const double h2 = g.h * g.h;
  for (std::ptrdiff_t m = 0; m < plane; ++m) {
    double lambda = axes_[0].lambda[static_cast<std::size_t>(m % g.n[0])];
    if constexpr (D == 3) lambda += axes_[1].lambda[static_cast<std::size_t>(m / g.n[0])];
    const bool pinned = singular_ && lambda == 0;
    double previous = 0;
    for (int j = 0; j < n; ++j) {
      if (pinned && j == n - 1) break;  // 1 / beta' stays 0
      double beta = -2 + h2 * lambda;
      if (j == 0) beta += fixed[D - 1][0] ? -1 : 1;
      if (j == n - 1) beta += fixed[D - 1][1] ? -1 : 1;
      if (j > 0) beta -= previous;
      previous = 1 / beta;
      pivot_[static_cast<std::size_t>(j * plane + m)] = previous;
    }
  }
}

template <int D>
void FftPoisson<D>::sweep(double scale) {
  const int n = g_.n[D - 1];
  const std::ptrdiff_t plane = static_cast<std::ptrdiff_t>(g_.cells()) / n;
  constexpr std::ptrdiff_t chunk = 512;  // modes a task sweeps (each mode's arithmetic is its own)
  const std::ptrdiff_t tasks = (plane + chunk - 1) / chunk;
  double* w = w_.data();
  const double* r = pivot_.data();
  parallel_region(w_.size() >= parallel_min_cells, [&] {
#pragma omp for schedule(static) nowait
    for (std::ptrdiff_t t = 0; t < tasks; ++t) {
      const std::ptrdiff_t lo = t * chunk, hi = std::min(plane, lo + chunk);
      for (std::ptrdiff_t m = lo; m < hi; ++m) w[m] *= scale;
      for (int j = 1; j < n; ++j) {  // down: y_j = scale g_j - y_(j-1) / beta'_(j-1)
        double* y = w + j * plane;
        const double *above = y - plane, *ra = r + (j - 1) * plane;
        for (std::ptrdiff_t m = lo; m < hi; ++m) y[m] = y[m] * scale - above[m] * ra[m];
      }
      {
        double* x = w + (n - 1) * plane;
        const double* rx = r + (n - 1) * plane;
        for (std::ptrdiff_t m = lo; m < hi; ++m) x[m] *= rx[m];
      }
      for (int j = n - 2; j >= 0; --j) {  // up: x_j = (y_j - x_(j+1)) / beta'_j
        double* x = w + j * plane;
        const double *below = x + plane, *rx = r + j * plane;
        for (std::ptrdiff_t m = lo; m < hi; ++m) x[m] = (x[m] - below[m]) * rx[m];
      }
    }
  });
}

template <int D>
FftPoisson<D>::~FftPoisson() = default;

template <int D>
void FftPoisson<D>::transform(Axis& a, bool forward) {
  const std::ptrdiff_t blocks = (a.lines + block - 1) / block, tasks = a.outer * blocks;
  const std::ptrdiff_t dist = a.dist, outer_step = a.stride * a.n;
  const std::array<std::unique_ptr<LineTransform>, 2>& plans = forward ? a.forward : a.backward;
  double* w = w_.data();
  const bool parallel = w_.size() >= parallel_min_cells;
  const std::size_t threads = parallel ? static_cast<std::size_t>(omp_get_max_threads()) : 1;
  while (scratch_.size() < threads) scratch_.push_back(std::make_unique<Scratch>(scratch_size_));
  parallel_region(parallel, [&] {
    double* scratch = scratch_[static_cast<std::size_t>(omp_get_thread_num())]->p;
#pragma omp for schedule(static)
    for (std::ptrdiff_t t = 0; t < tasks; ++t) {
      const std::ptrdiff_t o = t / blocks, b = t % blocks;
      const bool whole = (b + 1) * block <= a.lines;
      (*plans[whole ? 0 : 1])(w + o * outer_step + b * block * dist, scratch);
    }
  });
}

template <int D>
int FftPoisson<D>::solve(Field& p, const Field& b) {
  const Grid<D>& g = g_;
  if (p.size() != g.size || b.size() != g.size)
    throw std::invalid_argument("FftPoisson::solve: p and b need " + std::to_string(g.size) + " samples each (the grid with its ghosts), got " +
                                std::to_string(p.size()) + " and " + std::to_string(b.size()));
  const int rows = g.rows(), n0 = g.n[0];
  const bool parallel = g.cells() >= parallel_min_cells;
  parallel_region(parallel, [&] {
#pragma omp for schedule(static) nowait
    for (int r = 0; r < rows; ++r) std::copy_n(b.data() + g.row_start(r), n0, w_.data() + static_cast<std::ptrdiff_t>(r) * n0);
  });
  const int transformed = tridiagonal_ ? D - 1 : D;
  for (int d = 0; d < transformed; ++d) transform(axes_[static_cast<std::size_t>(d)], true);
  const double inv_norm = 1 / norm_;
  // Where the problem is singular (no fixed end), b's mean has no solution and is left out, and
  // the answer's mean is made zero, as the multigrid's: both in the transformed axes' constant
  // mode, which holds their mean (times norm_ before the scaling) at each sample of the rest.
  double b_mean = 0;
  if (tridiagonal_) {
    // Each mode's system along the last axis, its right-hand side h^2 b (the transforms' scale
    // taken out); the singular mode's made consistent (its mean over the axis, b's, left out).
    const double scale = g.h * g.h * inv_norm;
    const int n = g.n[D - 1];
    const std::ptrdiff_t plane = static_cast<std::ptrdiff_t>(g.cells()) / n;
    const auto remove_mean = [&] {  // of the constant mode along the last axis; returns it
      double mean = 0;
      for (int j = 0; j < n; ++j) mean += w_[static_cast<std::size_t>(j * plane)];
      mean /= n;
      for (int j = 0; j < n; ++j) w_[static_cast<std::size_t>(j * plane)] -= mean;
      return mean;
    };
    if (singular_) b_mean = remove_mean() * inv_norm;
    sweep(scale);
    if (singular_) remove_mean();  // the pinned end's solution less its mean: the answer's is 0
  } else {
    // Divide each mode by its eigenvalue (and the transforms' scale); the constant mode of a
    // singular problem (eigenvalue 0: b's mean, which has no solution) to 0, which is also the
    // answer's mean.
    if (singular_) b_mean = w_[0] * inv_norm;
    const std::vector<double>& l0 = axes_[0].lambda;
    parallel_region(parallel, [&] {
#pragma omp for schedule(static) nowait
      for (int r = 0; r < rows; ++r) {
        double rest = axes_[1].lambda[static_cast<std::size_t>(r % g.n[1])];
        if constexpr (D == 3) rest += axes_[2].lambda[static_cast<std::size_t>(r / g.n[1])];
        double* row = w_.data() + static_cast<std::ptrdiff_t>(r) * n0;
        for (int i = 0; i < n0; ++i) {
          const double lambda = l0[static_cast<std::size_t>(i)] + rest;
          row[i] = lambda != 0 ? row[i] * inv_norm / lambda : 0.0;
        }
      }
    });
  }
  for (int d = 0; d < transformed; ++d) transform(axes_[static_cast<std::size_t>(d)], false);
  parallel_region(parallel, [&] {
#pragma omp for schedule(static) nowait
    for (int r = 0; r < rows; ++r) std::copy_n(w_.data() + static_cast<std::ptrdiff_t>(r) * n0, n0, p.data() + g.row_start(r));
  });
  for (const Mirror& m : mirrors_) p[m.ghost] = m.sign * p[m.source];
  for (const std::size_t k : beyond_) p[k] = 0;
  // The residual of the answer, as the multigrid judges its own, and what it is judged against,
  // max|b - b's mean|, in one pass: each row's two maxima, then the rows'. A maximum is exact in
  // any order, so the row's is taken as an OpenMP simd reduction (in vector lanes, where a single
  // running maximum kept the loop scalar: 2D steps 8 % and 3D ones 10 % faster for it on one
  // thread, 2026-12-23), and the answer is the same bits on any thread count.
  const double inv_h2 = 1 / (g.h * g.h);
  std::vector<double> worst(static_cast<std::size_t>(rows), 0.0), largest(static_cast<std::size_t>(rows), 0.0);
  parallel_region(parallel, [&] {
#pragma omp for schedule(static) nowait
    for (int r = 0; r < rows; ++r) {
      const double* __restrict row = p.data() + g.row_start(r);
      const double* __restrict rhs = b.data() + g.row_start(r);
      double residual = 0, scale = 0;
#pragma omp simd reduction(max : residual, scale)
      for (int i = 0; i < n0; ++i) {
        double lap = -2.0 * D * row[i];
        for (int d = 0; d < D; ++d) lap += row[i + g.stride[d]] + row[i - g.stride[d]];
        residual = std::max(residual, std::abs(rhs[i] - b_mean - lap * inv_h2));
        scale = std::max(scale, std::abs(rhs[i] - b_mean));
      }
      worst[static_cast<std::size_t>(r)] = residual, largest[static_cast<std::size_t>(r)] = scale;
    }
  });
  double residual = 0, scale = 0;
  for (int r = 0; r < rows; ++r) residual = std::max(residual, worst[static_cast<std::size_t>(r)]), scale = std::max(scale, largest[static_cast<std::size_t>(r)]);
  relative_ = scale > 0 ? residual / scale : 0;
  return 1;
}

template class FftPoisson<2>;
template class FftPoisson<3>;

}  // namespace fish::ib
