// Incompressible Navier-Stokes on the staggered grid: du/dt + div(u u) = -grad p + nu lap u,
// div u = 0. Second order in space (energy-conserving central convection, the standard
// Laplacian) and in time (Heun's predictor-corrector, each stage projected onto div u = 0 by the
// multigrid Poisson solver, or the transform one for the plain projection), as WaterLily.jl's
// mom_step. The grid may translate along x at a velocity U_f (a frame following a swimmer): the
// velocity stays the earth-frame one and the convection becomes div(u u) - U_f du/dx (the ALE
// form for a uniform grid velocity).
//
// Each end of each axis is periodic (both ends), a no-slip wall moving in its own plane, a slip
// wall, a velocity inlet (any profile) or a convective outlet (du/dt + U_c du/dn = 0, U_c the mean
// outflow speed relative to the grid; a face that would take flow in held at no flux; its flux
// then corrected so that the domain's net inflow is zero, which the all-Neumann pressure problem
// needs) or at ambient pressure (p = 0 on the end, the flow through it either way: its normal
// velocity is the projection's, see solve_projection).
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <stdexcept>

#include "fft_poisson.hpp"
#include "grid.hpp"
#include "poisson.hpp"

namespace fish::ib {

enum class Side { periodic, wall, slip, inlet, outlet, pressure };

template <int D>
struct End {
  Side type = Side::periodic;
  // wall: its velocity (the component along the axis must be 0); inlet: the inflow velocity at
  // the boundary point x (profile), or uniform.
  std::array<double, D> velocity{};
  std::function<std::array<double, D>(const std::array<double, D>& x)> profile;
};

template <int D>
struct Boundary {
  End<D> low, high;
  bool periodic() const { return low.type == Side::periodic; }
  static Boundary wall(std::array<double, D> lo = {}, std::array<double, D> hi = {}) {
    return {{Side::wall, lo, {}}, {Side::wall, hi, {}}};
  }
  static Boundary of(Side lo, Side hi) { return {{lo, {}, {}}, {hi, {}, {}}}; }
};

// What solves the projections' Poisson equation: the geometric multigrid (poisson.hpp; any
// coefficients, iterative to pressure_tolerance) or fast transforms (fft_poisson.hpp: direct, to
// round-off, any cell counts, constant coefficients only: the plain projection). Only the one
// chosen is built.
enum class PressureSolver { multigrid, fft };

template <int D>
class Flow {
 public:
  // pressure_tolerance: each projection's multigrid stops at residual <= this x max|div u*| (with
  // fft: the bound its residual is judged by, for the unconverged count).
  Flow(const Grid<D>& g, double viscosity, std::array<Boundary<D>, D> boundaries = {}, double pressure_tolerance = 1e-10,
       PressureSolver solver = PressureSolver::multigrid);

  const Grid<D>& grid() const { return grid_; }
  const std::array<Boundary<D>, D>& boundaries() const { return boundaries_; }
  Staggered<D>& velocity() { return u_; }
  const Staggered<D>& velocity() const { return u_; }
  // Kinematic pressure p / rho (m^2/s^2): after step(), the step's whole pressure impulse over dt,
  // (phi_1 / 2 + phi_2) / dt (the predictor's potential enters the corrector halved). Taking the
  // corrector's alone (2 phi_2 / dt, equal without bodies in a steady flow) mixes in the
  // immersion's own correction near bodies: DFG 2D-1's delta p came out 20 % high that way.
  const Field& pressure() const { return p_.v; }
  // The grid's velocity along x (the frame's), constant over a step.
  void set_frame_velocity(double uf) { frame_velocity_ = uf; }
  double frame_velocity() const { return frame_velocity_; }
  // The whole state a restart needs (velocity, pressure, the two projections' last two potentials
  // and steps, from which their next first guesses are extrapolated, the outlets' normal
  // velocities), flat, and back.
  std::vector<double> state() const;
  // The same handed over part by part (a checkpoint writes them without a copy of the whole).
  void write_state(const std::function<void(const double* part, std::size_t n)>& out) const;
  void set_state(const std::vector<double>& s);
  std::size_t state_size() const;  // the numbers in state()
  // Back to the state before the last step(), so that the step may be taken again (implicit
  // coupling's next sub-iteration): nothing is copied for it. A step keeps its start velocity as
  // u0 (a swap), writes its pressure into the previous step's buffer and each potential into a
  // third one (swapped in at its start), and saves the outlets' state (a slab) before advancing
  // it; rewind swaps back, so the step taken again is the same bits as the first with the same
  // input. Once per step: a second rewind, or one before any step, throws std::logic_error.
  void rewind();

