#include "flow.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace fish::ib {

namespace {
template <int D>
std::array<bool, D> periodic_axes(const std::array<Boundary<D>, D>& b) {
  std::array<bool, D> p;
  for (int d = 0; d < D; ++d) p[d] = b[d].periodic();
  return p;
}
// The ends at ambient pressure: p = 0 there, for the multigrid.
template <int D>
FixedEnds<D> pressure_ends(const std::array<Boundary<D>, D>& b) {
  FixedEnds<D> f;
  for (int d = 0; d < D; ++d) f[d] = {b[d].low.type == Side::pressure, b[d].high.type == Side::pressure};
  return f;
}

// u = f(u0, u, r) on every sample of every component (the ghosts too), in parallel.
template <int D, class F>
void combine_all(Staggered<D>& u, const Staggered<D>& u0, const Staggered<D>& r, F f) {
  for (int d = 0; d < D; ++d) {
    double* x = u.u[d].data();
    const double *x0 = u0.u[d].data(), *rd = r.u[d].data();
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(u.u[d].size());
    parallel_region(static_cast<std::size_t>(n) >= parallel_min_cells, [&] {
#pragma omp for schedule(static) nowait
      for (std::ptrdiff_t k = 0; k < n; ++k) x[k] = f(x0[k], x[k], rd[k]);
    });
  }
}
}  // namespace

template <int D>
Flow<D>::Flow(const Grid<D>& g, double viscosity, std::array<Boundary<D>, D> boundaries, double pressure_tolerance, PressureSolver solver)
    : grid_(g), nu_(viscosity), tolerance_(pressure_tolerance), boundaries_(boundaries), u_(g), u0_(g), r_(g), p_(g), div_(g),
      phi_predictor_(g), phi_(g), p_before_(g) {
  for (int a = 0; a < D; ++a) {
    const Boundary<D>& b = boundaries_[a];
    if ((b.low.type == Side::periodic) != (b.high.type == Side::periodic))
      throw std::invalid_argument("an axis is periodic at both ends or at neither");
    for_each_in_slab(g, a, 0, [&](const Cell<D>& c, std::size_t k) {
      bool interior = true;
      for (int d = 0; d < D; ++d) interior = interior && (d == a || (c[d] >= 0 && c[d] < g.n[d]));
      slab_[a].push_back(k);
      slab_interior_[a].push_back(interior);
    });
    for (int s = 0; s < 2; ++s) {
      const End<D>& e = s == 0 ? b.low : b.high;
      for (int d = 0; d < D; ++d) {
        std::vector<double>& v = value_[a][s][d];
        v.assign(slab_[a].size(), 0.0);
        if (e.type == Side::periodic || e.type == Side::slip || e.type == Side::pressure) continue;
        if (e.type == Side::wall && d == a && e.velocity[a] != 0)
          throw std::invalid_argument("a wall moves in its own plane only (its velocity along the axis must be 0)");
        if (e.type == Side::outlet) continue;  // normal: the state, from the initial field
        std::size_t i = 0;
        for_each_in_slab(g, a, 0, [&](const Cell<D>& c, std::size_t) {
          // The boundary point: on the wall along a; at the component's own position across.
          std::array<double, D> x;
          for (int q = 0; q < D; ++q) x[q] = g.origin[q] + (c[q] + (q == d ? 0.0 : 0.5)) * g.h;
          x[a] = g.origin[a] + (s == 0 ? 0.0 : g.n[a] * g.h);
          v[i++] = e.type == Side::inlet && e.profile ? e.profile(x)[d] : e.velocity[d];
        });
      }
    }
  }
  const std::array<bool, D> periodic = periodic_axes<D>(boundaries);
  const FixedEnds<D> fixed = pressure_ends<D>(boundaries);
  if (solver == PressureSolver::fft) fft_ = std::make_unique<FftPoisson<D>>(g, periodic, fixed);
  else poisson_ = std::make_unique<Multigrid<D>>(g, periodic, fixed);
}

