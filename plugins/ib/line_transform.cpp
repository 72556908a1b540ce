#include "line_transform.hpp"

#include <fftw3.h>

#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace fish::ib {

namespace {
// FFTW's planner is not thread-safe (its execute is): plans are made and destroyed under this.
std::mutex& planner() {
  static std::mutex m;
  return m;
}
constexpr double pi = 3.14159265358979323846;
// The real DFT's own r2r codelets are as fast as the real-to-complex DFT below this many samples
// (measured 2026-12-23, 16 lines: 64 and 128 samples 1.2 and 1.5 ns a sample either way, before
// the copies; 256 to 1024 samples 2.0 to 2.8 through r2r, 1.15 to 1.25 through r2c with them).
constexpr int dft_route_from = 256;
constexpr std::size_t align = 8;  // doubles: the complex part starts 64 bytes aligned, as planned
std::size_t aligned(std::size_t doubles) { return (doubles + align - 1) / align * align; }
fftw_r2r_kind r2r_kind(LineKind k) {
  switch (k) {
    case LineKind::r2hc: return FFTW_R2HC;
    case LineKind::hc2r: return FFTW_HC2R;
    case LineKind::dct2: return FFTW_REDFT10;
    case LineKind::dct3: return FFTW_REDFT01;
    case LineKind::dct4: return FFTW_REDFT11;
    case LineKind::dst2: return FFTW_RODFT10;
    case LineKind::dst3: return FFTW_RODFT01;
    case LineKind::dst4: return FFTW_RODFT11;
  }
  return FFTW_R2HC;
}
}  // namespace

LineTransform::LineTransform(LineKind kind, int n, std::ptrdiff_t stride, std::ptrdiff_t dist, std::ptrdiff_t count)
    : kind_(kind), n_(n), stride_(stride), dist_(dist), count_(count) {
  if (n < 1 || count < 1) throw std::invalid_argument("LineTransform: needs at least one line of one sample");
  const bool quarter = kind == LineKind::dct4 || kind == LineKind::dst4;
  const bool dft = kind == LineKind::r2hc || kind == LineKind::hc2r;
  direct_ = (dft && n < dft_route_from) || (quarter && n % 2 != 0) || n < 4;
  const int lines = static_cast<int>(count);
  const std::lock_guard<std::mutex> lock(planner());
  if (direct_) {
    // FFTW's r2r on the lines in place: unaligned, as a block may start anywhere.
    fftw_r2r_kind k = r2r_kind(kind);
    std::vector<double> probe(static_cast<std::size_t>((count - 1) * dist + (n - 1) * stride + 1));
    plan_ = fftw_plan_many_r2r(1, &n, lines, probe.data(), nullptr, static_cast<int>(stride), static_cast<int>(dist), probe.data(), nullptr,
                               static_cast<int>(stride), static_cast<int>(dist), &k, FFTW_ESTIMATE | FFTW_UNALIGNED);
  } else {
    interleaved_ = dist < stride;
    const int m = quarter ? n / 2 : n / 2 + 1;  // complex samples a line: the half-length DFT's, or r2c's
    const std::size_t reals = quarter ? 0 : static_cast<std::size_t>(n) * static_cast<std::size_t>(count);
    if (interleaved_) line_ = 1, step_ = count, cline_ = 1, cstep_ = count;
    else line_ = n, step_ = 1, cline_ = m, cstep_ = 1;
    complex_ = aligned(reals);
    scratch_ = complex_ + 2 * static_cast<std::size_t>(m) * static_cast<std::size_t>(count);
    double* s = fftw_alloc_real(scratch_);
    if (!s) throw std::bad_alloc();
    double* re = s;
    auto* co = reinterpret_cast<fftw_complex*>(s + complex_);
    const int rs = static_cast<int>(step_), rd = static_cast<int>(line_), cs = static_cast<int>(cstep_), cd = static_cast<int>(cline_);
    if (quarter) plan_ = fftw_plan_many_dft(1, &m, lines, co, nullptr, cs, cd, co, nullptr, cs, cd, FFTW_FORWARD, FFTW_ESTIMATE);
    else if (kind == LineKind::dct2 || kind == LineKind::dst2 || kind == LineKind::r2hc) plan_ = fftw_plan_many_dft_r2c(1, &n, lines, re, nullptr, rs, rd, co, nullptr, cs, cd, FFTW_ESTIMATE);
    else plan_ = fftw_plan_many_dft_c2r(1, &n, lines, co, nullptr, cs, cd, re, nullptr, rs, rd, FFTW_ESTIMATE);
    fftw_free(s);
    // Twiddles: (cos, sin) of pi k / 2n for k = 0 .. n/2 (DCT-II/III); for DCT-IV, of
    // -pi (4k + 1) / 4n and -pi k / n for k < n/2, the pre- and post-twiddle side by side.
    twiddle_.resize(static_cast<std::size_t>(quarter ? 4 * m : 2 * m));
    double* w = twiddle_.data();
    for (int k = 0; k < m; ++k) {
      if (quarter) {
        const double pre = -pi * (4 * k + 1) / (4.0 * n), post = -pi * k / n;
        w[4 * k] = std::cos(pre), w[4 * k + 1] = std::sin(pre), w[4 * k + 2] = std::cos(post), w[4 * k + 3] = std::sin(post);
      } else {
        w[2 * k] = std::cos(pi * k / (2.0 * n)), w[2 * k + 1] = std::sin(pi * k / (2.0 * n));
      }
    }
  }
  if (!plan_) throw std::runtime_error("LineTransform: FFTW could not plan a transform of " + std::to_string(n) + " samples");
}

