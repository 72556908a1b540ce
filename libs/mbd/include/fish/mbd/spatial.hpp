// Spatial (6D) algebra for the multibody core, in the thesis's conventions (Ch. 3, after Khalil
// and Porez et al.): a twist is eta = (V, Omega), linear part first; a wrench is (F, N), force
// first, moment about the frame origin. Everything a body owns is written in its own frame, at
// its own origin O_j.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fish::mbd {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Quat = Eigen::Quaterniond;

// The skew-symmetric matrix of v: skew(v) w = v x w (the "hat" of eq. 3.16).
inline Mat3 skew(const Vec3& v) {
  Mat3 s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

inline Vec3 linear(const Vec6& x) { return x.head<3>(); }
inline Vec3 angular(const Vec6& x) { return x.tail<3>(); }
inline Vec6 stack(const Vec3& a, const Vec3& b) {
  Vec6 x;
  x << a, b;
  return x;
}

// A rigid placement of frame C in frame P: rotation (columns = C's axes in P) and the position
// of C's origin in P. As a homogeneous matrix it is ^P T_C of eqs. 3.13-3.14 and 3.30-3.31.
struct Placement {
  Mat3 rotation = Mat3::Identity();
  Vec3 translation = Vec3::Zero();

  static Placement identity() { return {}; }
  Placement operator*(const Placement& b) const {
    return {rotation * b.rotation, translation + rotation * b.translation};
  }
  Placement inverse() const { return {rotation.transpose(), -(rotation.transpose() * translation)}; }
  Vec3 apply(const Vec3& x) const { return rotation * x + translation; }
};

Placement rotation_x(double angle);
Placement rotation_z(double angle);
Placement translation(const Vec3& d);
// Rotation by angle about a unit axis (Rodrigues).
Mat3 axis_rotation(const Vec3& axis, double angle);
// A rotation taking the z axis onto the unit vector axis (the shortest one).
Mat3 align_z_with(const Vec3& axis);
// Roll, pitch, yaw (about earth x, y, z; R = Rz(yaw) Ry(pitch) Rx(roll)) and back.
Mat3 rpy_rotation(const Vec3& rpy);
Vec3 rpy_angles(const Mat3& rotation);

// The motion transform from the parent frame P to the child frame C of placement ^P T_C: the
// adjoint map Ad_{C g_P} of eq. 3.15, [[E, -E p^], [0, E]] with E = R^T. It maps a twist at P's
// origin in P's axes to the same rigid motion seen at C's origin in C's axes.
inline Vec6 motion_to_child(const Placement& pc, const Vec6& twist) {
  const Vec3 w = angular(twist);
  return stack(pc.rotation.transpose() * (linear(twist) + w.cross(pc.translation)),
               pc.rotation.transpose() * w);
}

// The dual map Ad^T: a wrench at C's origin in C's axes to the same wrench at P's origin in P.
inline Vec6 force_to_parent(const Placement& pc, const Vec6& wrench) {
  const Vec3 f = pc.rotation * linear(wrench);
  return stack(f, pc.rotation * angular(wrench) + pc.translation.cross(f));
}

// The moment about point `to` of a force whose moment about point `from` is `moment` (all in one
// frame): M_to = M_from + (from - to) x F.
inline Vec3 moment_about(const Vec3& moment, const Vec3& force, const Vec3& from, const Vec3& to) {
  return moment + (from - to).cross(force);
}

// Ad^T I Ad: a symmetric spatial (or articulated) inertia in C to P (eqs. 3.20-3.21).
Mat6 inertia_to_parent(const Placement& pc, const Mat6& inertia_child);

// Spatial cross products for a twist v = (V, Omega): crm(v) m acts on motions, crf(v) f = -crm(v)^T f
// on forces. With them the bias force of eq. 3.18 is crf(eta) (M eta).
inline Vec6 cross_motion(const Vec6& v, const Vec6& m) {
  const Vec3 V = linear(v), W = angular(v);
  return stack(W.cross(linear(m)) + V.cross(angular(m)), W.cross(angular(m)));
}
inline Vec6 cross_force(const Vec6& v, const Vec6& f) {
  const Vec3 V = linear(v), W = angular(v);
  return stack(W.cross(linear(f)), W.cross(angular(f)) + V.cross(linear(f)));
}

// The spatial inertia of a body at its frame origin, eq. 3.19: [[m 1, -m c^], [m c^, I_O]], where
// c is the centre of mass and I_O = I_G + m (c.c 1 - c c^T) the inertia about the origin.
Mat6 spatial_inertia(double mass, const Vec3& center_of_mass, const Mat3& inertia_about_com);

}  // namespace fish::mbd
