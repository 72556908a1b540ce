// Immersed bodies on the grid by the boundary data immersion method in its zeroth-order form
// (Weymouth & Yue, J. Comput. Phys. 230 (2011) 6233, eq. 21 with mu_1 = 0; the implicit limit of
// Brinkman penalisation as in CUP2D, Gazzola et al. 2011): after each stage's explicit update,
//   u <- u + chi (u_s - u),
// chi the body's smoothed volume fraction at each velocity face and u_s the body's velocity
// there, then the projection. Chosen because it needs nothing but a signed distance and a
// velocity per face, so any number of rigid, articulated or deforming bodies cost the same, it
// has no stiff penalty parameter.
//
// chi = H_eps(-phi), phi the signed distance to the surface (negative inside), smoothed over
// eps each side (one cell unless the case's smoothing says otherwise): H(x) = (1 + x/eps + sin(pi x/eps)/pi)/2 (Weymouth & Yue's kernel
// integral). Closed surfaces (every edge shared by two elements) have an inside, found by ray
// parity along x; open ones (a fin as a sheet) are given a thickness: phi = |d| - t/2 with
// t = max(thickness, 2 h), so a fin is always at least two cells thick.
//
// The projection follows (penalise, then project, as CUP2D), so the velocity inside a body is
// its own again only to the projection's correction; the next stage's immersion restores it.
//
// The force on a body is its momentum exchange (Uhlmann, J. Comput. Phys. 209 (2005) 448, eq. 24,
// with the rigid-body "internal fluid" term of Kempe & Froehlich, J. Comput. Phys. 231 (2012)
// 3663, eq. 13):
//   F = -rho/dt sum_stages w_s sum_faces chi (u_s - u*) h^D + rho d/dt sum_faces chi u_s h^D,
// the first the momentum the body gave the fluid over the step (predictor weight 1/2, corrector
// 1: the predictor's velocity enters the corrector halved, see Flow::step; the projection moves
// no momentum inside the domain), the second the rate of change of the momentum of the fluid the
// body occupies, which the immersion also moves but which is the body's own. The moment is the
// same with r x, about the body's origin (the occupied fluid's angular momentum about a fixed
// point: the origin at the step's end).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "flow.hpp"
#include "nearest.hpp"

namespace fish::ib {

using Vec = std::array<double, 3>;

// A body's rest surface in its body frame: segments (2D) or triangles (3D).
struct Shape {
  int dimension = 2;
  std::vector<Vec> vertices;
  std::vector<std::array<std::int64_t, 3>> elements;  // 2 indices used in 2D
  bool closed = false;                                // every edge in exactly two elements
  // A closed shape's thickness: its vertices' extent along their principal axis of least spread
  // (a fin's or a slab's thickness, an ellipse's minor axis, a circle's diameter; 0 for an open
  // shape).
  double thickness = 0;
  static Shape of(int dimension, std::vector<Vec> vertices, std::vector<std::array<std::int64_t, 3>> elements);
};

// A body's motion at one instant (earth frame): pose, twist, and for a deforming body its vertices
// and their velocities (vertex_count x 3 each).
struct Placement {
  Vec position{};
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};  // body to earth, row-major
  Vec velocity{}, angular_velocity{};
  const double* vertices = nullptr;
  const double* vertex_velocities = nullptr;
};

// A placed body's surface: vertices and their velocities in grid coordinates (x - offset),
// earth-frame velocities.
struct Surface {
  std::vector<Vec> vertices, velocities;
};

// Per body: the momentum the immersion gave the fluid over a step, and the momentum of the
// fluid the body occupies.
struct Exchange {
  Vec linear{}, angular{};  // sum of w chi (u_s - u) h^D; angular: r x it, about the body origin
  // The work of that momentum at the body's own velocity, sum of its u_s component times u_s
  // (the body's power into the fluid, times dt / rho), and the part at the deformation's velocity
  // u_s - (V + omega x r) (deforming bodies only; 0 for rigid ones).
  double work = 0, deformation_work = 0;
};
struct Occupied {
  Vec momentum{};     // sum chi u_s h^D
  Vec moment{};       // sum x x chi u_s h^D, about the earth origin
};

template <int D>
class Bodies {
 public:
  // order 1 adds the first-moment correction of Weymouth & Yue (2011, eq. 21; WaterLily's
  // mu_1 term): u = u_s + (1 - chi) f + mu_1 n . grad f, f = u* - u_s.
  // smoothing: eps, the kernel's half width, in cells (1: Weymouth and Yue's and WaterLily's).
  // thicken: a closed body thinner than 2 h is thickened to 2 h (half_thickness).
  Bodies(const Grid<D>& g, std::vector<Shape> shapes, double thickness, int order = 0, double smoothing = 1,
         bool thicken = true);