// The ghosts (and the boundary faces) of every component, axis by axis (corners take the later
// axes' rule). Periodic: the sample a period away. The normal component on its boundary face is
// the wall's, inlet's or outlet's value (0 for slip walls) and its ghosts are extended oddly
// about it (an outlet's: evenly); at an ambient-pressure end the face is the flow's own (the
// projection's, see solve_projection), left as it is, and its ghosts are extended evenly. A
// tangential component is reflected so that its linear interpolation on the boundary is the
// given value (no-slip walls, inlets: u_ghost = 2 U - u_inside) or its normal derivative vanishes
// (slip walls, outlets, ambient pressure: u_ghost = u_inside).
template <int D>
void Flow<D>::fill(Staggered<D>& u) const {
  const Grid<D>& g = grid_;
  constexpr int G = Grid<D>::ghosts;
  for (int a = 0; a < D; ++a) {
    const Boundary<D>& b = boundaries_[a];
    const int n = g.n[a];
    const std::ptrdiff_t s = g.stride[a];
    const std::vector<std::size_t>& slab = slab_[a];
    for (int d = 0; d < D; ++d) {
      double* f = u.u[d].data();
      const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(slab.size());
      if (b.periodic()) {
        parallel_region(count >= 4096, [&] {
#pragma omp for schedule(static) nowait
          for (std::ptrdiff_t i = 0; i < count; ++i) {
            const std::ptrdiff_t k0 = static_cast<std::ptrdiff_t>(slab[static_cast<std::size_t>(i)]);
            for (int m = 1; m <= G; ++m) f[k0 - m * s] = f[k0 + (n - m) * s], f[k0 + (n - 1 + m) * s] = f[k0 + (m - 1) * s];
          }
        });
        continue;
      }
      for (int side = 0; side < 2; ++side) {
        const End<D>& e = side == 0 ? b.low : b.high;
        const std::vector<double>& v = value_[a][side][d];
        const int dir = side == 0 ? -1 : 1;  // outward
        parallel_region(count >= 4096, [&] {
#pragma omp for schedule(static) nowait
          for (std::ptrdiff_t ii = 0; ii < count; ++ii) {
            const std::size_t i = static_cast<std::size_t>(ii);
            const std::ptrdiff_t k0 = static_cast<std::ptrdiff_t>(slab[i]);
            if (d == a) {
              const std::ptrdiff_t face = k0 + (side == 0 ? 0 : n) * s;
              const bool ambient = e.type == Side::pressure;
              const double value = e.type == Side::slip ? 0.0 : ambient ? f[face] : v[i];
              f[face] = value;
              // Ghosts: -1, -2 below face 0; n + 1 above face n (itself the first high ghost).
              for (int m = 1; m <= (side == 0 ? G : G - 1); ++m)
                f[face + dir * m * s] = e.type == Side::outlet || ambient ? value : 2 * value - f[face - dir * m * s];
            } else {
              // The cells next to the boundary: index 0 (low) or n - 1 (high); ghost m mirrors inside m.
              const std::ptrdiff_t edge = k0 + (side == 0 ? 0 : n - 1) * s;
              const bool dirichlet = e.type == Side::wall || e.type == Side::inlet;
              for (int m = 1; m <= G; ++m) {
                const double inside = f[edge - dir * (m - 1) * s];
                f[edge + dir * m * s] = dirichlet ? 2 * v[i] - inside : inside;
              }
            }
          }
        });
      }
    }
  }
}

