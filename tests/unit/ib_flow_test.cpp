// The periodic Navier-Stokes step on the Taylor-Green vortex u = sin x cos y e^(-2 nu t),
// v = -cos x sin y e^(-2 nu t), an exact solution on [0, 2 pi]^2: the velocity error falls at
// second order under refinement (issue 7: observed order >= 1.8 over three grids), the field
// stays divergence-free, and the kinetic energy decays as e^(-4 nu t).
#include "flow.hpp"

#include <gtest/gtest.h>

#include "exact_flow.hpp"

#include <cmath>
#include <memory>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace fish::ib {
namespace {

// The Taylor-Green vortex (uniform along z in 3D, w = 0; tests/validate/exact_flow.hpp) run to
// `end` at dt = 0.2 h: the largest face error, the field divergence-free.
template <int D>
double error_after(int n, double nu, double end, bool fft = false) {
  Cell<D> cells;
  cells[0] = cells[1] = n;
  if constexpr (D == 3) cells[2] = 4;
  Flow<D> f(Grid<D>(cells, 2 * M_PI / n), nu, {}, 1e-10, fft ? PressureSolver::fft : PressureSolver::multigrid);
  const double e = exact::largest_error_after<D>(f, exact::taylor_green<D>(nu), end, 1, 0.2);
  EXPECT_LT(f.max_divergence(), 1e-8) << n;
  return e;
}

template <int D>
void check_order(std::array<int, 3> grids, bool fft = false) {
  std::vector<double> errors;
  for (int n : grids) errors.push_back(error_after<D>(n, 0.1, 1.0, fft));
  for (int k = 1; k < 3; ++k) {
    const double order = std::log2(errors[k - 1] / errors[k]);
    std::printf("%dD Taylor-Green velocity error %.3e -> %.3e: order %.3f%s\n", D, errors[k - 1], errors[k], order, fft ? " (fft)" : "");
    EXPECT_GE(order, 1.8);
  }
}

TEST(Flow, TaylorGreenSecondOrder2D) { check_order<2>({16, 32, 64}); }

// The projections solved by transforms instead of V-cycles: the same order (measured 1.975 and
// 1.994 in 2D, 1.896 and 1.975 in 3D, as with the multigrid), the same error to 1e-6 of it (the
// multigrid's tolerance is 1e-10 of max|div u*| a projection).
TEST(Flow, TaylorGreenSecondOrderWithTheFftPressureSolver) {
  check_order<2>({16, 32, 64}, true);
  check_order<3>({8, 16, 32}, true);
  EXPECT_NEAR(error_after<2>(32, 0.1, 1.0, true), error_after<2>(32, 0.1, 1.0), 1e-6 * error_after<2>(32, 0.1, 1.0));
}

TEST(Flow, TheFftPressureSolverRefusesABodysVariableCoefficients) {
  Flow<2> f(Grid<2>({16, 16}, 1.0 / 16), 0.01, {}, 1e-10, PressureSolver::fft);
  const std::array<Field, 2> chi{Field(f.grid().size, 0.0), Field(f.grid().size, 0.0)};
  EXPECT_THROW(f.set_solid(&chi), std::logic_error);
  f.set_solid(nullptr);  // the plain projection stays allowed
  EXPECT_TRUE(f.fft_pressure());
}
// The same vortex in a 3D box 4 cells deep (the 3D code path; coarser grids for the suite's time).
TEST(Flow, TaylorGreenSecondOrder3D) { check_order<3>({8, 16, 32}); }

// The kinetic energy of the vortex decays as e^(-4 nu t); convection neither adds nor removes any.
TEST(Flow, KineticEnergyDecaysAtTheViscousRate) {
  const double nu = 0.05;
  Flow<2> f(Grid<2>({48, 48}, 2 * M_PI / 48), nu);
  exact::sample<2>(f.grid(), exact::taylor_green<2>(nu), 0, f.velocity());
  const auto energy = [&] {
    double e = 0;
    for (int d = 0; d < 2; ++d)
      for_each_cell(f.grid(), [&](const Cell<2>&, std::size_t k) { e += 0.5 * f.velocity().u[d][k] * f.velocity().u[d][k]; });
    return e;
  };
  const double e0 = energy(), dt = 0.02;
  double previous = e0;
  for (int s = 1; s <= 50; ++s) {
    f.step(dt);
    const double e = energy();
    EXPECT_LT(e, previous);
    previous = e;
  }
  EXPECT_NEAR(previous / e0, std::exp(-4 * nu * 1.0), 2e-3);
}

// The CFL limit's speed is the largest |u_d - frame_d| over the cells' faces (the ghosts not
// counted), exactly: on grids large enough for the parallel loops, with the fastest face moved to
// a row's last cell, the last row and the first cell, and faster ghosts around.
template <int D>
void check_max_speed(const Cell<D>& cells) {
  Flow<D> f(Grid<D>(cells, 0.01), 1e-3);
  const Grid<D>& g = f.grid();
  ASSERT_GE(g.cells(), parallel_min_cells);
  f.set_frame_velocity(0.25);
  for (int d = 0; d < D; ++d)
    for_each_sample(g, [&](const Cell<D>&, std::size_t k) { f.velocity().u[d][k] = 50.0 + d; });  // the ghosts' speed
  const auto brute = [&] {
    double m = 0;
    for (int d = 0; d < D; ++d)
      for_each_cell(g, [&](const Cell<D>&, std::size_t k) { m = std::max(m, std::abs(f.velocity().u[d][k] - (d == 0 ? 0.25 : 0.0))); });
    return m;
  };
  for_each_cell(g, [&](const Cell<D>& c, std::size_t k) {
    for (int d = 0; d < D; ++d) f.velocity().u[d][k] = std::sin(0.37 * (c[0] + 3 * c[1]) + 1.3 * d + (D == 3 ? 0.11 * c[D - 1] : 0.0));
  });
  EXPECT_EQ(f.max_speed(), brute());
  Cell<D> last_in_row{}, last{};
  last_in_row[0] = g.n[0] - 1, last_in_row[1] = 3;
  for (int d = 0; d < D; ++d) last[d] = g.n[d] - 1;
  const std::array<std::pair<Cell<D>, double>, 3> fastest{{{last_in_row, -2.5}, {last, 3.5}, {Cell<D>{}, -4.75}}};
  int component = 0;
  for (const auto& [c, speed] : fastest) {
    const int d = component++ % D;
    f.velocity().u[d][g.at(c)] = speed;
    EXPECT_EQ(f.max_speed(), brute());
    EXPECT_EQ(f.max_speed(), std::abs(speed - (d == 0 ? 0.25 : 0.0)));
  }
}

TEST(Flow, MaxSpeedIsTheFastestFaceRelativeToTheGrid) {
  check_max_speed<2>({256, 128});
  check_max_speed<3>({32, 24, 24});
}

}  // namespace
}  // namespace fish::ib

