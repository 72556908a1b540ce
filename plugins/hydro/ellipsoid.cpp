// The ellipsoid model (blunt bodies; in 2D every body): the body as the solid ellipsoid (ellipse)
// of its mass and central moments, centred at its centre of mass, body axes principal.
//
// Reactive: the fluid impulse of potential flow, P = R M_t R^T v_c and L = R I_a R^T omega (v_c the
// centre's velocity relative to the current; M_t, I_a from Lamb, fish/geometry/potential_flow.hpp)
// gives Kirchhoff's force and moment on the body, F = -dP/dt and M_c = -dL/dt - v_c x P (Lamb,
// sec. 124; the second term is the Munk moment), dP/dt as (P(t + dt) - P(t)) / dt.
// Resistive, in the manner of MuJoCo's ellipsoid fluid model:
//   pressure drag  F = -1/2 rho C_D A |v_c| v_c, A the ellipsoid's area projected along v_c,
//                  A = pi sqrt((b c vx)^2 + (a c vy)^2 + (a b vz)^2) / |v| (2D: the projected
//                  length 2 sqrt((b vx)^2 + (a vy)^2) / |v| per metre of depth);
//   skin friction  F = -1/2 rho C_f S |v_x| v_x e_x on the wetted area S for flow along the body axis;
//   angular drag   M_z = -(4/15) rho C_w c (a^4 + b^4) |w_z| w_z (and cyclically): quadratic drag
//                  on the strips of the two central sections through the turning axis, each of the
//                  ellipsoid's local height (2D: a unit depth, M_z = -rho C_w (a^4 + b^4) |w| w / 4).
#include <cmath>
#include <stdexcept>

#include "hydro.hpp"
#include "fish/geometry/potential_flow.hpp"

namespace fish::hydro {

namespace {

class Ellipsoid final : public Model {
 public:
  Ellipsoid(const BodyGeometry& g, double rho, const Coefficients& c) : rho_(rho), c_(c), dimension_(g.dimension), center_(g.center_of_mass) {
    std::array<double, 3> axes;
    if (!potential_flow::equivalent_semi_axes(g.dimension, g.mass, g.inertia(0, 0), g.inertia(1, 1), g.inertia(2, 2), axes))
      throw std::invalid_argument("body " + g.name + " has no equivalent ellipsoid (its inertia is not that of a solid)");
    a_ = axes[0], b_ = axes[1], cc_ = axes[2];
    const auto added = dimension_ == 2 ? potential_flow::ellipse(rho, a_, b_) : potential_flow::ellipsoid(rho, a_, b_, cc_);
    translation_ = Vec3(added.translation.data());
    rotation_ = Vec3(added.rotation.data());
    if (c_.drag < 0) c_.drag = dimension_ == 2 ? 1.0 : 0.5;
    if (dimension_ == 2) {
      wetted_ = M_PI * (3 * (a_ + b_) - std::sqrt((3 * a_ + b_) * (a_ + 3 * b_)));  // Ramanujan's perimeter
    } else {
      const double p = 1.6075;  // Knud Thomsen's surface area, within 1.1 %
      wetted_ = 4 * M_PI * std::pow((std::pow(a_ * b_, p) + std::pow(a_ * cc_, p) + std::pow(b_ * cc_, p)) / 3, 1 / p);
    }
  }
  const char* name() const override { return "ellipsoid"; }

  Load solve(const Motion& m, double dt, std::vector<PointForce>* points) override {
    const Vec3 r = m.R * center_;
    const Vec3 v = m.at(r);
    const Vec3 vb = m.R.transpose() * v, wb = m.R.transpose() * m.omega;
    Vec3 force = Vec3::Zero(), moment = Vec3::Zero();
    trial_P_ = m.R * translation_.cwiseProduct(vb);
    trial_L_ = m.R * rotation_.cwiseProduct(wb);
    if (c_.added_mass) {
      if (dt > 0) force -= (trial_P_ - P_) / dt, moment -= (trial_L_ - L_) / dt;
      moment -= v.cross(trial_P_);
    }
    const double speed = vb.norm();
    if (speed > 0) {
      const Vec3 u = vb / speed;
      const double area = dimension_ == 2
                              ? 2 * std::sqrt(b_ * b_ * u.x() * u.x() + a_ * a_ * u.y() * u.y())
                              : M_PI * std::sqrt(std::pow(b_ * cc_ * u.x(), 2) + std::pow(a_ * cc_ * u.y(), 2) + std::pow(a_ * b_ * u.z(), 2));
      force -= 0.5 * rho_ * c_.drag * area * speed * v;
      force -= 0.5 * rho_ * c_.friction * wetted_ * std::abs(vb.x()) * vb.x() * m.R.col(0);
    }
    Vec3 mb = Vec3::Zero();
    if (dimension_ == 2) {
      mb.z() = -rho_ * c_.angular_drag * (std::pow(a_, 4) + std::pow(b_, 4)) / 4 * std::abs(wb.z()) * wb.z();
    } else {
      const double k = 4.0 / 15.0 * rho_ * c_.angular_drag;
      mb.x() = -k * a_ * (std::pow(b_, 4) + std::pow(cc_, 4)) * std::abs(wb.x()) * wb.x();
      mb.y() = -k * b_ * (std::pow(a_, 4) + std::pow(cc_, 4)) * std::abs(wb.y()) * wb.y();
      mb.z() = -k * cc_ * (std::pow(a_, 4) + std::pow(b_, 4)) * std::abs(wb.z()) * wb.z();
    }
    moment += m.R * mb;
    Load load;
    load.force = force;
    load.moment = moment + r.cross(force);  // about the body origin
    load.power = -(force.dot(v) + moment.dot(m.omega));
    if (points) points->push_back({m.origin + r, force});
    return load;
  }
  void accept() override { P_ = trial_P_, L_ = trial_L_; }

  Mat6 added_mass() const override {
    Mat6 out = shifted(translation_.asDiagonal(), center_);
    out.block<3, 3>(3, 3) += rotation_.asDiagonal();
    return c_.added_mass ? out : Mat6::Zero();
  }
  std::vector<double> state() const override { return {P_[0], P_[1], P_[2], L_[0], L_[1], L_[2]}; }
  void set_state(const std::vector<double>& s) override {
    if (s.size() != 6) throw std::invalid_argument("ellipsoid state: 6 numbers expected");
    P_ = Vec3(s[0], s[1], s[2]), L_ = Vec3(s[3], s[4], s[5]);
    trial_P_ = P_, trial_L_ = L_;
  }

 private:
  double rho_;
  Coefficients c_;
  int dimension_;
  Vec3 center_;
  double a_ = 0, b_ = 0, cc_ = 0, wetted_ = 0;
  Vec3 translation_, rotation_;
  Vec3 P_ = Vec3::Zero(), L_ = Vec3::Zero(), trial_P_ = Vec3::Zero(), trial_L_ = Vec3::Zero();
};

}  // namespace

std::unique_ptr<Model> make_ellipsoid(const BodyGeometry& g, double rho, const Coefficients& c) {
  return std::make_unique<Ellipsoid>(g, rho, c);
}

Mat6 shifted(const Mat3& M, const Vec3& r) {
  Mat3 rx;
  rx << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  Mat6 out;
  out.block<3, 3>(0, 0) = M;
  out.block<3, 3>(0, 3) = -M * rx;
  out.block<3, 3>(3, 0) = rx * M;
  out.block<3, 3>(3, 3) = -rx * M * rx;
  return out;
}

}  // namespace fish::hydro
