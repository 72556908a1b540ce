// A block of lines' real trigonometric transform, in place, exactly as FFTW's r2r kind of the
// same name defines it (unnormalised: a transform and its inverse multiply by 2n, or n for the
// real DFT), but computed, where that is faster, through FFTW's real or complex DFT, whose
// codelets use SIMD (FFTW's r2r DCTs and DSTs have none: about 3 ns a sample here, against 1.5
// to 2 this way, measured 2026-12-23 on 16 lines of 64 to 512 samples):
//
//   DCT-II (REDFT10)   Makhoul's even-odd reordering (IEEE Trans. ASSP 28 (1980) 27), then
//                      a real-to-complex DFT of n, and X_k = 2 Re(e^(-i pi k / 2n) V_k)
//   DCT-III (REDFT01)  the same backwards: V_k = e^(i pi k / 2n) (X_k - i X_(n-k)), X_n = 0,
//                      a complex-to-real DFT, the samples put back in their order
//   DCT-IV (REDFT11)   n even: x_(2m) + i x_(n-1-2m) twiddled by e^(-i pi (4m + 1) / 4n), a
//                      complex DFT of n / 2, twiddled by e^(-i pi k / n): Y_(2k) its real part,
//                      Y_(n-1-2k) minus its imaginary part, both doubled
//   DST-II, -III, -IV  the DCTs of the line with every other sample negated or reversed:
//                      DST-II(x)_k = DCT-II((-1)^j x_j)_(n-1-k), DST-III(X)_j = (-1)^j
//                      DCT-III(X_(n-1-k))_j, DST-IV(x)_k = (-1)^k DCT-IV(x_(n-1-j))_k
//   real DFT (R2HC)    n >= 256: a real-to-complex DFT, put in halfcomplex order (r_k, then
//   and back (HC2R)    i_(n-k)), and back through a complex-to-real one
//
// The real DFT of fewer than 256 samples (its r2r codelets measured as fast), the DCT-IV and
// DST-IV of odd n (no half-length form) and lines under 4 samples stay FFTW's r2r. The samples sit in a
// scratch block of the caller's (one per thread, scratch_size() doubles, from fftw_malloc:
// FFTW's SIMD needs the alignment its plan was made for), laid out line after line when the
// lines are rows, sample after sample (the lines side by side) when they are the fast direction.
// The arithmetic of a line does not depend on the block or the thread, so neither does the answer.
#pragma once

#include <cstddef>
#include <vector>

namespace fish::ib {

enum class LineKind { r2hc, hc2r, dct2, dct3, dct4, dst2, dst3, dst4 };

class LineTransform {
 public:
  // `count` lines of `n` samples, sample j of line l at x[l * dist + j * stride].
  LineTransform(LineKind kind, int n, std::ptrdiff_t stride, std::ptrdiff_t dist, std::ptrdiff_t count);
  ~LineTransform();
  LineTransform(const LineTransform&) = delete;
  LineTransform& operator=(const LineTransform&) = delete;

  // Doubles of scratch one call needs (0 where FFTW's r2r does it in place).
  std::size_t scratch_size() const { return scratch_; }
  // Transforms the lines starting at x in place; scratch: scratch_size() doubles from
  // fftw_malloc, not shared with another thread's call.
  void operator()(double* x, double* scratch) const;

 private:
  template <LineKind K>
  void run(double* x, double* scratch) const;

  LineKind kind_;
  int n_;
  std::ptrdiff_t stride_, dist_, count_;
  bool direct_ = false;          // FFTW's r2r in place (no scratch)
  bool interleaved_ = false;     // scratch sample after sample (lines side by side)
  std::ptrdiff_t line_ = 0, step_ = 0;  // the scratch's real samples: line l, sample k at l * line_ + k * step_
  std::ptrdiff_t cline_ = 0, cstep_ = 0;  // and its complex ones, from complex_
  std::size_t complex_ = 0, scratch_ = 0;  // doubles: where the complex part starts, the whole
  std::vector<double> twiddle_;  // (cos, sin) pairs
  void* plan_ = nullptr;         // fftw_plan
};

}  // namespace fish::ib