using namespace fish::ib;

// Boundaries: a uniform stream through an inlet and a convective outlet between slip walls is an
// exact steady solution of the discrete equations (to round-off).
TEST(FlowBoundaries, AUniformStreamPassesThrough) {
  std::array<Boundary<2>, 2> b{Boundary<2>::of(Side::inlet, Side::outlet), Boundary<2>::of(Side::slip, Side::slip)};
  b[0].low.velocity = {0.7, 0};
  Flow<2> f(Grid<2>({32, 16}, 1.0 / 16), 0.01, b);
  for (auto& x : f.velocity().u[0]) x = 0.7;
  for (int s = 0; s < 20; ++s) f.step(0.01);
  double worst = 0;
  for_each_cell(f.grid(), [&](const Cell<2>&, std::size_t k) {
    worst = std::max({worst, std::abs(f.velocity().u[0][k] - 0.7), std::abs(f.velocity().u[1][k])});
  });
  EXPECT_LT(worst, 1e-10);
  // In a grid translating at 0.3 along x (the ALE form), the same stream is still steady.
  f.set_frame_velocity(0.3);
  for (int s = 0; s < 20; ++s) f.step(0.01);
  for_each_cell(f.grid(), [&](const Cell<2>&, std::size_t k) { worst = std::max(worst, std::abs(f.velocity().u[0][k] - 0.7)); });
  EXPECT_LT(worst, 1e-10);
}

// Plane Poiseuille flow: a parabolic inlet between no-slip walls develops into the parabola at the
// outlet, u_max = 1.5 x the mean; the outlet's flux equals the inlet's to round-off (the flux
// correction), and the flow stays divergence-free. 16 cells across: the centre-line speed within
// 1 % (second order: (h / H)^2 ~ 0.4 %).
TEST(FlowBoundaries, PoiseuilleFlowDevelopsInAChannel) {
  const int ny = 16;
  const double H = 1, U = 1, nu = 0.1;
  std::array<Boundary<2>, 2> b{Boundary<2>::of(Side::inlet, Side::outlet), Boundary<2>::wall()};
  b[0].low.profile = [&](const std::array<double, 2>& x) { return std::array<double, 2>{6 * U * x[1] * (H - x[1]) / (H * H), 0}; };
  Flow<2> f(Grid<2>({32, ny}, H / ny), nu, b);
  const double dt = f.stable_dt(0.4, 1.5 * U);
  for (int s = 0; s < static_cast<int>(3.0 / dt); ++s) f.step(dt);
  const Grid<2>& g = f.grid();
  double in = 0, out = 0;
  for (int j = 0; j < ny; ++j) in += f.velocity().u[0][g.at({0, j})], out += f.velocity().u[0][g.at({32, j})];
  EXPECT_NEAR(out, in, 1e-10 * in);
  EXPECT_NEAR(in * g.h, U * H, 2e-2);  // the discrete parabola's flux (midpoint rule)
  const double centre = 0.5 * (f.velocity().u[0][g.at({28, ny / 2 - 1})] + f.velocity().u[0][g.at({28, ny / 2})]);
  const double y = (ny / 2 - 0.5) * g.h;  // the two samples straddle the centre line
  EXPECT_NEAR(centre, 6 * U * y * (H - y), 0.01 * 1.5 * U);
  EXPECT_LT(f.max_divergence(), 1e-6);
}