// Convective outlets: du/dt + U_c du/dn = 0 on the normal component by an upwind step, U_c the
// face's mean outward speed relative to the grid (none when it flows in). An outlet lets nothing
// in: a face whose state would flow in (relative to the grid) is held at no flux, as Fluent's
// "prevent reverse flow" and OpenFOAM's inletOutlet with a still inflow do. A zero-gradient
// outflow condition taking inflow brings in the kinetic energy of the fluid inside, unbounded
// (the backflow instability; Dong, Karniadakis & Chryssostomidis 2014, J. Comput. Phys. 261,
// 83-105, whose condition admits the inflow and bounds its energy by a traction term, where this
// simpler one refuses it): the cupping fin's wake reaching its outlet's corner with two slip
// walls drew in a jet that grew to several m/s within a cycle. Then every other outlet face
// (every face, where all are held) is shifted alike so that the net flux through the boundary is
// zero.
template <int D>
void Flow<D>::advance_outlets(double dt) {
  const Grid<D>& g = grid_;
  double net = 0;      // outward flux through every non-periodic end, per face area
  std::size_t free_faces = 0, held_faces = 0;
  std::array<std::array<std::vector<char>, 2>, D> held;  // per outlet, its faces held at no flux
  refused_ = {};
  for (int a = 0; a < D; ++a) {
    const Boundary<D>& b = boundaries_[a];
    if (b.periodic()) continue;
    const std::ptrdiff_t s = g.stride[a];
    const Field& f = u_.u[a];
    for (int side = 0; side < 2; ++side) {
      const End<D>& e = side == 0 ? b.low : b.high;
      const double sign = side == 0 ? -1 : 1;
      const std::ptrdiff_t offset = (side == 0 ? 0 : g.n[a]) * s;
      std::vector<double>& v = value_[a][side][a];
      if (e.type == Side::outlet) {
        double mean = 0;
        std::size_t count = 0;
        for (std::size_t i = 0; i < slab_[a].size(); ++i)
          if (slab_interior_[a][i]) mean += v[i], ++count;
        mean /= static_cast<double>(std::max<std::size_t>(count, 1));
        const double grid_velocity = a == 0 ? frame_velocity_ : 0;
        const double uc = std::max(0.0, sign * (mean - grid_velocity));
        const double c = std::min(1.0, dt * uc / g.h);
        held[a][side].assign(slab_[a].size(), 0);
        for (std::size_t i = 0; i < slab_[a].size(); ++i) {
          const std::ptrdiff_t face = static_cast<std::ptrdiff_t>(slab_[a][i]) + offset;
          const double inside = f[face - static_cast<std::ptrdiff_t>(sign) * s];  // the face next inside
          v[i] -= c * (v[i] - inside);
          if (const double inward = sign * (grid_velocity - v[i]); inward > 0) {
            v[i] = grid_velocity, held[a][side][i] = 1;
            if (slab_interior_[a][i]) {
              ++held_faces;
              // What is refused: the flow heading in, at the held face or (since a face held
              // takes in only a step's convection of it) at the face next inside.
              const double refused = std::max(inward, sign * (grid_velocity - inside));
              if (refused > refused_.speed) refused_ = {refused, a, side};
            }
          } else if (slab_interior_[a][i]) {
            ++free_faces;
          }
        }
      }
      for (std::size_t i = 0; i < slab_[a].size(); ++i)
        if (slab_interior_[a][i])
          net += sign * (e.type == Side::outlet ? v[i] : e.type == Side::slip ? 0.0 : value_[a][side][a][i]);
    }
  }
  held_faces_ = held_faces;
  // With an ambient-pressure end the pressure problem is not singular and the flow through that
  // end makes up the net flux: nothing to correct.
  if (free_faces + held_faces == 0 || (fft_ ? fft_->fixed() : poisson_->fixed())) return;
  const bool all_held = free_faces == 0;
  const double shift = net / static_cast<double>(all_held ? held_faces : free_faces);
  for (int a = 0; a < D; ++a)
    for (int side = 0; side < 2; ++side) {
      const End<D>& e = side == 0 ? boundaries_[a].low : boundaries_[a].high;
      if (e.type != Side::outlet) continue;
      const double sign = side == 0 ? -1 : 1;
      std::vector<double>& v = value_[a][side][a];
      for (std::size_t i = 0; i < v.size(); ++i)
        if (all_held || !held[a][side][i]) v[i] -= sign * shift;
    }
}