  // Called after each stage's explicit update and before its projection with that stage's
  // weight in the step's momentum (1/2 for the predictor, 1 for the corrector, see step()).
  using Forcing = std::function<void(Staggered<D>& u, double weight)>;
  // One step of dt: predictor u* = P(F(u + dt R(u))), corrector u = P(F((u + u* + dt R(u*)) / 2)).
  // After each stage's projection: its potential (u -= (1 - chi) grad phi) and weight.
  using Projected = std::function<void(const Scalar<D>& phi, double weight)>;
  void step(double dt, const Forcing& forcing = {}, const Projected& projected = {});
  // The bodies' solid fraction per face: the projection becomes div((1 - chi) grad phi) = div u*,
  // u -= (1 - chi) grad phi (Weymouth & Yue 2011's BDIM projection; WaterLily's L = mu_0), so it
  // leaves the bodies' velocity where chi = 1. nullptr: the plain projection.
  // Call after the bodies move: the multigrid's coefficients are computed here, once per step.
  // With PressureSolver::fft, set_solid(chi) throws std::logic_error (constant coefficients only).
  void set_solid(const std::array<Field, D>* chi) {
    if (chi && fft_) throw std::logic_error("Flow::set_solid: the fft pressure solver needs constant coefficients (the plain projection)");
    solid_ = chi;
    if (poisson_) poisson_->set_solid(chi);
  }
  bool fft_pressure() const { return fft_ != nullptr; }
  // The largest step with CFL number cfl for convection (h / max|u - U_f|) and for diffusion
  // (h^2 / (2 D nu)); body velocities given as extra_speed.
  double stable_dt(double cfl, double extra_speed = 0) const;
  double max_divergence() const;   // max |div u| over the cells, 1/s
  int last_cycles() const { return cycles_; }  // V-cycles of the last step's two projections (fft: 1 a projection)
  // Of the last step's projections: how many stopped above the tolerance (at the V-cycle cap, or
  // stalled), and the largest residual any of them left, over max|div u*| (the tolerance's unit).
  int last_unconverged() const { return unconverged_; }
  double last_worst_residual() const { return worst_residual_; }
  double pressure_tolerance() const { return tolerance_; }
  // The outlet faces the last step held at no flux, since their state would have flowed in.
  std::size_t last_held_outlet_faces() const { return held_faces_; }
  // Of those, the fastest inflow refused (relative to the grid: at a held face before the
  // net-flux shift, or at the face next inside it) and the end it was at; speed 0 when none was
  // held.
  struct Refused {
    double speed = 0;
    int axis = 0, side = 0;
  };
  Refused last_refused_inflow() const { return refused_; }
  // max |u - U_f| over the faces (the convective speed stable_dt takes, without the bodies').
  double max_speed() const;
  static constexpr int max_cycles = 100;  // a projection's V-cycles at most

  // Convection and diffusion of u into r (component by component, at u's faces); u's ghosts
  // must be filled.
  void rhs(const Staggered<D>& u, Staggered<D>& r) const;
  // u onto div u = 0 (u -= grad phi), its ghosts filled after; p = phi / dt.
  void project(Staggered<D>& u, double dt);
  // Fills u's ghosts and boundary faces from the boundary conditions.
  void fill(Staggered<D>& u) const;

 private:
  void advance_outlets(double dt);
  // The field's normal velocity on the faces of end side of axis a (an outlet's state at the first
  // step), into v.
  void field_outlet(int a, int side, std::vector<double>& v) const;
  // u -= grad phi, phi solved from the first guess it holds; phi_per_p: the stage's potential per
  // unit pressure (dt in the predictor, dt / 2 in the corrector: p = (phi_1 / 2 + phi_2) / dt),
  // for the ambient-pressure ends' value.
  void solve_projection(Staggered<D>& u, Scalar<D>& phi, double phi_per_p);
  // f(axis, side, its potential's values on the end's faces) for each ambient-pressure end.
  template <class F>
  void for_ambient_ends(F&& f) {
    for (int a = 0; a < D; ++a)
      for (int side = 0; side < 2; ++side)
        if ((side == 0 ? boundaries_[a].low : boundaries_[a].high).type == Side::pressure) f(a, side, ambient_[a][side]);
  }
  // A projection's potential over the steps: the last step's (now), the one before (before),
  // and a buffer for the next (next; after a rewind, the potential of the step taken back). The
  // predictor's and the corrector's differ by about a factor 2, so each has its own.
  struct Potential {
    Scalar<D> now, before, next;
    explicit Potential(const Grid<D>& g) : now(g), before(g), next(g) {}
  };
  // At a step's start the buffers rotate, (now, before, next) <- (next, now, before), and now,
  // the step's potential, is set to its first guess: the linear extrapolation in time of the last
  // two (before and next now) as pressures, phi / dt, with two steps known; the last with one.
  void start_potential(Potential& phi, double dt);

  // The last two steps' dt and how many of them there are (0, 1 or 2), and the same before the
  // last step (for rewind).
  std::array<double, 2> dts_{0, 0}, dts_before_{0, 0};
  int known_ = 0, known_before_ = 0;

  Grid<D> grid_;
  double nu_, tolerance_;
  std::array<Boundary<D>, D> boundaries_;
  // Per axis: the flat index at coordinate 0 on that axis of every sample of the transverse
  // slab (ghosts included), whether that sample is interior, and per end and component the
  // boundary value there (outlets' normal component: the state).
  std::array<std::vector<std::size_t>, D> slab_;
  std::array<std::vector<char>, D> slab_interior_;
  std::array<std::array<std::array<std::vector<double>, D>, 2>, D> value_;
  std::array<std::array<std::vector<double>, 2>, D> ambient_;  // workspace: per ambient-pressure end, phi on its faces
  std::size_t held_faces_ = 0;  // the outlets' interior faces the last step held at no flux
  Refused refused_;             // and the fastest inflow among them
  double frame_velocity_ = 0;
  bool outlets_set_ = false;  // the outlets' state is taken from the field at the first step
  bool rewindable_ = false;   // a step was taken since the last rewind or set_state
  int cycles_ = 0;
  int unconverged_ = 0;
  double worst_residual_ = 0;
  Staggered<D> u_, u0_, r_;
  Scalar<D> p_, div_;
  Potential phi_predictor_, phi_;
  // The previous step's pressure and the outlets' state at the start of the last step: with the
  // potentials' buffers what rewind() restores.
  Scalar<D> p_before_;
  std::array<std::array<std::vector<double>, 2>, D> outlets_before_;
  std::unique_ptr<Multigrid<D>> poisson_;  // the one of these two the constructor chose; the other null
  std::unique_ptr<FftPoisson<D>> fft_;
  const std::array<Field, D>* solid_ = nullptr;
};

}  // namespace fish::ib