// The position (x, y) of sample c of component d of a 2D grid with its origin at 0: its face.
std::array<double, 2> face_at(const Grid<2>& g, const Cell<2>& c, int d) {
  return {(c[0] + (d == 0 ? 0.0 : 0.5)) * g.h, (c[1] + (d == 1 ? 0.0 : 0.5)) * g.h};
}

// Sets every sample of f's velocity to field(x, y, component) at its position, then projects it.
template <class F>
void set_projected(Flow<2>& f, F field) {
  const Grid<2>& g = f.grid();
  for (int d = 0; d < 2; ++d)
    for_each_sample(g, [&](const Cell<2>& c, std::size_t k) {
      const auto [x, y] = face_at(g, c, d);
      f.velocity().u[d][k] = field(x, y, d);
    });
  f.project(f.velocity(), 1);
}

// The kinetic energy of the disturbance to a unit stream along x (the sum over the faces of
// (u - 1)^2 + v^2), and the fastest component seen.
double disturbance(const Flow<2>& f, double* fastest = nullptr) {
  double e = 0, top = 0;
  for_each_cell(f.grid(), [&](const Cell<2>&, std::size_t k) {
    const double u = f.velocity().u[0][k], v = f.velocity().u[1][k];
    e += (u - 1) * (u - 1) + v * v, top = std::max({top, std::abs(u), std::abs(v)});
  });
  if (fastest) *fastest = top;
  return e;
}

// A convective outlet lets a disturbance leave: a vortex carried by a uniform stream out of the
// domain leaves the stream behind it (the kinetic energy of the disturbance falls below 1 % of its
// start once it has crossed the outlet).
TEST(FlowBoundaries, AVortexLeavesThroughTheOutlet) {
  std::array<Boundary<2>, 2> b{Boundary<2>::of(Side::inlet, Side::outlet), Boundary<2>::of(Side::slip, Side::slip)};
  b[0].low.velocity = {1, 0};
  Flow<2> f(Grid<2>({64, 32}, 1.0 / 32), 1e-3, b);
  const auto vortex = [](double x, double y, int d) {
    const double dx = x - 0.8, dy = y - 0.5, e = 0.2 * std::exp(-(dx * dx + dy * dy) / 0.01);
    return d == 0 ? 1 - e * dy / 0.1 : e * dx / 0.1;
  };
  set_projected(f, vortex);
  const double start = disturbance(f);
  const double dt = f.stable_dt(0.4, 1.2);
  for (int s = 0; s < static_cast<int>(2.0 / dt); ++s) f.step(dt);
  EXPECT_LT(disturbance(f), 0.01 * start);
}

// An outlet lets nothing in: a shear flow leaving through the upper half of the outlet and
// trying to enter through its lower half has the lower half's faces held at no flux relative to
// the grid (0, or the frame's velocity in a translating grid) and counted, the upper half's
// flowing out and carrying the inlet's whole flux.
TEST(FlowBoundaries, AnOutletLetsNothingIn) {
  for (const double frame : {0.0, 0.3}) {
    std::array<Boundary<2>, 2> b{Boundary<2>::of(Side::inlet, Side::outlet), Boundary<2>::of(Side::slip, Side::slip)};
    b[0].low.velocity = {frame + 0.2, 0};
    Flow<2> f(Grid<2>({32, 16}, 1.0 / 16), 0.01, b);
    f.set_frame_velocity(frame);
    const Grid<2>& g = f.grid();
    for_each_sample(g, [&](const Cell<2>& c, std::size_t k) { f.velocity().u[0][k] = frame + (c[1] < 8 ? -0.5 : 0.5); });
    f.step(0.01);
    EXPECT_EQ(f.last_held_outlet_faces(), 8u) << frame;
    // The inflow refused: the lower half's 0.5 towards the inside (uniform along x, so the upwind
    // step leaves it as it was), at the high x end.
    EXPECT_NEAR(f.last_refused_inflow().speed, 0.5, 1e-15) << frame;
    EXPECT_EQ(f.last_refused_inflow().axis, 0);
    EXPECT_EQ(f.last_refused_inflow().side, 1);
    double in = 0, out = 0;
    for (int j = 0; j < 16; ++j) {
      const double v = f.velocity().u[0][g.at({32, j})];
      if (j < 8) EXPECT_EQ(v, frame) << j;
      else EXPECT_GT(v, frame + 0.2) << j;
      in += f.velocity().u[0][g.at({0, j})] - frame, out += v - frame;
    }
    EXPECT_NEAR(out, in, 1e-12);
    EXPECT_LT(f.max_divergence(), 1e-8);
  }
}

