// The multigrid Poisson solver on manufactured problems: b = L_h p for a smooth p sampled on the
// cells (ghosts by the boundary rule), so the discrete solution is p itself (less its mean).
#include "poisson.hpp"

#include "ib_poisson_fixture.hpp"

#include "body.hpp"
#include "file_bytes.hpp"
#include "fishrun_lib.hpp"
#include "temp_path.hpp"

#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

namespace fish::ib {
namespace {

template <int D, class F>
std::pair<Field, Field> manufactured(const Grid<D>& g, const Multigrid<D>& mg, F&& f) {
  Field p(g.size, 0.0);
  double mean = 0;
  for_each_cell(g, [&](const Cell<D>& c, std::size_t k) {
    std::array<double, D> x;
    for (int d = 0; d < D; ++d) x[d] = g.origin[d] + (c[d] + 0.5) * g.h;
    p[k] = f(x);
    mean += p[k];
  });
  mean /= static_cast<double>(g.cells());
  for_each_cell(g, [&](const Cell<D>&, std::size_t k) { p[k] -= mean; });
  mg.fill_ghosts(g, p);
  return {p, test::laplacian<D>(g, p)};
}

using test::max_difference;

// Periodic: p = sin x cos 2y on [0, 2 pi]^2. The V-cycles needed do not grow with the grid.
TEST(Multigrid, PeriodicSolutionInCyclesIndependentOfTheGrid) {
  std::vector<int> cycles;
  for (int n : {32, 64, 128}) {
    const Grid<2> g({n, n}, 2 * M_PI / n);
    Multigrid<2> mg(g, {true, true});
    auto [exact, b] = manufactured<2>(g, mg, [](const std::array<double, 2>& x) { return std::sin(x[0]) * std::cos(2 * x[1]); });
    Field p(g.size, 0.0);
    cycles.push_back(mg.solve(p, b, 1e-10, 50));
    EXPECT_LT(max_difference(g, p, exact), 1e-8) << n;
    EXPECT_LT(mg.last_residual(), 1e-10 * 5.0);  // the stop rule: tolerance x max|b|, max|b| <= 5 (eigenvalue 1 + 2^2)
  }
  for (int c : cycles) EXPECT_LE(c, 12);
  EXPECT_LE(cycles.back(), cycles.front() + 2);
}

// Zero-gradient ends: p = cos x cos y on [0, pi]^2 (its normal derivative vanishes on the walls);
// and 3D, mixed: periodic in x, walls in y and z.
TEST(Multigrid, NeumannAndThreeDimensions) {
  const Grid<2> g({48, 48}, M_PI / 48);
  Multigrid<2> mg(g, {false, false});
  auto [exact, b] = manufactured<2>(g, mg, [](const std::array<double, 2>& x) { return std::cos(x[0]) * std::cos(x[1]); });
  Field p(g.size, 0.0);
  EXPECT_LE(mg.solve(p, b, 1e-10, 50), 15);
  EXPECT_LT(max_difference(g, p, exact), 1e-8);

  const Grid<3> g3({32, 16, 16}, M_PI / 16);
  Multigrid<3> mg3(g3, {true, false, false});
  auto [e3, b3] = manufactured<3>(g3, mg3, [](const std::array<double, 3>& x) {
    return std::sin(x[0]) * std::cos(x[1]) * std::cos(2 * x[2]);
  });
  Field p3(g3.size, 0.0);
  EXPECT_LE(mg3.solve(p3, b3, 1e-10, 50), 15);
  EXPECT_LT(max_difference(g3, p3, e3), 1e-8);
}

// The fractions chi_at(x, h) gives on each face (x from the grid's centre), one ghost layer.
template <int D, class Chi>
std::array<Field, D> face_fractions(const Grid<D>& g, Chi chi_at) {
  std::array<Field, D> chi;
  for (auto& c : chi) c.assign(g.size, 0.0);
  Cell<D> lo, hi;
  for (int d = 0; d < D; ++d) lo[d] = -1, hi[d] = g.n[d];
  for (int d = 0; d < D; ++d)  // the face at the low side of each cell along d
    for_each_in_box<D>(lo, hi, [&](const Cell<D>& c) {
      std::array<double, D> x;
      for (int e = 0; e < D; ++e) x[e] = (c[e] + (d == e ? 0.0 : 0.5) - 0.5 * g.n[e]) * g.h;
      chi[d][g.at(c)] = chi_at(x, g.h);
    });
  return chi;
}

// Variable coefficients (the weighted projection): div(beta grad p) = b, beta = 1 - chi, around
// a solid of face fractions chi, against the discrete operator's own exact solution (b from a
// smooth p by the same flux form, anything in the cells with no open face): to 1e-10 within
// max_cycles V-cycles, the answer p on the open cells (up to a constant).
// With a fixed end (p = 0 there) the answer itself, no constant free.
template <int D>
void solid(const Grid<D>& g, std::array<bool, D> periodic, const std::array<Field, D>& chi, int max_cycles, FixedEnds<D> fixed = {}) {
  const int n = g.n[0];
  Multigrid<D> mg(g, periodic, fixed);
  Field exact(g.size, 0.0), b(g.size, 0.0);
  for_each_cell(g, [&](const Cell<D>& c, std::size_t k) {
    exact[k] = std::sin(2 * M_PI * (c[0] + 0.5) / g.n[0]) * std::cos(4 * M_PI * (c[1] + 0.5) / g.n[1]);
    if constexpr (D == 3) exact[k] *= std::cos(2 * M_PI * (c[2] + 0.5) / g.n[2]);
  });
  mg.fill_ghosts(g, exact);
  std::vector<char> open(g.size, 0);
  for_each_cell(g, [&](const Cell<D>&, std::size_t k) {
    double lap = 0, diag = 0;
    for (int d = 0; d < D; ++d) {
      const std::size_t s = static_cast<std::size_t>(g.stride[d]);
      const double bh = 1 - chi[d][k + s], bl = 1 - chi[d][k];
      lap += bh * (exact[k + s] - exact[k]) - bl * (exact[k] - exact[k - s]), diag += bh + bl;
    }
    open[k] = diag > 0;
    b[k] = open[k] ? lap / (g.h * g.h) : 0.0;
  });
  mg.set_solid(&chi);
  // A cell wholly inside the solid has no equation: whatever its right-hand side holds (an
  // articulated body's own divergence where its links overlap) must not change the answer.
  for (double inside : {0.0, 3.0}) {
    for_each_cell(g, [&](const Cell<D>&, std::size_t k) {
      if (!open[k]) b[k] = inside;
    });
    Field p(g.size, 0.0);
    const int cycles = mg.solve(p, b, 1e-10, 60);
    // The solve's own stop: tolerance x max |b - mean| over the open cells (the mean nearly 0, so
    // 1 % of room). For the balls (max |b| 5.0-5.9) this is tighter than the 1e-9 it replaces.
    double largest = 0;
    for_each_cell(g, [&](const Cell<D>&, std::size_t k) {
      if (open[k]) largest = std::max(largest, std::abs(b[k]));
    });
    EXPECT_LT(mg.last_residual(), 1e-10 * 1.01 * largest) << D << "D " << n << " " << inside;
    EXPECT_LE(cycles, max_cycles) << D << "D " << n << " " << inside;
    double mean_p = 0, mean_e = 0, count = 0;
    for_each_cell(g, [&](const Cell<D>&, std::size_t k) {
      if (open[k] && !mg.fixed()) mean_p += p[k], mean_e += exact[k];
      count += open[k] ? 1 : 0;
    });
    double error = 0;
    for_each_cell(g, [&](const Cell<D>&, std::size_t k) {
      if (open[k]) error = std::max(error, std::abs((p[k] - mean_p / count) - (exact[k] - mean_e / count)));
    });
    EXPECT_LT(error, 1e-7) << D << "D " << n << " " << inside;
    std::printf("%dD n = %d, b = %g in the solid: %d V-cycles, max error %.2e\n", D, n, inside, cycles, error);
  }
}

// A ball of radius 1.2, chi ramping from 1 to 0 over 0.4 across its surface.
template <int D>
double ball(const std::array<double, D>& x, double) {
  double r2 = 0;
  for (double xe : x) r2 += xe * xe;
  return std::clamp((1.2 - std::sqrt(r2)) / 0.4, 0.0, 1.0);
}

// A ball in a periodic 2 pi box. Measured: 8 and 9 V-cycles (2D, n = 64 and 128), 6 and 7 (3D,
// n = 32 and 64); bound 12.
template <int D>
void periodic_ball(int n) {
  Cell<D> cells;
  cells.fill(n);
  const Grid<D> g(cells, 2 * M_PI / n);
  std::array<bool, D> periodic;
  periodic.fill(true);
  solid<D>(g, periodic, face_fractions(g, ball<D>), 12);
}

TEST(Multigrid, VariableCoefficientsAroundASolidDisc) {
  for (int n : {64, 128}) periodic_ball<2>(n);
}

TEST(Multigrid, VariableCoefficientsAroundASolidSphere) {
  for (int n : {32, 64}) periodic_ball<3>(n);
}

// The loops split rows among threads (red-black smoothing, its planes' runs and the black
// half-sweeps that wait for the neighbouring runs, residual with its max, transfers): the answer
// must not depend on the thread count, bit for bit, with and without a periodic wrap on the last
// axis, and with variable coefficients (the cells next to a solid take their own stencil plane
// by plane).
template <int D>
Field solved_on(int threads, const Grid<D>& g, std::array<bool, D> periodic, bool with_solid = false) {
  Multigrid<D> mg(g, periodic);
  auto [exact, b] = manufactured<D>(g, mg, [](const std::array<double, D>& x) {
    double v = std::sin(x[0] + 0.3);
    for (int d = 1; d < D; ++d) v *= std::cos((d + 1) * x[d]) + 0.1 * x[d];
    return v;
  });
  const auto chi = face_fractions(g, [&](const std::array<double, D>& x, double) {
    double r2 = 0;
    for (double xe : x) r2 += xe * xe;
    return std::clamp((0.25 * g.n[0] * g.h - std::sqrt(r2)) / (2 * g.h), 0.0, 1.0);
  });
  if (with_solid) mg.set_solid(&chi);
  Field p(g.size, 0.0);
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  mg.solve(p, b, 1e-9, 3);
  omp_set_num_threads(before);
  return p;
}

TEST(Multigrid, TheSameAnswerOnAnyThreadCount) {
  const Grid<2> g({256, 128}, M_PI / 64);
  const Grid<3> g3({32, 32, 32}, M_PI / 16);
  for (const bool with_solid : {false, true})
    for (const bool wrap : {true, false}) {
      const auto one = solved_on<2>(1, g, {false, wrap}, with_solid);
      EXPECT_EQ(one, solved_on<2>(2, g, {false, wrap}, with_solid)) << with_solid << wrap;
      EXPECT_EQ(one, solved_on<2>(3, g, {false, wrap}, with_solid)) << with_solid << wrap;
      const auto one3 = solved_on<3>(1, g3, {true, false, wrap}, with_solid);
      EXPECT_EQ(one3, solved_on<3>(2, g3, {true, false, wrap}, with_solid)) << with_solid << wrap;
      EXPECT_EQ(one3, solved_on<3>(3, g3, {true, false, wrap}, with_solid)) << with_solid << wrap;
      EXPECT_EQ(one3, solved_on<3>(5, g3, {true, false, wrap}, with_solid)) << with_solid << wrap;
    }
}

// The same through a run: the passive flapping wing (examples/passive-flapping, two thin moving
// ellipses near the thread split of the planes) on the weighted projection, 25 steps on two
// threads, four times, each byte for byte the one-thread run's series. A thread's red half-sweep
// runs while another's black one does, and until 2026-12-24 the two colours' cells next to a solid
// kept their new values in the same slots: when one thread lagged behind the other they wrote each
// other's, and every run on two threads came out different in the last digits (measured: 8 runs, 8
// different series). The lag is the machine's (a thread woken late), so a test can only make it
// likely: on the old code, on two cores, 3 and then 2 of the 4 two-thread runs differed.
TEST(Multigrid, TheWeightedProjectionGivesTheSameBitsOnTwoThreadsRunAfterRun) {
  const std::string example = std::string(FISHKIT_SOURCE_DIR) + "/examples/passive-flapping/case.yaml";
  const auto series = [&](int threads, int run) {
    const std::filesystem::path dir = fish::test::temp_folder("weighted_bits_" + std::to_string(threads) + "_" + std::to_string(run));
    std::ostringstream out, err;
    const int code = apps::fishrun_main({example, "-q", "--force", "-o", dir.string(), "--steps", "25", "-s",
                                         "backends.ib.projection=weighted", "-s", "backends.ib.threads=" + std::to_string(threads)},
                                        out, err);
    EXPECT_EQ(code, 0) << err.str();
    return fish::test::file_bytes(dir / "series.csv");
  };
  const std::string one = series(1, 0);
  ASSERT_GT(one.size(), 1000u);
  for (int run = 1; run <= 4; ++run) EXPECT_EQ(one, series(2, run)) << "run " << run;
}

// A thin ellipse as the backend rasterises it (0.08 m by 0.008 m, 5.3 cells thick, centred in a
// 0.3 m box of 200^2 cells with zero-gradient ends): V-cycles alone settle to a factor of about
// 0.63 a cycle (measured: 38 cycles to 1e-10), so solve hands over to conjugate gradients
// preconditioned by them (krylov): measured 10; bound 14.
TEST(Multigrid, VariableCoefficientsAroundAThinEllipse) {
  const Grid<2> g({200, 200}, 0.0015, {-0.15, -0.15});
  std::vector<Vec> v;
  std::vector<std::array<std::int64_t, 3>> e;
  const int sides = 256;
  for (int i = 0; i < sides; ++i) {
    v.push_back({0.04 * std::cos(2 * M_PI * i / sides), 0.004 * std::sin(2 * M_PI * i / sides), 0});
    e.push_back({i, (i + 1) % sides, 0});
  }
  Bodies<2> bodies(g, {Shape::of(2, v, e)}, 0);
  bodies.place(0, {Placement{}});
  solid<2>(g, {false, false}, bodies.fractions(), 14);
}

// A fixed end (an ambient-pressure end: p = 0 on the end face, the ghost the negative of the cell
// inside, at every level): p = sin(pi x / 2) cos(pi y) on [0, 1]^2, zero at x = 0 and of zero
// normal derivative on the other ends, L p = -(5/4) pi^2 p, solved on three grids. The
// Laplacian and the end's rule are second order, so the error vs the continuous p must fall by
// 4 per halving (bound: observed order 1.9). The V-cycles (from zero to 1e-10) grow by one a
// level, as the periodic test allows (measured 11 / 12 / 13 at n = 16 / 32 / 64, 3D 12 / 13):
// bound 14, and at most 2 more on the finest grid than on the coarsest. No mean is taken out: the answer is p itself. And 3D, the high z end fixed: p = cos(pi
// x) cos(pi y) cos(pi z / 2).
TEST(Multigrid, AFixedEndHoldsZeroAtSecondOrder) {
  std::vector<int> cycles2, cycles3;
  const auto run = [&](auto dim, int n, auto f, double lap_factor, FixedEnds<decltype(dim)::value> fixed) {
    constexpr int D = decltype(dim)::value;
    Cell<D> cells;
    cells.fill(n);
    const Grid<D> g(cells, 1.0 / n);
    std::array<bool, D> periodic{};
    Multigrid<D> mg(g, periodic, fixed);
    EXPECT_TRUE(mg.fixed());
    Field exact(g.size, 0.0), b(g.size, 0.0), p(g.size, 0.0);
    for_each_cell(g, [&](const Cell<D>& c, std::size_t k) {
      std::array<double, D> x;
      for (int d = 0; d < D; ++d) x[d] = (c[d] + 0.5) * g.h;
      exact[k] = f(x), b[k] = lap_factor * exact[k];
    });
    const int cycles = mg.solve(p, b, 1e-10, 50);
    EXPECT_LE(cycles, 14) << D << "D n = " << n;
    EXPECT_TRUE(mg.last_converged());
    (D == 2 ? cycles2 : cycles3).push_back(cycles);
    std::printf("%dD n = %d: %d V-cycles, max error %.3e\n", D, n, cycles, max_difference(g, p, exact));
    return max_difference(g, p, exact);
  };
  const double pi2 = M_PI * M_PI;
  std::vector<double> errors;
  for (int n : {16, 32, 64})
    errors.push_back(run(std::integral_constant<int, 2>{}, n,
                         [](const std::array<double, 2>& x) { return std::sin(M_PI * x[0] / 2) * std::cos(M_PI * x[1]); }, -1.25 * pi2,
                         FixedEnds<2>{{{true, false}, {false, false}}}));
  for (std::size_t i = 1; i < errors.size(); ++i) EXPECT_GT(std::log2(errors[i - 1] / errors[i]), 1.9) << i;
  std::vector<double> errors3;
  for (int n : {16, 32})
    errors3.push_back(run(std::integral_constant<int, 3>{}, n,
                          [](const std::array<double, 3>& x) { return std::cos(M_PI * x[0]) * std::cos(M_PI * x[1]) * std::cos(M_PI * x[2] / 2); },
                          -2.25 * pi2, FixedEnds<3>{{{false, false}, {false, false}, {false, true}}}));
  EXPECT_GT(std::log2(errors3[0] / errors3[1]), 1.9);
  EXPECT_LE(cycles2.back(), cycles2.front() + 2);
  EXPECT_LE(cycles3.back(), cycles3.front() + 2);
  // Fixing an end of a periodic axis is a contradiction, refused.
  EXPECT_THROW(Multigrid<2>(Grid<2>({8, 8}, 0.125), {true, false}, FixedEnds<2>{{{false, true}, {false, false}}}), std::invalid_argument);
}

// The weighted projection's operator with a fixed end: a disc in a box whose high x end holds
// p = 0 (2D), a sphere with the low y end fixed (3D); the discrete solution to 1e-7 with no
// constant removed. Bound on the V-cycles: the periodic ball's 12.
TEST(Multigrid, VariableCoefficientsWithAFixedEnd) {
  for (int n : {64, 128}) {
    const Grid<2> g({n, n}, 2 * M_PI / n);
    solid<2>(g, {false, false}, face_fractions(g, ball<2>), 12, FixedEnds<2>{{{false, true}, {false, false}}});
  }
  const Grid<3> g3({32, 32, 32}, 2 * M_PI / 32);
  solid<3>(g3, {false, false, false}, face_fractions(g3, ball<3>), 12, FixedEnds<3>{{{false, false}, {true, false}, {false, false}}});
}

// A tolerance below round-off cannot be met: the solve says so (last_converged false, the
// relative residual it left) and leaves the best answer it had. With variable coefficients the
// V-cycles stall at the floor and hand over to conjugate gradients, whose directions are noise
// there: before the guard (krylov keeps the answer it was handed if it ends worse) the residual
// grew by the 100th cycle to 1.6e-10 of max|b| here (measured; 1e-13 leaves 1.9e-14; the cylinder
// wake's first step went to 1.2e-7). Now 2.8e-14. Bound: the residual a reachable 1e-13 leaves,
// times 10 (the floor's own scatter); the same solve at 1e-10 converges and says so.
TEST(Multigrid, AnUnreachableToleranceLeavesTheBestAnswerItHadAndSaysSo) {
  const Grid<2> g({64, 64}, 2 * M_PI / 64);
  Multigrid<2> mg(g, {true, true});
  auto [exact, b] = manufactured<2>(g, mg, [](const std::array<double, 2>& x) { return std::sin(x[0]) * std::cos(2 * x[1]); });
  const auto chi = face_fractions(g, ball<2>);
  mg.set_solid(&chi);
  const auto solved = [&](double tolerance) {
    Field p(g.size, 0.0);
    mg.solve(p, b, tolerance, 100);
    return std::pair{mg.last_converged(), mg.last_relative_residual()};
  };
  const auto [reached, floor] = solved(1e-13);
  ASSERT_TRUE(reached);
  const auto [met, left] = solved(1e-30);
  EXPECT_FALSE(met);
  EXPECT_GT(left, 0.0);
  EXPECT_LT(left, 10 * std::max(floor, 1e-16));
  const auto [ten, ten_left] = solved(1e-10);
  EXPECT_TRUE(ten);
  EXPECT_LE(ten_left, 1e-10);
  std::printf("relative residual: %.2e at tolerance 1e-13, %.2e at 1e-30, %.2e at 1e-10\n", floor, left, ten_left);
}

}  // namespace
}  // namespace fish::ib