namespace {
// Calls f(std::integral_constant<int, I>) for I = 0 .. N - 1: loops over the axes whose index the
// compiler knows.
template <int N, class F>
void for_axes(F&& f) {
  [&]<int... I>(std::integer_sequence<int, I...>) { (f(std::integral_constant<int, I>{}), ...); }(std::make_integer_sequence<int, N>{});
}

// Axis e's share at face k of component d (ud, stride sd): its second difference, and for e != d
// the flux difference of u_e u_d across the face's low and high e edges (ue, stride se).
struct Share {
  double diffusion, convection;
};
template <bool cross>
inline Share share(const double* ud, const double* ue, std::ptrdiff_t k, std::ptrdiff_t sd, std::ptrdiff_t se) {
  Share s{ud[k + se] + ud[k - se] - 2 * ud[k], 0.0};
  if constexpr (cross) {
    const double top = 0.5 * (ue[k + se] + ue[k + se - sd]) * 0.5 * (ud[k + se] + ud[k]);
    const double bottom = 0.5 * (ue[k] + ue[k - sd]) * 0.5 * (ud[k] + ud[k - se]);
    s.convection = top - bottom;
  }
  return s;
}

// One row of n faces of component d from flat index k0: r = convection + nu lap u_d + the frame's
// term. Its own function so that r can be __restrict (GCC honours it on parameters): with eleven
// possibly aliasing arrays the compiler would otherwise not vectorise the loop.
template <int D, int d>
[[gnu::noinline]] void rhs_row(double* __restrict r, const double* __restrict ud, const std::array<const double*, D>& u, const std::array<std::ptrdiff_t, D>& stride,
             std::ptrdiff_t k0, int n, double inv_h, double inv_h2, double ale, double nu) {
  const std::ptrdiff_t sd = stride[d], s0 = stride[0], s1 = stride[1], s2 = stride[D - 1];
  const double *u0 = u[0], *u1 = u[1], *u2 = u[D - 1];
  for (int i = 0; i < n; ++i) {
    const std::ptrdiff_t k = k0 + i;
    // -d(u_d u_d)/dx_d from the cell-centre products on either side of the face.
    const double high = 0.5 * (ud[k] + ud[k + sd]), low = 0.5 * (ud[k - sd] + ud[k]);
    double convection = -(high * high - low * low) * inv_h;
    double diffusion = 0;
    // Axis by axis in order: the Laplacian's second difference and, for e != d, -d(u_e u_d)/dx_e
    // from the products on the edges at the face's low and high e sides.
    const Share a0 = share<d != 0>(ud, u0, k, sd, s0);
    diffusion += a0.diffusion;
    if constexpr (d != 0) convection -= a0.convection * inv_h;
    const Share a1 = share<d != 1>(ud, u1, k, sd, s1);
    diffusion += a1.diffusion;
    if constexpr (d != 1) convection -= a1.convection * inv_h;
    if constexpr (D == 3) {
      const Share a2 = share<d != 2>(ud, u2, k, sd, s2);
      diffusion += a2.diffusion;
      if constexpr (d != 2) convection -= a2.convection * inv_h;
    }
    r[k] = convection + ale * (ud[k + s0] - ud[k - s0]) + nu * diffusion * inv_h2;
  }
}
}  // namespace

template <int D>
void Flow<D>::rhs(const Staggered<D>& u, Staggered<D>& r) const {
  const Grid<D>& g = grid_;
  const double inv_h = 1 / g.h, inv_h2 = inv_h * inv_h, ale = frame_velocity_ * 0.5 * inv_h;
  const int rows = g.rows();
  std::array<const double*, D> uu;
  std::array<std::ptrdiff_t, D> st;
  for (int e = 0; e < D; ++e) uu[e] = u.u[e].data(), st[e] = g.stride[e];
  for_axes<D>([&](auto component) {
    constexpr int d = component;
    parallel_region(g.cells() >= parallel_min_cells, [&] {
#pragma omp for schedule(static) nowait
      for (int row = 0; row < rows; ++row)
        rhs_row<D, d>(r.u[d].data(), uu[d], uu, st, static_cast<std::ptrdiff_t>(g.row_start(row)), g.n[0], inv_h, inv_h2, ale, nu_);
    });
  });
}