// The same in 3D at the low end of z: a shear flow along z leaving through the outlet where x < 4
// and trying to enter where x >= 4 has those 32 faces held at no flux, the others carrying the
// inlet's whole flux.
TEST(FlowBoundaries, AnOutletLetsNothingInAtTheLowEndOfAnyAxis) {
  std::array<Boundary<3>, 3> b{Boundary<3>::of(Side::slip, Side::slip), Boundary<3>::of(Side::slip, Side::slip),
                               Boundary<3>::of(Side::outlet, Side::inlet)};
  b[2].high.velocity = {0, 0, -0.2};
  Flow<3> f(Grid<3>({8, 8, 16}, 1.0 / 8), 0.01, b);
  const Grid<3>& g = f.grid();
  for_each_sample(g, [&](const Cell<3>& c, std::size_t k) { f.velocity().u[2][k] = c[0] < 4 ? -0.5 : 0.5; });
  f.step(0.01);
  EXPECT_EQ(f.last_held_outlet_faces(), 32u);
  EXPECT_NEAR(f.last_refused_inflow().speed, 0.5, 1e-15);
  EXPECT_EQ(f.last_refused_inflow().axis, 2);
  EXPECT_EQ(f.last_refused_inflow().side, 0);
  double in = 0, out = 0;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) {
      const double v = f.velocity().u[2][g.at({i, j, 0})];
      if (i >= 4) EXPECT_EQ(v, 0.0) << i << " " << j;
      else EXPECT_LT(v, -0.2) << i << " " << j;
      in -= f.velocity().u[2][g.at({i, j, 16})], out -= v;
    }
  EXPECT_NEAR(out, in, 1e-12);
  EXPECT_LT(f.max_divergence(), 1e-8);
}

// In a box closed everywhere else an outlet carries no net flux, so its convective speed is 0 and
// its normal velocity stays at the still start's 0, its tangential velocities zero-gradient: it
// is a slip wall, to the bit (the three-link swimmer's and the passive flapping plate's right
// ends, man fishkit-ib). A disc stirred at 2 rad/s near the end, 40 steps from rest: every face
// and ghost the same bits but the normal component's ghost past the end.
// A 32 x 32 box of walls but its right end (right), the disc of radius 0.1 at (0.8, 0.5) stirred
// at 2 rad/s (its faces' velocity set before each projection), 40 steps of 0.01 from rest.
std::unique_ptr<Flow<2>> stirred_near_the_end(Side right, bool fft = false) {
  std::array<Boundary<2>, 2> b{Boundary<2>::of(Side::wall, right), Boundary<2>::wall()};
  auto f = std::make_unique<Flow<2>>(Grid<2>({32, 32}, 1.0 / 32), 0.01, b, 1e-10, fft ? PressureSolver::fft : PressureSolver::multigrid);
  const Grid<2>& g = f->grid();
  const auto stir = [&](Staggered<2>& u, double) {
    for (int d = 0; d < 2; ++d)
      for_each_sample(g, [&](const Cell<2>& c, std::size_t k) {
        const auto [fx, fy] = face_at(g, c, d);
        const double x = fx - 0.8, y = fy - 0.5;
        if (x * x + y * y < 0.1 * 0.1) u.u[d][k] = d == 0 ? -2 * y : 2 * x;
      });
  };
  for (int s = 0; s < 40; ++s) f->step(0.01, stir);
  return f;
}

TEST(FlowBoundaries, AnOutletInABoxClosedElsewhereIsASlipWall) {
  const auto outlet_flow = stirred_near_the_end(Side::outlet);
  const Grid<2>& g = outlet_flow->grid();
  const Staggered<2>& outlet = outlet_flow->velocity();
  const auto slip_flow = stirred_near_the_end(Side::slip);
  const Staggered<2>& slip = slip_flow->velocity();
  double stirred = 0;
  for (int d = 0; d < 2; ++d)
    for_each_sample(g, [&](const Cell<2>& c, std::size_t k) {
      // Past the end face the normal component's ghost differs by its rule (even about the
      // outlet's value, odd about the slip wall's); nothing else does, so no face depends on it.
      if (d == 0 && c[0] > 32) return;
      EXPECT_EQ(outlet.u[d][k], slip.u[d][k]) << d << " " << c[0] << " " << c[1];
      stirred = std::max(stirred, std::abs(outlet.u[d][k]));
    });
  EXPECT_GT(stirred, 0.1);  // the flow did move, up to the disc's rim speed 0.2
}

