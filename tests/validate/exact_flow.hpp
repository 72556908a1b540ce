// Exact solutions of the incompressible Navier-Stokes equations in periodic boxes, sampled on the
// ib core's staggered faces, and a Flow's largest face error after running one to a time: what
// make validate's order check (ib_taylor_green.cpp) and the unit tests (ib_flow_test.cpp) share.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>

#include "flow.hpp"

namespace fish::ib::exact {

// The exact velocity's component d at the point x and time t.
template <int D>
using Field = std::function<double(int d, const std::array<double, D>& x, double t)>;

// The Taylor-Green vortex (Taylor & Green, Proc. R. Soc. A 158 (1937) 499) on [0, 2 pi]^2 carried
// by a uniform stream u0 along x: u = u0 + sin(x - u0 t) cos y e^(-2 nu t), v = -cos(x - u0 t)
// sin y e^(-2 nu t); in 3D uniform along z, w = 0.
template <int D>
Field<D> taylor_green(double nu, double u0 = 0) {
  return [nu, u0](int d, const std::array<double, D>& x, double t) {
    const double decay = std::exp(-2 * nu * t), xi = x[0] - u0 * t;
    if (d == 0) return u0 + std::sin(xi) * std::cos(x[1]) * decay;
    if (d == 1) return -std::cos(xi) * std::sin(x[1]) * decay;
    return 0.0;
  };
}

// Each component sampled on its faces (component d at x_d = i h, the others at cell centres), the
// grid's x taken as earth x - shift (a grid that has translated by shift along x).
template <int D>
void sample(const Grid<D>& g, const Field<D>& exact, double t, Staggered<D>& into, double shift = 0) {
  for (int d = 0; d < D; ++d)
    for_each_cell(g, [&](const Cell<D>& c, std::size_t k) {
      std::array<double, D> x;
      for (int a = 0; a < D; ++a) x[a] = g.origin[a] + (c[a] + (a == d ? 0.0 : 0.5)) * g.h;
      x[0] += shift;
      into.u[d][k] = exact(d, x, t);
    });
}

// f started from the exact field at t = 0 and run to `end` in equal steps of at most cfl h /
// speed (so the step's error falls with h^2 as the grid's does); the largest error over every face
// of every component against the exact field then (f's frame velocity taken as the grid's own
// translation).
template <int D>
double largest_error_after(Flow<D>& f, const Field<D>& exact, double end, double speed, double cfl) {
  sample<D>(f.grid(), exact, 0, f.velocity());
  const int steps = static_cast<int>(std::ceil(end / (cfl * f.grid().h / speed)));
  const double dt = end / steps;
  for (int s = 0; s < steps; ++s) f.step(dt);
  Staggered<D> expected(f.grid());
  sample<D>(f.grid(), exact, end, expected, f.frame_velocity() * end);
  double e = 0;
  for (int d = 0; d < D; ++d)
    for_each_cell(f.grid(), [&](const Cell<D>&, std::size_t k) { e = std::max(e, std::abs(f.velocity().u[d][k] - expected.u[d][k])); });
  return e;
}

}  // namespace fish::ib::exact