// At an ambient-pressure end the end face's normal velocity is an unknown: the stage takes it
// from the face next inside (du_n/dn = 0, the usual pressure outlet's velocity condition, e.g.
// Ferziger & Peric, Computational Methods for Fluid Dynamics, Sec. 10.3.2) and the projection
// corrects it with the rest, u_n -= (phi_ghost - phi_inside) / h, so every cell, the last
// included, leaves divergence-free and the flow crosses the end either way. The pressure on the
// end face is Dong, Karniadakis & Chryssostomidis's (J. Comput. Phys. 261 (2014) 83, eq. 8 with
// its step function sharp and the viscous normal stress, zero under du_n/dn = 0, left out):
// p = 0 where the flow leaves, p = -|w|^2 / 2 where it comes in (w the velocity relative to the
// grid), the ambient fluid's total pressure 0 at rest: the energy the inflow would bring in
// through p + |w|^2 / 2 is zero, so the end cannot feed the backflow instability (a vortex pair
// reversing the stream there grows without bound under p = 0 alone). The potential's value on the
// face, phi_per_p x p, enters the multigrid's fixed (zero) end as a source in the cells inside,
// -2 beta phi_b / h^2, and its ghosts after, phi_ghost = 2 phi_b - phi_inside.
template <int D>
void Flow<D>::solve_projection(Staggered<D>& u, Scalar<D>& potential, double phi_per_p) {
  const Grid<D>& g = grid_;
  const double inv_h = 1 / g.h;
  for_ambient_ends([&](int a, int side, std::vector<double>&) {
    const std::ptrdiff_t s = g.stride[a], offset = (side == 0 ? 0 : g.n[a]) * s, inward = side == 0 ? s : -s;
    double* f = u.u[a].data();
    for (const std::size_t k : slab_[a]) f[static_cast<std::ptrdiff_t>(k) + offset] = f[static_cast<std::ptrdiff_t>(k) + offset + inward];
  });
  fill(u);
  parallel_cells(g, [&](const Cell<D>&, std::size_t k) {
    double div = 0;
    for (int d = 0; d < D; ++d) div += u.u[d][k + g.stride[d]] - u.u[d][k];
    div_[k] = div * inv_h;
  });
  for_ambient_ends([&](int a, int side, std::vector<double>& phi_b) {
    const std::ptrdiff_t s = g.stride[a], face = (side == 0 ? 0 : g.n[a]) * s, inside = (side == 0 ? 0 : g.n[a] - 1) * s;
    const double outward = side == 0 ? -1 : 1;
    phi_b.assign(slab_[a].size(), 0.0);
    for (std::size_t i = 0; i < slab_[a].size(); ++i) {
      if (!slab_interior_[a][i]) continue;
      const std::ptrdiff_t k = static_cast<std::ptrdiff_t>(slab_[a][i]);
      const double wn = u.u[a][static_cast<std::size_t>(k + face)] - (a == 0 ? frame_velocity_ : 0);
      if (outward * wn >= 0) continue;
      double w2 = wn * wn;
      for (int d = 0; d < D; ++d) {
        if (d == a) continue;
        const std::size_t c = static_cast<std::size_t>(k + inside);
        const double wd = 0.5 * (u.u[d][c] + u.u[d][c + static_cast<std::size_t>(g.stride[d])]) - (d == 0 ? frame_velocity_ : 0);
        w2 += wd * wd;
      }
      phi_b[i] = phi_per_p * -0.5 * w2;
      const double beta = solid_ ? 1 - (*solid_)[a][static_cast<std::size_t>(k + face)] : 1.0;
      div_[static_cast<std::size_t>(k + inside)] -= 2 * beta * phi_b[i] * inv_h * inv_h;
    }
  });
  if (fft_) {
    cycles_ += fft_->solve(potential.v, div_.v);
  } else {
    cycles_ += poisson_->solve(potential.v, div_.v, tolerance_, max_cycles);
  }
  for_ambient_ends([&](int a, int side, std::vector<double>& phi_b) {
    const std::ptrdiff_t ghost = (side == 0 ? -1 : g.n[a]) * g.stride[a];  // the cell past the end
    for (std::size_t i = 0; i < slab_[a].size(); ++i)
      if (slab_interior_[a][i]) potential.v[static_cast<std::size_t>(static_cast<std::ptrdiff_t>(slab_[a][i]) + ghost)] += 2 * phi_b[i];
  });
  const double relative = fft_ ? fft_->last_relative_residual() : poisson_->last_relative_residual();
  unconverged_ += (fft_ ? !(relative <= tolerance_) : !poisson_->last_converged()) ? 1 : 0;
  worst_residual_ = std::max(worst_residual_, relative);
  for (int d = 0; d < D; ++d) {
    double* ud = u.u[d].data();
    const double* phi = potential.v.data();
    const std::ptrdiff_t sd = g.stride[d];
    if (solid_) {
      const double* chi = (*solid_)[d].data();
      parallel_cells(g, [&](const Cell<D>&, std::size_t k) { ud[k] -= (1 - chi[k]) * (phi[k] - phi[k - sd]) * inv_h; });
    } else {
      parallel_cells(g, [&](const Cell<D>&, std::size_t k) { ud[k] -= (phi[k] - phi[k - sd]) * inv_h; });
    }
    // The cells' low faces include a low end's face; a high ambient-pressure end's face is the
    // first past the last cell.
    if (boundaries_[d].high.type != Side::pressure) continue;
    const std::ptrdiff_t offset = g.n[d] * sd;
    for (std::size_t i = 0; i < slab_[d].size(); ++i) {
      if (!slab_interior_[d][i]) continue;
      const std::ptrdiff_t k = static_cast<std::ptrdiff_t>(slab_[d][i]) + offset;
      ud[k] -= (solid_ ? 1 - (*solid_)[d][static_cast<std::size_t>(k)] : 1.0) * (phi[k] - phi[k - sd]) * inv_h;
    }
  }
  fill(u);
}