// A vortex pair whose self-induced speed adds to a stream of 1 along x, each vortex turning at up
// to 3 times the stream, so that the flow runs backwards outside the pair.
double vortex_pair(double x, double y, int d) {
  double u = d == 0 ? 1 : 0;
  for (const double yc : {0.4, 0.6}) {
    const double sense = yc < 0.5 ? -1 : 1;  // clockwise below, anticlockwise above: forward between
    const double dx = x - 1.5, dy = y - yc, e = sense * 3 * std::exp(0.5 - (dx * dx + dy * dy) / (2 * 0.08 * 0.08));
    u += d == 0 ? -e * dy / 0.08 : e * dx / 0.08;
  }
  return u;
}

// The vortex pair in a stream of 1 through a 64 x 32 box (an inlet, then end; slip walls) with
// almost no viscosity (Re 10^4 on the domain), carried for 2 s at a Courant number of 0.2 on its
// start's fastest speed (or until its energy is not finite), watch(flow, the disturbance's energy
// before the step, after it) after each step. Returns the energy at the start and at the end.
template <class Watch>
std::pair<double, double> carry_the_reversing_pair(Side end, Watch watch) {
  std::array<Boundary<2>, 2> b{Boundary<2>::of(Side::inlet, end), Boundary<2>::of(Side::slip, Side::slip)};
  b[0].low.velocity = {1, 0};
  Flow<2> f(Grid<2>({64, 32}, 1.0 / 32), 1e-4, b);
  set_projected(f, vortex_pair);
  double fastest = 0;
  const double start = disturbance(f, &fastest);
  const double dt = 0.2 * f.grid().h / fastest;
  double energy = start;
  for (int s = 0; s < static_cast<int>(2.0 / dt) && std::isfinite(energy); ++s) {
    f.step(dt);
    const double last = energy;
    energy = disturbance(f);
    watch(f, last, energy);
  }
  return {start, energy};
}

// The backflow instability: a vortex pair whose self-induced speed adds to a stream of 1, each
// vortex turning at up to 3 times the stream so that the flow runs backwards outside the pair,
// carried out through the outlet with almost no viscosity (Re 10^4 on the domain), leaves: the
// disturbance's kinetic energy falls below 1 % of its start, never rising on the way. Measured:
// 0.36 % after 2 s, 2 to 6 outlet faces held while the pair crosses. With the outlet taking the
// reversed flow in (the faces not held, as before), the disturbance grows once the pair reaches
// the outlet, from 136 to 1,709 (95 % of its start) in 1.2 s, the flow near 5.4 times the stream.
TEST(FlowBoundaries, AStreamReversedAtTheOutletDoesNotGrow) {
  double peak = 0;
  std::size_t held = 0;
  double refused = 0;  // the fastest inflow refused, over the flow's fastest speed then
  const auto [start, energy] = carry_the_reversing_pair(Side::outlet, [&](const Flow<2>& f, double last, double now) {
    held = std::max(held, f.last_held_outlet_faces());
    refused = std::max(refused, f.last_refused_inflow().speed / f.max_speed());
    peak = std::max(peak, now - last);
  });
  std::printf("disturbance energy %.4g -> %.4g after 2 s, its largest rise in a step %.3g, outlet faces held at most %zu, "
              "inflow refused up to %.3g of the fastest speed\n",
              start, energy, peak, held, refused);
  EXPECT_GT(held, 0u);  // the pair did reverse the stream at the outlet
  EXPECT_GT(refused, 0.01);  // and strongly: ib warns of that (IbBackend.AnOutletThatRefusesAStrongInflowIsWarnedOf)
  EXPECT_LT(energy, 0.01 * start);
  EXPECT_LE(peak, 0.0);
}

