// The line transforms of plugins/ib/line_transform.hpp against FFTW's own r2r transforms, their
// definition: every kind, the lines as rows and as the fast direction, even and odd lengths and
// a block shorter than the rest.
#include "line_transform.hpp"

#include <fftw3.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace fish::ib {
namespace {

struct Kind {
  LineKind kind;
  fftw_r2r_kind reference;
  const char* name;
};
const Kind every_kind[] = {{LineKind::r2hc, FFTW_R2HC, "r2hc"},     {LineKind::hc2r, FFTW_HC2R, "hc2r"},     {LineKind::dct2, FFTW_REDFT10, "dct2"},
                           {LineKind::dct3, FFTW_REDFT01, "dct3"},   {LineKind::dct4, FFTW_REDFT11, "dct4"},  {LineKind::dst2, FFTW_RODFT10, "dst2"},
                           {LineKind::dst3, FFTW_RODFT01, "dst3"},   {LineKind::dst4, FFTW_RODFT11, "dst4"}};

struct Scratch {
  double* p;
  explicit Scratch(std::size_t n) : p(fftw_alloc_real(std::max<std::size_t>(n, 1))) {}
  ~Scratch() { fftw_free(p); }
};

// count lines of n samples inside a buffer with room either side (the transform must not write
// outside its lines), laid out as rows (stride 1, dist n + 3) or as the fast direction (stride
// count + 2, dist 1). The reference: FFTW's r2r of each line alone, copied out. Tolerance 1e-13
// of the largest output: both are round-off apart (measured at most 6.1e-16 of it), a
// wrong twiddle, order or sign would miss by order 1. From 256 samples the real DFT takes the
// DFT route too.
void check(const Kind& k, int n, std::ptrdiff_t count, bool rows) {
  const std::ptrdiff_t stride = rows ? 1 : count + 2, dist = rows ? n + 3 : 1, pad = 5;
  const std::size_t size = static_cast<std::size_t>(pad + (count - 1) * dist + (n - 1) * stride + 1 + pad);
  std::vector<double> x(size);
  unsigned state = 2024u + static_cast<unsigned>(n);
  for (double& v : x) {
    state = state * 1103515245u + 12345u;
    v = static_cast<double>((state >> 8) & 0xffff) / 65536.0 - 0.5;
  }
  std::vector<double> y = x;
  double largest = 0;
  std::vector<std::vector<double>> expected(static_cast<std::size_t>(count), std::vector<double>(static_cast<std::size_t>(n)));
  for (std::ptrdiff_t l = 0; l < count; ++l) {
    std::vector<double>& line = expected[static_cast<std::size_t>(l)];
    for (int j = 0; j < n; ++j) line[static_cast<std::size_t>(j)] = x[static_cast<std::size_t>(pad + l * dist + j * stride)];
    fftw_r2r_kind kind = k.reference;
    fftw_plan p = fftw_plan_r2r_1d(n, line.data(), line.data(), kind, FFTW_ESTIMATE);
    fftw_execute(p);
    fftw_destroy_plan(p);
    for (double v : line) largest = std::max(largest, std::abs(v));
  }
  const LineTransform transform(k.kind, n, stride, dist, count);
  Scratch scratch(transform.scratch_size());
  transform(y.data() + pad, scratch.p);
  double worst = 0;
  std::vector<bool> inside(size, false);
  for (std::ptrdiff_t l = 0; l < count; ++l)
    for (int j = 0; j < n; ++j) {
      const std::size_t at = static_cast<std::size_t>(pad + l * dist + j * stride);
      inside[at] = true;
      worst = std::max(worst, std::abs(y[at] - expected[static_cast<std::size_t>(l)][static_cast<std::size_t>(j)]));
    }
  const std::string what = std::string(k.name) + " n " + std::to_string(n) + " lines " + std::to_string(count) + (rows ? " rows" : " fast");
  EXPECT_LT(worst, 1e-13 * largest) << what;
  for (std::size_t i = 0; i < size; ++i) {
    if (inside[i]) continue;
    ASSERT_EQ(y[i], x[i]) << what << ": wrote outside its lines at " << i;
  }
}

TEST(LineTransform, EveryKindIsFftwsR2rTransform) {
  for (const Kind& k : every_kind)
    for (int n : {1, 2, 3, 4, 5, 8, 15, 16, 38, 45, 64, 96, 127, 256, 257, 300})
      for (std::ptrdiff_t count : {1, 3, 16})
        for (bool rows : {true, false}) check(k, n, count, rows);
}

// Only the DFT route asks for scratch; FFTW's r2r (the real DFT under 256 samples, the
// quarter-wave kinds of odd length, the shortest lines) works in place.
TEST(LineTransform, ScratchOnlyWhereTheDftRouteIsTaken) {
  EXPECT_EQ(LineTransform(LineKind::r2hc, 255, 1, 255, 16).scratch_size(), 0u);
  EXPECT_GT(LineTransform(LineKind::hc2r, 256, 1, 256, 16).scratch_size(), 0u);
  EXPECT_EQ(LineTransform(LineKind::dct4, 45, 1, 45, 16).scratch_size(), 0u);
  EXPECT_GT(LineTransform(LineKind::dct4, 64, 1, 64, 16).scratch_size(), 0u);
  EXPECT_GT(LineTransform(LineKind::dct2, 45, 1, 45, 16).scratch_size(), 0u);
  EXPECT_THROW(LineTransform(LineKind::dct2, 0, 1, 1, 1), std::invalid_argument);
}

}  // namespace
}  // namespace fish::ib
