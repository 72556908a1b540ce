// The pressure Poisson equation L p = b of poisson.hpp (the same operator, ends and ghosts) with
// constant coefficients, solved directly by fast transforms (FFTW, Frigo & Johnson, Proc. IEEE 93
// (2005) 216): each axis's second difference is diagonal in a real trigonometric basis chosen by
// its ends (Schumann & Sweet, J. Comput. Phys. 20 (1976) 171, for the cell-centred grid):
//
//   periodic                     real DFT (halfcomplex)  eigenvalue 2 cos(2 pi k / n) - 2
//   zero gradient at both ends   DCT-II, back DCT-III    2 cos(pi k / n) - 2
//   p = 0 on both end faces      DST-II, back DST-III    2 cos(pi (k + 1) / n) - 2
//   zero gradient low, p = 0 high  DCT-IV (its own inverse)  2 cos(pi (k + 1/2) / n) - 2
//   p = 0 low, zero gradient high  DST-IV                     the same
//
// so p = T^-1 [ h^2 T b / sum_d lambda_d ], T the transforms of every axis; with no fixed end the
// all-constant mode (lambda = 0, b's mean) is set to 0, so p has zero mean, as the multigrid's.
// The last axis, unless periodic, is not transformed: each mode of the others is a tridiagonal
// system along it (Hockney, J. ACM 12 (1965) 95: Fourier analysis across, the tridiagonal solve
// along; here by Thomas's algorithm), factored once at create, so a solve transforms D - 1 axes
// and sweeps the last one down and up; with no fixed end the constant mode's system (singular)
// is pinned at one end, and its solution then less its mean along the axis: p's mean, again 0.
// One solve costs O(N log N) whatever the right-hand side: no first guess, no tolerance. It needs
// constant coefficients (the plain projection). The transforms are line_transform.hpp's (the
// DCTs and DSTs through FFTW's SIMD DFTs), each planned once (FFTW_ESTIMATE, no measuring: the
// plan, hence the answer, does not depend on timings), and the lines are shared among OpenMP
// threads in blocks of fixed size, so the answer is the same bits for any number of threads.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "grid.hpp"
#include "line_transform.hpp"
#include "poisson.hpp"

namespace fish::ib {

template <int D>
class FftPoisson {
 public:
  FftPoisson(const Grid<D>& g, std::array<bool, D> periodic, FixedEnds<D> fixed = {});
  ~FftPoisson();
  FftPoisson(const FftPoisson&) = delete;
  FftPoisson& operator=(const FftPoisson&) = delete;

  bool fixed() const { return !singular_; }
  // p = the solution (interior; the first ghost layer filled by the boundary rule; the samples
  // beyond it, which nothing reads, 0), whatever p held: every sample is written, so the first
  // guess is not needed (Flow does not make one) and p depends on b alone. Returns 1
  // (one direct solve). The residual b - L p is measured after (one pass), relative to max|b|
  // (b less its mean where the problem is singular), for last_relative_residual.
  int solve(Field& p, const Field& b);
  double last_relative_residual() const { return relative_; }

 private:
  // One axis: the forward and backward transforms of a block of lines (and of the last, shorter
  // block), the lines' stride, and the eigenvalue of each wavenumber over h^2.
  struct Axis {
    int n = 0;
    std::ptrdiff_t stride = 1;                     // between a line's samples (dense layout)
    std::ptrdiff_t dist = 1;                       // between neighbouring lines of a block
    std::ptrdiff_t lines = 1;                      // lines per group (axis 0: the rows; else the axes below)
    std::ptrdiff_t outer = 1;                      // groups (the axes above; axis 0: one)
    std::array<std::unique_ptr<LineTransform>, 2> forward, backward;  // [0] a whole block, [1] the rest
    std::vector<double> lambda;
  };
  static constexpr std::ptrdiff_t block = 16;  // lines per transform call (fixed: thread-independent)
  void transform(Axis& a, bool forward);
  // A thread's scratch for the line transforms (fftw_malloc'd, the largest any axis needs).
  struct Scratch {
    double* p = nullptr;
    explicit Scratch(std::size_t doubles);
    ~Scratch();
    Scratch(const Scratch&) = delete;
    Scratch& operator=(const Scratch&) = delete;
  };
  std::size_t scratch_size_ = 0;
  std::vector<std::unique_ptr<Scratch>> scratch_;  // one per thread, grown to the thread count

  // The last axis's tridiagonal systems, one per mode of the transformed axes (a plane of the
  // dense layout): solved in place in w_, the right-hand side w_ x scale, from the factors in
  // pivot_ (per sample, 1 / the pivot).
  void sweep(double scale);

  Grid<D> g_;
  bool singular_ = true;
  bool tridiagonal_ = false;  // the last axis is swept, not transformed (it is not periodic)
  std::array<Axis, D> axes_;
  std::vector<double> pivot_;
  std::vector<Mirror> mirrors_;
  std::vector<std::size_t> beyond_;  // the samples past the first ghost layer, set to 0 by solve
  std::vector<double> w_;  // the dense interior (x fastest), transformed in place
  double norm_ = 1;        // the product of the transforms' scale factors
  double relative_ = 0;
};

}  // namespace fish::ib