// An ambient-pressure end (p = 0 on the end face): a developed plane Poiseuille flow between
// no-slip walls has its pressure fall linearly to exactly 0 at the end, p = G (L - x). The
// staggered grid's developed profile with its walls' odd ghosts is u_j = G / (2 nu) (y_j (H - y_j)
// + h^2 / 4) (quadratic, so its second difference is exact, -G / nu; the constant makes the
// ghost the negative of the first cell), an exact steady solution of the discrete equations with
// p = G (L - x) when the inlet gives that profile. 100 steps from it: p against G (L - x) on every
// cell to 1e-8 of G L (the projections' tolerance, 1e-10 of max |div u*|, leaves less), the flow
// still developed (|v| < 1e-10), div u to 1e-8. No convective outlet could show this: with every
// end zero-gradient the pressure is known only up to a constant.
TEST(FlowBoundaries, AnAmbientPressureEndHoldsTheChannelsPressureAtZero) {
  const int nx = 64, ny = 16;
  const double H = 1, h = H / ny, L = nx * h, G = 1, nu = 0.05;
  const auto developed = [&](double y) { return G / (2 * nu) * (y * (H - y) + h * h / 4); };
  std::array<Boundary<2>, 2> b{Boundary<2>::of(Side::inlet, Side::pressure), Boundary<2>::wall()};
  b[0].low.profile = [&](const std::array<double, 2>& x) { return std::array<double, 2>{developed(x[1]), 0}; };
  Flow<2> f(Grid<2>({nx, ny}, h), nu, b);
  const Grid<2>& g = f.grid();
  for (int i = 0; i <= nx; ++i)  // the end face too (the flow's own there)
    for (int j = 0; j < ny; ++j) f.velocity().u[0][g.at({i, j})] = developed((j + 0.5) * h);
  f.fill(f.velocity());
  for (int s = 0; s < 100; ++s) f.step(0.01);
  double worst = 0, cross = 0;
  for_each_cell(g, [&](const Cell<2>& c, std::size_t k) {
    cross = std::max(cross, std::abs(f.velocity().u[1][k]));
    worst = std::max(worst, std::abs(f.pressure()[k] - G * (L - (c[0] + 0.5) * h)));
  });
  std::printf("pressure within %.3g of G (L - x) (G L = %.4g), max |v| %.3g\n", worst, G * L, cross);
  EXPECT_LT(worst, 1e-8 * G * L);
  EXPECT_LT(cross, 1e-10);
  EXPECT_LT(f.max_divergence(), 1e-8);
}

// The same in 3D along z towards an ambient-pressure end at the low z end (walls across x,
// periodic y; the inlet at the high z end): w = -G / (2 nu) (x (H - x) + h^2 / 4) leaving through
// z = 0, p = G z. The same bounds.
TEST(FlowBoundaries, AnAmbientPressureEndAtTheLowEndOfAnAxisIn3D) {
  const int n = 8, nz = 16;
  const double H = 1, h = H / n, G = 1, nu = 0.05;
  const auto developed = [&](double x) { return -G / (2 * nu) * (x * (H - x) + h * h / 4); };
  std::array<Boundary<3>, 3> b{Boundary<3>::wall(), Boundary<3>::of(Side::periodic, Side::periodic), Boundary<3>::of(Side::pressure, Side::inlet)};
  b[2].high.profile = [&](const std::array<double, 3>& x) { return std::array<double, 3>{0, 0, developed(x[0])}; };
  Flow<3> f(Grid<3>({n, 4, nz}, h), nu, b);
  const Grid<3>& g = f.grid();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k <= nz; ++k) f.velocity().u[2][g.at({i, j, k})] = developed((i + 0.5) * h);
  f.fill(f.velocity());
  for (int s = 0; s < 50; ++s) f.step(0.01);
  double worst = 0, cross = 0;
  for_each_cell(g, [&](const Cell<3>& c, std::size_t k) {
    cross = std::max({cross, std::abs(f.velocity().u[0][k]), std::abs(f.velocity().u[1][k])});
    worst = std::max(worst, std::abs(f.pressure()[k] - G * (c[2] + 0.5) * h));
  });
  std::printf("3D: pressure within %.3g of G z (G L = %.4g), max |u|, |v| %.3g\n", worst, G * nz * h, cross);
  EXPECT_LT(worst, 1e-8 * G * nz * h);
  EXPECT_LT(cross, 1e-10);
  EXPECT_LT(f.max_divergence(), 1e-8);
}

// An ambient-pressure end lets the flow cross it either way: the disc stirred near the end of a
// box closed elsewhere (as for the outlet above, which is a slip wall there) drives flow out
// through part of the end and in through the rest, the net flux zero (incompressible, closed
// elsewhere: the sum of the cells' divergence, which the projections' tolerance leaves at
// 1e-9 of the flux either way; measured 5e-12), every cell divergence-free.
TEST(FlowBoundaries, AnAmbientPressureEndLetsTheFlowThroughEitherWay) {
  const auto flow = stirred_near_the_end(Side::pressure);
  const Flow<2>& f = *flow;
  const Grid<2>& g = f.grid();
  double out = 0, in = 0;
  for (int j = 0; j < 32; ++j) {
    const double v = f.velocity().u[0][g.at({32, j})];
    (v > 0 ? out : in) += std::abs(v);
  }
  std::printf("through the end: out %.4g, in %.4g (sums of |u| over its faces)\n", out, in);
  EXPECT_GT(out, 0.05);
  EXPECT_GT(in, 0.05);
  EXPECT_NEAR(out, in, 1e-9 * out);
  EXPECT_LT(f.max_divergence(), 1e-8);
}