template <int D>
void Flow<D>::project(Staggered<D>& u, double dt) {
  solve_projection(u, phi_.now, dt);
  parallel_cells(grid_, [&](const Cell<D>&, std::size_t k) { p_[k] = phi_.now[k] / dt; });
}

template <int D>
void Flow<D>::start_potential(Potential& phi, double dt) {
  // (now, before, next) <- (next, now, before): the step writes the buffer that held the
  // potential two steps back (or the one of a step taken back), and the last two stay as they
  // are for rewind.
  std::swap(phi.now.v, phi.next.v);
  std::swap(phi.before.v, phi.next.v);
  // The transforms write every sample whatever the guess (fft_poisson.hpp): none is made for them
  // (a pass over three fields twice a step; without it the 2D and 3D benchmarks' runs on one
  // thread take 8 % less time, the same bits).
  if (fft_) return;
  double* guess = phi.now.v.data();
  const double *last = phi.before.v.data(), *earlier = phi.next.v.data();
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(phi.now.v.size());
  if (known_ < 2) {
    std::copy(last, last + n, guess);
    return;
  }
  // The pressure phi / dt extrapolated linearly in time to the step's end: p_n + (p_n - p_n-1)
  // dt / dt_n, times dt.
  const double a = dt / dts_[0], c_last = (1 + a) * dt / dts_[0], c_earlier = a * dt / dts_[1];
  parallel_region(static_cast<std::size_t>(n) >= parallel_min_cells, [&] {
#pragma omp for schedule(static) nowait
    for (std::ptrdiff_t k = 0; k < n; ++k) guess[k] = c_last * last[k] - c_earlier * earlier[k];
  });
}