LineTransform::~LineTransform() {
  const std::lock_guard<std::mutex> lock(planner());
  if (plan_) fftw_destroy_plan(static_cast<fftw_plan>(plan_));
}

void LineTransform::operator()(double* x, double* scratch) const {
  switch (kind_) {
    case LineKind::dct2: return run<LineKind::dct2>(x, scratch);
    case LineKind::dct3: return run<LineKind::dct3>(x, scratch);
    case LineKind::dct4: return run<LineKind::dct4>(x, scratch);
    case LineKind::dst2: return run<LineKind::dst2>(x, scratch);
    case LineKind::dst3: return run<LineKind::dst3>(x, scratch);
    case LineKind::dst4: return run<LineKind::dst4>(x, scratch);
    case LineKind::r2hc: return run<LineKind::r2hc>(x, scratch);
    case LineKind::hc2r: return run<LineKind::hc2r>(x, scratch);
  }
}

template <LineKind K>
void LineTransform::run(double* x, double* scratch) const {
  if (direct_) {
    fftw_execute_r2r(static_cast<fftw_plan>(plan_), x, x);
    return;
  }
  // The DSTs as DCTs: the line read with every other sample negated (DST-II) or reversed
  // (DST-III, DST-IV), the answer written reversed (DST-II) or with every other one negated.
  constexpr bool negate_in = K == LineKind::dst2, reverse_out = K == LineKind::dst2;
  constexpr bool reverse_in = K == LineKind::dst3 || K == LineKind::dst4, negate_out = reverse_in;
  const int n = n_;
  const std::ptrdiff_t stride = stride_, dist = dist_, count = count_;
  const auto in = [&](const double* line, int j) {
    const double v = line[(reverse_in ? n - 1 - j : j) * stride];
    return negate_in && (j & 1) ? -v : v;
  };
  const auto out = [&](double* line, int k, double v) { line[(reverse_out ? n - 1 - k : k) * stride] = negate_out && (k & 1) ? -v : v; };
  // Each (line, sample) pair in the order that walks memory: lines inner where they are the fast
  // direction (interleaved scratch), samples inner where the lines are rows.
  const auto each = [&](int samples, auto&& f) {
    if (interleaved_) {
      for (int k = 0; k < samples; ++k)
        for (std::ptrdiff_t l = 0; l < count; ++l) f(l, k);
    } else {
      for (std::ptrdiff_t l = 0; l < count; ++l)
        for (int k = 0; k < samples; ++k) f(l, k);
    }
  };
  double* re = scratch;
  double* co = scratch + complex_;  // (re, im) pairs
  const double* t = twiddle_.data();
  const auto real_at = [&](std::ptrdiff_t l, int k) -> double& { return re[l * line_ + k * step_]; };
  const auto complex_at = [&](std::ptrdiff_t l, int k) { return co + 2 * (l * cline_ + k * cstep_); };
  if constexpr (K == LineKind::r2hc) {
    // The line as it is; the DFT's V_k put in halfcomplex order: Re V_k at k, Im V_k at n - k.
    each(n, [&](std::ptrdiff_t l, int k) { real_at(l, k) = x[l * dist + k * stride]; });
    fftw_execute_dft_r2c(static_cast<fftw_plan>(plan_), re, reinterpret_cast<fftw_complex*>(co));
    each(n / 2 + 1, [&](std::ptrdiff_t l, int k) {
      const double* v = complex_at(l, k);
      double* line = x + l * dist;
      line[k * stride] = v[0];
      if (k > 0 && k < n - k) line[(n - k) * stride] = v[1];
    });
  } else if constexpr (K == LineKind::hc2r) {
    // Halfcomplex back to V_k (the imaginary parts of V_0 and of V_(n/2), n even, are 0).
    each(n / 2 + 1, [&](std::ptrdiff_t l, int k) {
      const double* line = x + l * dist;
      double* v = complex_at(l, k);
      v[0] = line[k * stride], v[1] = k > 0 && k < n - k ? line[(n - k) * stride] : 0.0;
    });
    fftw_execute_dft_c2r(static_cast<fftw_plan>(plan_), reinterpret_cast<fftw_complex*>(co), re);
    each(n, [&](std::ptrdiff_t l, int k) { x[l * dist + k * stride] = real_at(l, k); });
  } else if constexpr (K == LineKind::dct2 || K == LineKind::dst2) {
    // v_k = x_(2k), v_(n-1-k) = x_(2k+1); V = DFT(v); X_k = 2 (c_k a + s_k b), X_(n-k) = 2 (s_k a - c_k b).
    each((n + 1) / 2, [&](std::ptrdiff_t l, int k) { real_at(l, k) = in(x + l * dist, 2 * k); });
    each(n / 2, [&](std::ptrdiff_t l, int k) { real_at(l, n - 1 - k) = in(x + l * dist, 2 * k + 1); });
    fftw_execute_dft_r2c(static_cast<fftw_plan>(plan_), re, reinterpret_cast<fftw_complex*>(co));
    each(n / 2 + 1, [&](std::ptrdiff_t l, int k) {
      const double* v = complex_at(l, k);
      double* line = x + l * dist;
      if (k == 0) return out(line, 0, 2 * v[0]);
      const double c = t[2 * k], s = t[2 * k + 1];
      out(line, k, 2 * (c * v[0] + s * v[1]));
      if (n - k != k) out(line, n - k, 2 * (s * v[0] - c * v[1]));
    });
  } else if constexpr (K == LineKind::dct3 || K == LineKind::dst3) {
    // V_k = (c_k + i s_k)(X_k - i X_(n-k)); v = inverse DFT(V); x_(2m) = v_m, x_(2m+1) = v_(n-1-m).
    each(n / 2 + 1, [&](std::ptrdiff_t l, int k) {
      const double* line = x + l * dist;
      double* v = complex_at(l, k);
      if (k == 0) {
        v[0] = in(line, 0), v[1] = 0;
        return;
      }
      const double a = in(line, k), b = n - k == k ? a : in(line, n - k), c = t[2 * k], s = t[2 * k + 1];
      v[0] = c * a + s * b, v[1] = s * a - c * b;
    });
    fftw_execute_dft_c2r(static_cast<fftw_plan>(plan_), reinterpret_cast<fftw_complex*>(co), re);
    each((n + 1) / 2, [&](std::ptrdiff_t l, int k) { out(x + l * dist, 2 * k, real_at(l, k)); });
    each(n / 2, [&](std::ptrdiff_t l, int k) { out(x + l * dist, 2 * k + 1, real_at(l, n - 1 - k)); });
  } else {
    // z_m = (x_(2m) + i x_(n-1-2m)) w_m; Z = DFT_(n/2)(z); Z'_k = Z_k u_k; Y_(2k) = 2 Re Z'_k, Y_(n-1-2k) = -2 Im Z'_k.
    const int m = n / 2;
    each(m, [&](std::ptrdiff_t l, int k) {
      const double* line = x + l * dist;
      const double a = in(line, 2 * k), b = in(line, n - 1 - 2 * k), c = t[4 * k], s = t[4 * k + 1];
      double* z = complex_at(l, k);
      z[0] = a * c - b * s, z[1] = a * s + b * c;
    });
    auto* z = reinterpret_cast<fftw_complex*>(co);
    fftw_execute_dft(static_cast<fftw_plan>(plan_), z, z);
    each(m, [&](std::ptrdiff_t l, int k) {
      const double* v = complex_at(l, k);
      double* line = x + l * dist;
      const double c = t[4 * k + 2], s = t[4 * k + 3];
      out(line, 2 * k, 2 * (v[0] * c - v[1] * s));
      out(line, n - 1 - 2 * k, -2 * (v[0] * s + v[1] * c));
    });
  }
}

}  // namespace fish::ib