// The same vortex pair reversing the stream at an ambient-pressure end, which takes the reversed
// flow in: with p = 0 on the whole end (no backflow term) the disturbance grew from 277 to 1.1e5
// by t = 1.65 s and the run went to NaN (measured); with Dong et al.'s p = -|w|^2 / 2 on the
// faces taking flow in, the energy the inflow brings is zero and the disturbance stays below its
// start (measured: 1,126 -> 38 after 2 s, 3.4 %, passing through a rise from 277 to 456 between
// t = 0.29 and 0.58 s while the pair's low-pressure cores leave through an end held at ambient
// pressure, the reflection a pressure end makes and a convective outlet does not). Bounds: never
// above the start, below 5 % of it at 2 s.
// The stirred box with its right end a wall, a slip wall, an outlet or at ambient pressure (the
// fixed end's Dong inflow term included): the transforms give the multigrid's flow, every face
// within 1e-9 of the fastest (the multigrid's tolerance, 1e-10 of max|div u*| a projection;
// measured 5.6e-12 to 1.1e-11), and a projection's residual at round-off (measured 2e-16 to
// 4e-16).
TEST(FlowBoundaries, TheFftPressureSolverGivesTheMultigridsFlowAtEveryKindOfEnd) {
  for (const Side end : {Side::wall, Side::slip, Side::outlet, Side::pressure}) {
    const auto mg = stirred_near_the_end(end), fft = stirred_near_the_end(end, true);
    double fastest = 0, worst = 0;
    for (int d = 0; d < 2; ++d)
      for_each_cell(mg->grid(), [&](const Cell<2>&, std::size_t k) {
        fastest = std::max(fastest, std::abs(mg->velocity().u[d][k]));
        worst = std::max(worst, std::abs(mg->velocity().u[d][k] - fft->velocity().u[d][k]));
      });
    std::printf("end %d: fft against multigrid %.3g of the fastest %.3g, residual %.3g\n", static_cast<int>(end), worst / fastest, fastest,
                fft->last_worst_residual());
    EXPECT_GT(fastest, 0.1);
    EXPECT_LT(worst, 1e-9 * fastest) << static_cast<int>(end);
    EXPECT_LT(fft->last_worst_residual(), 1e-12) << static_cast<int>(end);
    EXPECT_EQ(fft->last_unconverged(), 0);
    EXPECT_EQ(fft->last_cycles(), 2);  // one solve a projection
  }
}

TEST(FlowBoundaries, AStreamReversedAtAnAmbientPressureEndStaysBounded) {
  double highest = 0, divergence = 0;
  const auto [start, energy] = carry_the_reversing_pair(Side::pressure, [&](const Flow<2>& f, double, double now) {
    highest = std::max(highest, now);
    divergence = std::max(divergence, f.max_divergence());
  });
  std::printf("disturbance energy %.4g -> %.4g after 2 s, at most %.4g on the way\n", start, energy, highest);
  EXPECT_LT(highest, start);
  EXPECT_LT(energy, 0.05 * start);
  EXPECT_LT(divergence, 1e-8);
}

// The whole state round-trips: a flow restored from state() steps to the same bits, with an
// outlet or an ambient-pressure end (whose face velocities are the flow's own).
TEST(FlowBoundaries, StateRestoresBitForBit) {
  for (const Side end : {Side::outlet, Side::pressure}) {
    std::array<Boundary<2>, 2> b{Boundary<2>::of(Side::inlet, end), Boundary<2>::wall()};
    b[0].low.velocity = {1, 0.1};
    Flow<2> a(Grid<2>({32, 16}, 1.0 / 16), 0.01, b), c(Grid<2>({32, 16}, 1.0 / 16), 0.01, b);
    for (int s = 0; s < 5; ++s) a.step(0.01);
    c.set_state(a.state());
    a.step(0.01), c.step(0.01);
    EXPECT_EQ(a.state(), c.state()) << static_cast<int>(end);
    EXPECT_THROW(c.set_state({1, 2, 3}), std::invalid_argument);
  }
}

// Before the first step an outlet's state is the initial field's: a flow restored from a state
// taken then (a checkpoint at step 0) steps as the original does, the stream already flowing out.
TEST(FlowBoundaries, StateBeforeTheFirstStepRestoresBitForBit) {
  std::array<Boundary<2>, 2> b{Boundary<2>::of(Side::inlet, Side::outlet), Boundary<2>::wall()};
  b[0].low.velocity = {1, 0};
  Flow<2> a(Grid<2>({32, 16}, 1.0 / 16), 0.01, b), c(Grid<2>({32, 16}, 1.0 / 16), 0.01, b);
  std::fill(a.velocity().u[0].begin(), a.velocity().u[0].end(), 1.0);
  c.set_state(a.state());
  for (int s = 0; s < 3; ++s) a.step(0.01), c.step(0.01);
  EXPECT_EQ(a.state(), c.state());
  EXPECT_GT(a.velocity().u[0][a.grid().at({31, 8})], 0.5);  // the outlet kept the stream
}