template <int D>
void Flow<D>::step(double dt, const Forcing& forcing, const Projected& projected) {
  // The pressure is the potentials over dt, and the next guesses divide by it.
  if (!(dt > 0) || !std::isfinite(dt)) throw std::invalid_argument("Flow::step: dt must be positive and finite, got " + std::to_string(dt));
  cycles_ = 0, unconverged_ = 0, worst_residual_ = 0;
  if (!outlets_set_) {
    for (int a = 0; a < D; ++a)
      for (int side = 0; side < 2; ++side) {
        const End<D>& e = side == 0 ? boundaries_[a].low : boundaries_[a].high;
        if (e.type == Side::outlet) field_outlet(a, side, value_[a][side][a]);
      }
    outlets_set_ = true;
  }
  // What rewind() restores: the outlets' state before it advances, the start velocity (kept as
  // u0 below), the previous pressure (swapped aside: the step writes its own over the buffer of
  // the step before, every sample of it), the potentials (each step writes a third buffer) and
  // the steps known.
  for (int a = 0; a < D; ++a)
    for (int side = 0; side < 2; ++side) outlets_before_[a][side] = value_[a][side][a];
  std::swap(p_.v, p_before_.v);
  start_potential(phi_predictor_, dt);
  start_potential(phi_, dt);
  dts_before_ = dts_, known_before_ = known_;
  dts_ = {dt, dts_[0]}, known_ = std::min(known_ + 1, 2);
  rewindable_ = true;
  fill(u_);  // the velocity may have been set from outside; after each projection it is filled
  advance_outlets(dt);
  fill(u_);
  rhs(u_, r_);
  // The predictor u = u0 + dt r out of place: the step's start kept as u0 by a swap, not a copy.
  for (int d = 0; d < D; ++d) std::swap(u0_.u[d], u_.u[d]);
  combine_all(u_, u0_, r_, [dt](double x0, double, double r) { return x0 + dt * r; });
  if (forcing) forcing(u_, 0.5);
  solve_projection(u_, phi_predictor_.now, dt);
  if (projected) projected(phi_predictor_.now, 0.5);
  parallel_cells(grid_, [&](const Cell<D>&, std::size_t k) { p_[k] = 0.5 * phi_predictor_.now[k] / dt; });
  rhs(u_, r_);
  combine_all(u_, u0_, r_, [dt](double x0, double x, double r) { return 0.5 * (x0 + x + dt * r); });
  if (forcing) forcing(u_, 1.0);
  solve_projection(u_, phi_.now, 0.5 * dt);
  if (projected) projected(phi_.now, 1.0);
  parallel_cells(grid_, [&](const Cell<D>&, std::size_t k) { p_[k] += phi_.now[k] / dt; });
}