  std::size_t size() const { return shapes_.size(); }
  // Rasterises every body at its placement; the grid's x is earth x - offset.
  void place(double offset, const std::vector<Placement>& at);
  // Whether the last place() changed any body's fractions (false when every body kept its pose:
  // the fractions are then bit for bit the call before's).
  bool moved() const { return moved_; }
  // u <- u + chi (u_s - u) on every face a body covers; each body's exchange gains weight x the
  // momentum that gave the fluid.
  void apply(Staggered<D>& u, double weight);
  // With the projection weighted by 1 - chi: the momentum the projection's potential phi gave the
  // fluid through the bodies (chi grad phi per face, the pressure impulse on each body) joins
  // each body's exchange with the stage's weight.
  void absorb(const Field& phi, double weight);
  const std::vector<Exchange>& exchange() const { return exchange_; }
  const std::vector<Occupied>& occupied() const { return occupied_; }
  // The momentum the fluid field u itself holds where the bodies are, sum chi u h^D (per body):
  // at the start, when the fluid need not move with the bodies yet.
  std::vector<Occupied> held(const Staggered<D>& u) const;

  // chi per component at every face of the grid.
  const std::array<Field, D>& fractions() const { return chi_; }
  const Shape& shape(std::size_t b) const { return shapes_[b]; }
  const Surface& surface(std::size_t b) const { return surfaces_[b]; }
  const Placement& placement(std::size_t b) const { return at_[b]; }
  double offset() const { return offset_; }
  double thickness() const { return thickness_; }
  double max_speed() const { return max_speed_; }   // the fastest surface point, m/s
  // Whether body b's surface, placed, comes within reach of the grid's cells (false for a body
  // wholly outside, or one without a surface).
  bool touches_grid(std::size_t b) const { return !boxes_[b].phi.empty(); }
  // How far body b's immersion reaches beyond its placed surface: the smoothing half width, plus
  // what a thin body is thickened by (half_thickness).
  double band(std::size_t b) const { return eps_ + half_thickness(b); }
  // The largest chi of any body at each cell centre (for the fields' mask), 0 elsewhere.
  Field mask() const;

 private:
  struct Box {  // a body's cells, lo .. lo + n - 1 on each axis, with one extra layer below
    Cell<D> lo{}, n{};
    std::vector<double> phi;  // signed distance at the cell centres
    std::vector<Vec> vel;     // deforming: the surface velocity at the closest point
    std::size_t at(const Cell<D>& c) const {
      std::size_t k = 0, s = 1;
      for (int d = 0; d < D; ++d) k += static_cast<std::size_t>(c[d] - lo[d]) * s, s *= static_cast<std::size_t>(n[d]);
      return k;
    }
  };
  // What body b's signed distance is taken down by: an open surface's thickness / 2 (at least h),
  // a closed one's h - t / 2 where it is thinner than 2 h (with thicken), else 0.
  double half_thickness(std::size_t b) const;
  void rasterise(std::size_t b, double offset, const Placement& p);
  Vec face_position(std::size_t k, int d) const;
  void exchange_at(int d, std::size_t t, double momentum);
  // sum chi v h^D per body (and its moment about the earth origin) of a velocity v(d, t, k) on
  // the touched faces (component d, slot t, flat index k).
  template <class V>
  std::vector<Occupied> momenta(V&& velocity) const;

  Grid<D> grid_;
  std::vector<Shape> shapes_;
  double thickness_;
  bool thicken_ = true;
  std::vector<Box> boxes_;
  std::vector<Placement> at_;
  double offset_ = 0;
  // Per component: chi per face; the faces touched (to clear them), and per touched face (its
  // slot) u_s, the owning body and mu_1 n (order 1); per face its slot, or -1.
  std::array<Field, D> chi_;
  std::array<std::vector<std::size_t>, D> touched_;
  std::array<std::vector<double>, D> us_;
  std::array<std::vector<std::int32_t>, D> owner_;
  std::array<std::vector<Vec>, D> mu1n_;
  std::array<FieldOf<std::int32_t>, D> slot_;
  std::vector<Surface> surfaces_;
  // Each body's search tree, built at its first placement: a rigid body's over its elements in
  // its body frame (its rest surface never changes, so the tree stays as built as it moves), a
  // deforming body's over its placed elements (refitted at each placement, rasterise).
  std::vector<std::optional<ElementTree>> tree_;
  std::vector<char> tree_rigid_;  // which frame each tree is in
  std::vector<Exchange> exchange_;
  std::vector<Occupied> occupied_;
  std::vector<double> radius_;  // the farthest vertex from the body origin
  bool placed_ = false;
  bool moved_ = true;
  double max_speed_ = 0;
  int order_ = 0;
  double eps_;  // the smoothing half width, m
};

// chi from the signed distance, smoothed over eps each side.
double smoothed_fraction(double phi, double eps);

}  // namespace fish::ib