// rewind() takes the last step back to the bit (velocity, pressure, potentials, the outlets'
// state), so the step taken again is the same; once per step. With an outlet or an
// ambient-pressure end.
TEST(FlowBoundaries, RewindTakesTheLastStepBack) {
  for (const Side end : {Side::outlet, Side::pressure}) {
    std::array<Boundary<2>, 2> b{Boundary<2>::of(Side::inlet, end), Boundary<2>::wall()};
    b[0].low.velocity = {1, 0.1};
    Flow<2> a(Grid<2>({32, 16}, 1.0 / 16), 0.01, b);
    EXPECT_THROW(a.rewind(), std::logic_error);  // no step yet
    for (int s = 0; s < 3; ++s) a.step(0.01);
    const std::vector<double> before = a.state();
    a.step(0.01);
    const std::vector<double> after = a.state();
    ASSERT_NE(before, after);
    a.rewind();
    EXPECT_EQ(a.state(), before);
    EXPECT_THROW(a.rewind(), std::logic_error);  // once per step
    a.step(0.02);  // another dt from the same start
    a.rewind();
    EXPECT_EQ(a.state(), before);
    a.step(0.01);
    EXPECT_EQ(a.state(), after);
    a.set_state(before);
    EXPECT_THROW(a.rewind(), std::logic_error);  // a state set is not a step to take back
  }
}

// Each projection starts from its potential extrapolated in time from the last two steps (as
// pressures, phi / dt): a stream past a disc held still by a forcing (the velocity set to 0 on
// the faces inside it, a crude immersion; a real one changes the divergence near the body each
// step as this does), the pressure tolerance the backend's (1e-6), takes fewer V-cycles so than
// from the last step's potential alone (the state's last number is the steps known: set to 1
// before each step, the first guess is the last potential), also with a step that changes (dt / 2
// midway: the extrapolation scales with it): measured 347 against 458. The two flows end within
// the solver's tolerance of each other (2.6e-7 measured).
TEST(FlowBoundaries, TheFirstGuessIsExtrapolatedInTime) {
  std::array<Boundary<2>, 2> b{Boundary<2>::of(Side::inlet, Side::outlet), Boundary<2>::wall()};
  b[0].low.velocity = {1, 0};
  const Grid<2> g({96, 32}, 1.0 / 32);
  const auto inside = [&](const Cell<2>& c, int d) {
    const double x = (c[0] + (d == 0 ? 0.0 : 0.5)) * g.h - 0.8, y = (c[1] + (d == 1 ? 0.0 : 0.5)) * g.h - 0.5;
    return x * x + y * y < 0.15 * 0.15;
  };
  const auto disc = [&](Staggered<2>& u, double) {
    for (int d = 0; d < 2; ++d)
      for_each_cell(g, [&](const Cell<2>& c, std::size_t k) {
        if (inside(c, d)) u.u[d][k] = 0;
      });
  };
  Flow<2> extrapolated(g, 5e-3, b, 1e-6), last(g, 5e-3, b, 1e-6);
  for (Flow<2>* f : {&extrapolated, &last}) std::fill(f->velocity().u[0].begin(), f->velocity().u[0].end(), 1.0);
  const double dt = extrapolated.stable_dt(0.4, 1.5);
  int cycles[2] = {0, 0};
  for (int s = 0; s < 80; ++s) {
    const double step = s < 40 ? dt : dt / 2;
    std::vector<double> state = last.state();
    state.back() = std::min(state.back(), 1.0);
    last.set_state(state);
    extrapolated.step(step, disc), last.step(step, disc);
    if (s >= 2) cycles[0] += extrapolated.last_cycles(), cycles[1] += last.last_cycles();
  }
  std::printf("V-cycles over 78 steps: %d extrapolated, %d from the last potential\n", cycles[0], cycles[1]);
  EXPECT_LT(cycles[0], 0.85 * cycles[1]);
  double gap = 0;
  for (int d = 0; d < 2; ++d)
    for_each_cell(g, [&](const Cell<2>&, std::size_t k) { gap = std::max(gap, std::abs(extrapolated.velocity().u[d][k] - last.velocity().u[d][k])); });
  std::printf("largest velocity difference %.2e\n", gap);
  EXPECT_LT(gap, 1e-4);
  // The next guesses divide by the steps' dt: a step of none is refused, the state untouched.
  const std::vector<double> before = extrapolated.state();
  EXPECT_THROW(extrapolated.step(0), std::invalid_argument);
  EXPECT_THROW(extrapolated.step(-dt), std::invalid_argument);
  EXPECT_EQ(extrapolated.state(), before);
}
