// The transform Poisson solver: for every kind of end it inverts the multigrid's own operator
// (the same stencil and ghosts) to round-off, on grids the multigrid cannot coarsen; it agrees
// with the multigrid where both apply; and its answer is the same bits on any thread count.
#include "fft_poisson.hpp"

#include "ib_poisson_fixture.hpp"

#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <tuple>
#include <type_traits>

namespace fish::ib {
namespace {

// One kind of axis: periodic, or which of its ends hold p = 0.
struct Ends {
  bool periodic, low, high;
  std::string name() const { return periodic ? "periodic" : std::string(low ? "D" : "N") + (high ? "D" : "N"); }
};
const Ends every_kind[] = {{true, false, false}, {false, false, false}, {false, true, true}, {false, false, true}, {false, true, false}};

// A rough field q (every mode present: a fixed pseudo-random sequence), its ghosts by the
// boundary rule, and b = L_h q; with no fixed end q less its mean is the discrete solution.
template <int D>
struct Problem {
  Field q, b;
  double max_q = 0;
};
template <int D>
Problem<D> rough(const Grid<D>& g, const std::array<bool, D>& periodic, const FixedEnds<D>& fixed) {
  Problem<D> pr{Field(g.size, 0.0), Field(g.size, 0.0)};
  unsigned state = 12345;
  double mean = 0;
  bool singular = true;
  for (int d = 0; d < D; ++d) singular = singular && !fixed[d][0] && !fixed[d][1];
  for_each_cell(g, [&](const Cell<D>&, std::size_t k) {
    state = state * 1103515245u + 12345u;
    pr.q[k] = static_cast<double>((state >> 8) & 0xffff) / 65536.0 - 0.5;
    mean += pr.q[k];
  });
  mean /= static_cast<double>(g.cells());
  for_each_cell(g, [&](const Cell<D>&, std::size_t k) {
    if (singular) pr.q[k] -= mean;
    pr.max_q = std::max(pr.max_q, std::abs(pr.q[k]));
  });
  for (const Mirror& m : ghost_mirrors<D>(g, periodic, fixed)) pr.q[m.ghost] = m.sign * pr.q[m.source];
  pr.b = test::laplacian<D>(g, pr.q);
  return pr;
}

using test::max_difference;

// Every pair of kinds on a 2D grid of odd and uneven counts (45 x 38: the multigrid cannot halve
// it once): the rough field back to 1e-11 of its size, the residual the solver reports below
// 1e-12 of max|b| (round-off, amplified by the inverse's condition number, about (n / pi)^2 =
// 200: measured 1e-15 to 1.7e-14 and 5e-16 to 7e-16 over these and the 3D kinds), the ghosts
// the boundary rule's. A wrong transform or eigenvalue would miss by order 1.
TEST(FftPoisson, InvertsTheOperatorForEveryKindOfEnd) {
  const Grid<2> g({45, 38}, 0.1, {-1, 2});
  for (const Ends& x : every_kind)
    for (const Ends& y : every_kind) {
      const std::array<bool, 2> periodic{x.periodic, y.periodic};
      const FixedEnds<2> fixed{{{x.low, x.high}, {y.low, y.high}}};
      const Problem<2> pr = rough<2>(g, periodic, fixed);
      FftPoisson<2> fft(g, periodic, fixed);
      Field p(g.size, 7.0);  // whatever p holds is overwritten
      EXPECT_EQ(fft.solve(p, pr.b), 1);
      std::printf("%s x %s: error %.3g of max|q|, residual %.3g\n", x.name().c_str(), y.name().c_str(), max_difference<2>(g, p, pr.q) / pr.max_q, fft.last_relative_residual());
      EXPECT_LT(max_difference<2>(g, p, pr.q), 1e-11 * pr.max_q) << x.name() << " x " << y.name();
      EXPECT_LT(fft.last_relative_residual(), 1e-12) << x.name() << " x " << y.name();
      EXPECT_EQ(fft.fixed(), x.low || x.high || y.low || y.high);
      for (const Mirror& m : ghost_mirrors<2>(g, periodic, fixed)) ASSERT_EQ(p[m.ghost], m.sign * p[m.source]);
    }
}

TEST(FftPoisson, InvertsTheOperatorIn3D) {
  const Grid<3> g({20, 15, 14}, 0.05);
  for (const Ends& x : {every_kind[0], every_kind[3]})
    for (const Ends& y : {every_kind[1], every_kind[4]})
      for (const Ends& z : {every_kind[0], every_kind[1], every_kind[2]}) {
        const std::array<bool, 3> periodic{x.periodic, y.periodic, z.periodic};
        const FixedEnds<3> fixed{{{x.low, x.high}, {y.low, y.high}, {z.low, z.high}}};
        const Problem<3> pr = rough<3>(g, periodic, fixed);
        FftPoisson<3> fft(g, periodic, fixed);
        Field p(g.size, 0.0);
        fft.solve(p, pr.b);
        std::printf("3D %s x %s x %s: error %.3g, residual %.3g\n", x.name().c_str(), y.name().c_str(), z.name().c_str(), max_difference<3>(g, p, pr.q) / pr.max_q, fft.last_relative_residual());
        EXPECT_LT(max_difference<3>(g, p, pr.q), 1e-11 * pr.max_q) << x.name() << " x " << y.name() << " x " << z.name();
        EXPECT_LT(fft.last_relative_residual(), 1e-12);
      }
}

// A right-hand side with a mean (no solution where the problem is singular): the mean is left
// out, as the multigrid leaves it out, and the answer has zero mean. The rough field plus shift
// solved with the given periodic axes (no fixed end).
template <int D>
void expect_mean_left_out(const Grid<D>& g, const std::array<bool, D>& periodic, double shift) {
  const Problem<D> pr = rough<D>(g, periodic, {});
  Field b = pr.b;
  for_each_cell(g, [&](const Cell<D>&, std::size_t k) { b[k] += shift; });
  FftPoisson<D> fft(g, periodic);
  Field p(g.size, 0.0);
  fft.solve(p, b);
  EXPECT_LT(max_difference<D>(g, p, pr.q), 1e-11 * pr.max_q);
  double mean = 0;
  for_each_cell(g, [&](const Cell<D>&, std::size_t k) { mean += p[k]; });
  EXPECT_LT(std::abs(mean) / static_cast<double>(g.cells()), 1e-15);
  EXPECT_LT(fft.last_relative_residual(), 1e-12);  // judged against b less its mean
}

// Both ways of solving: the last axis periodic (transformed: the constant mode set to 0) and with
// zero gradient at both ends (swept: the constant mode's system pinned and made consistent, its
// solution less its mean), in 2D and 3D (there the constant mode of the two transformed axes).
TEST(FftPoisson, LeavesOutTheMeanOfASingularProblem) {
  for (const bool last_periodic : {true, false}) {
    SCOPED_TRACE(last_periodic ? "last axis periodic" : "last axis swept");
    expect_mean_left_out<2>(Grid<2>({32, 24}, 1.0 / 32), {false, last_periodic}, 3.0);
    expect_mean_left_out<3>(Grid<3>({12, 10, 9}, 0.1), {true, false, last_periodic}, -2.0);
  }
}

// Where both apply (a grid that halves) the multigrid solved to 1e-12 of max|b| and the
// transforms agree to 1e-9 of the answer's size (the multigrid's tolerance, amplified by the
// operator's inverse: measured 9.6e-12).
TEST(FftPoisson, AgreesWithTheMultigrid) {
  const Grid<2> g({64, 32}, 1.0 / 32);
  const std::array<bool, 2> periodic{false, false};
  const FixedEnds<2> fixed{{{false, true}, {false, false}}};
  const Problem<2> pr = rough<2>(g, periodic, fixed);
  Multigrid<2> mg(g, periodic, fixed);
  FftPoisson<2> fft(g, periodic, fixed);
  Field by_mg(g.size, 0.0), by_fft(g.size, 0.0);
  mg.solve(by_mg, pr.b, 1e-12, 100);
  fft.solve(by_fft, pr.b);
  std::printf("fft against multigrid %.3g of max|q|\n", max_difference<2>(g, by_mg, by_fft) / pr.max_q);
  EXPECT_LT(max_difference<2>(g, by_mg, by_fft), 1e-9 * pr.max_q);
}

template <int D>
Field solved_on(int threads, const Grid<D>& g, std::array<bool, D> periodic, FixedEnds<D> fixed) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  const Problem<D> pr = rough<D>(g, periodic, fixed);
  FftPoisson<D> fft(g, periodic, fixed);
  Field p(g.size, 0.0);
  fft.solve(p, pr.b);
  omp_set_num_threads(before);
  return p;
}

// Grids large enough for the parallel loops (at least parallel_min_cells), line counts not a
// multiple of the block of 16 nor mode counts of the sweep's 512: the same bits on 1, 2 and 3
// threads, with the last axis transformed (periodic) and swept.
TEST(FftPoisson, TheSameAnswerOnAnyThreadCount) {
  const Grid<2> g({250, 131}, 0.01);
  const FixedEnds<2> fixed{{{true, false}, {false, false}}};
  for (const bool y_periodic : {true, false}) {
    const Field one = solved_on<2>(1, g, {false, y_periodic}, fixed);
    EXPECT_EQ(one, solved_on<2>(2, g, {false, y_periodic}, fixed)) << y_periodic;
    EXPECT_EQ(one, solved_on<2>(3, g, {false, y_periodic}, fixed)) << y_periodic;
  }
  const Grid<2> wide({1100, 40}, 0.01);  // three sweep tasks, the last one short
  const Field one_wide = solved_on<2>(1, wide, {false, false}, fixed);
  EXPECT_EQ(one_wide, solved_on<2>(2, wide, {false, false}, fixed));
  EXPECT_EQ(one_wide, solved_on<2>(3, wide, {false, false}, fixed));
  const Grid<3> g3({34, 30, 26}, 0.01);
  const Field one3 = solved_on<3>(1, g3, {true, false, false}, {});
  EXPECT_EQ(one3, solved_on<3>(2, g3, {true, false, false}, {}));
  EXPECT_EQ(one3, solved_on<3>(3, g3, {true, false, false}, {}));
}

// Every sample of the answer is written, ghosts and the samples past the first ghost layer (0)
// too, so what p held cannot show: Flow gives the transforms no first guess (flow.cpp,
// start_potential), and a state saved and restored steps to the same bits. p filled with NaN and
// with another solve's answer gives the answer of p = 0 bit for bit, in 2D and 3D, for an axis
// periodic, one with a fixed end and one with none.
TEST(FftPoisson, WritesEverySampleWhateverPHeld) {
  const auto check = [](const auto& g, const auto& periodic, const auto& fixed) {
    constexpr int D = std::tuple_size_v<std::decay_t<decltype(periodic)>>;
    const Problem<D> pr = rough<D>(g, periodic, fixed);
    FftPoisson<D> fft(g, periodic, fixed);
    Field zero(g.size, 0.0), nan(g.size, std::nan("")), before(g.size, 0.0);
    Field other = pr.b;
    for (double& v : other) v *= -3;
    fft.solve(before, other);  // another answer, ghosts and all
    fft.solve(zero, pr.b);
    fft.solve(nan, pr.b);
    fft.solve(before, pr.b);
    EXPECT_EQ(0, std::memcmp(zero.data(), nan.data(), zero.size() * sizeof(double)));
    EXPECT_EQ(0, std::memcmp(zero.data(), before.data(), zero.size() * sizeof(double)));
  };
  check(Grid<2>({45, 38}, 0.1), std::array<bool, 2>{true, false}, FixedEnds<2>{{{false, false}, {false, true}}});
  check(Grid<2>({45, 38}, 0.1), std::array<bool, 2>{false, false}, FixedEnds<2>{});
  check(Grid<3>({12, 10, 9}, 0.1), std::array<bool, 3>{false, true, false}, FixedEnds<3>{{{true, false}, {false, false}, {false, false}}});
}

TEST(FftPoisson, RefusesAPeriodicAxisWithAFixedEnd) {
  const Grid<2> g({8, 8}, 1);
  EXPECT_THROW(FftPoisson<2>(g, {true, false}, FixedEnds<2>{{{true, false}, {false, false}}}), std::invalid_argument);
  FftPoisson<2> fft(g, {true, true});
  Field small(3, 0.0), b(g.size, 0.0);
  EXPECT_THROW(fft.solve(small, b), std::invalid_argument);
}

}  // namespace
}  // namespace fish::ib