template <int D>
void Flow<D>::field_outlet(int a, int side, std::vector<double>& v) const {
  const std::ptrdiff_t offset = (side == 0 ? 0 : grid_.n[a]) * grid_.stride[a];
  v.resize(slab_[a].size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = u_.u[a][slab_[a][i] + offset];
}

template <int D>
void Flow<D>::rewind() {
  if (!rewindable_) throw std::logic_error("Flow::rewind: no step to take back (none since the last rewind or set_state)");
  for (int d = 0; d < D; ++d) std::swap(u_.u[d], u0_.u[d]);
  std::swap(p_.v, p_before_.v);
  // (now, before, next) <- (before, next, now).
  for (Potential* phi : {&phi_predictor_, &phi_}) {
    std::swap(phi->now.v, phi->before.v);
    std::swap(phi->before.v, phi->next.v);
  }
  dts_ = dts_before_, known_ = known_before_;
  for (int a = 0; a < D; ++a)
    for (int side = 0; side < 2; ++side) value_[a][side][a] = outlets_before_[a][side];
  // u0 differs from the start only where the outlets' advance reached (the outlet faces and the
  // ghosts): filled again from the restored state, every sample is the start's.
  fill(u_);
  rewindable_ = false;
}

// Each row's components in one pass, each row's maximum an OpenMP simd reduction (a maximum is
// exact in any order: the same bits on any thread count or vector width), then the rows'.
template <int D>
double Flow<D>::max_speed() const {
  const Grid<D>& g = grid_;
  const int rows = g.rows(), n0 = g.n[0];
  std::vector<double> partial(static_cast<std::size_t>(rows), 0.0);
  parallel_region(g.cells() >= parallel_min_cells, [&] {
#pragma omp for schedule(static) nowait
    for (int r = 0; r < rows; ++r) {
      double m = 0;
      for (int d = 0; d < D; ++d) {
        const double shift = d == 0 ? frame_velocity_ : 0;
        const double* __restrict row = u_.u[d].data() + g.row_start(r);
#pragma omp simd reduction(max : m)
        for (int i = 0; i < n0; ++i) m = std::max(m, std::abs(row[i] - shift));
      }
      partial[static_cast<std::size_t>(r)] = m;
    }
  });
  double umax = 0;
  for (const double m : partial) umax = std::max(umax, m);
  return umax;
}

template <int D>
double Flow<D>::stable_dt(double cfl, double extra_speed) const {
  const double umax = std::max(extra_speed, max_speed());
  double dt = nu_ > 0 ? grid_.h * grid_.h / (2 * D * nu_) : HUGE_VAL;
  if (umax > 0) dt = std::min(dt, grid_.h / umax);
  return cfl * dt;
}

template <int D>
double Flow<D>::max_divergence() const {
  return parallel_max(grid_, [&](const Cell<D>&, std::size_t k) {
    double div = 0;
    for (int d = 0; d < D; ++d) div += u_.u[d][k + grid_.stride[d]] - u_.u[d][k];
    return std::abs(div) / grid_.h;
  });
}

template <int D>
std::vector<double> Flow<D>::state() const {
  std::vector<double> s;
  s.reserve(state_size());
  write_state([&](const double* part, std::size_t n) { s.insert(s.end(), part, part + n); });
  return s;
}

template <int D>
void Flow<D>::write_state(const std::function<void(const double*, std::size_t)>& out) const {
  for (int d = 0; d < D; ++d) out(u_.u[d].data(), u_.u[d].size());
  for (const Scalar<D>* f : {&p_, &phi_.now, &phi_predictor_.now, &phi_.before, &phi_predictor_.before}) out(f->v.data(), f->v.size());
  for (int a = 0; a < D; ++a)
    for (int side = 0; side < 2; ++side) {
      const End<D>& e = side == 0 ? boundaries_[a].low : boundaries_[a].high;
      if (outlets_set_ || e.type != Side::outlet) {
        out(value_[a][side][a].data(), value_[a][side][a].size());
        continue;
      }
      // Before the first step an outlet's state is still the field's (what step() takes then):
      // set_state marks it taken, so a run restored from here steps as the first one does.
      std::vector<double> faces;
      field_outlet(a, side, faces);
      out(faces.data(), faces.size());
    }
  out(&frame_velocity_, 1);
  const double steps[3] = {dts_[0], dts_[1], static_cast<double>(known_)};
  out(steps, 3);
}

template <int D>
std::size_t Flow<D>::state_size() const {
  std::size_t n = (D + 5) * grid_.size + 4;
  for (int a = 0; a < D; ++a) n += 2 * value_[a][0][a].size();
  return n;
}

template <int D>
void Flow<D>::set_state(const std::vector<double>& s) {
  const std::size_t expected = state_size();
  if (s.size() != expected) throw std::invalid_argument("the flow state has " + std::to_string(s.size()) + " numbers, this grid needs " + std::to_string(expected));
  auto it = s.begin();
  const auto take = [&](auto& v) {
    std::copy(it, it + static_cast<std::ptrdiff_t>(v.size()), v.begin());
    it += static_cast<std::ptrdiff_t>(v.size());
  };
  for (int d = 0; d < D; ++d) take(u_.u[d]);
  take(p_.v);
  take(phi_.now.v);
  take(phi_predictor_.now.v);
  take(phi_.before.v);
  take(phi_predictor_.before.v);
  for (int a = 0; a < D; ++a)
    for (int side = 0; side < 2; ++side) take(value_[a][side][a]);
  frame_velocity_ = *it++;
  dts_ = {it[0], it[1]};
  // The count is checked as the double it was stored as (a damaged one may not fit an int).
  const double known = it[2];
  known_ = known == 1 ? 1 : known == 2 ? 2 : 0;
  if (!(known == 0 || known == 1 || known == 2) || (known_ > 0 && !(dts_[0] > 0)) || (known_ > 1 && !(dts_[1] > 0)))
    throw std::invalid_argument("the flow state's step record is not valid (steps known " + std::to_string(it[2]) + ")");
  outlets_set_ = true;
  rewindable_ = false;
}

template class Flow<2>;
template class Flow<3>;

}  // namespace fish::ib
