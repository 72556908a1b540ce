#include "fish/mbd/spatial.hpp"

#include <cmath>

namespace fish::mbd {

Placement rotation_x(double a) {
  Placement p;
  p.rotation << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return p;
}

Placement rotation_z(double a) {
  Placement p;
  p.rotation << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return p;
}

Placement translation(const Vec3& d) {
  Placement p;
  p.translation = d;
  return p;
}

Mat3 axis_rotation(const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

Mat3 align_z_with(const Vec3& axis) {
  return Quat::FromTwoVectors(Vec3::UnitZ(), axis.normalized()).toRotationMatrix();
}

Mat3 rpy_rotation(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

Vec3 rpy_angles(const Mat3& r) {
  // Inverse of R = Rz(yaw) Ry(pitch) Rx(roll); pitch in [-pi/2, pi/2].
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return {roll, pitch, yaw};
}

Mat6 inertia_to_parent(const Placement& pc, const Mat6& ic) {
  // Ad^T I Ad with Ad = [[E, -E p^], [0, E]], E = R^T, for a symmetric I (spatial and articulated
  // inertias are): rotate the blocks into P's axes, I' = [[A, B], [B^T, C]], then shift from C's
  // origin to P's: [[A, B - A p^], [(B - A p^)^T, C + X + X^T - p^ A p^]] with X = p^ B.
  const Mat3& R = pc.rotation;
  const Mat3 A = R * ic.topLeftCorner<3, 3>() * R.transpose();
  const Mat3 B = R * ic.topRightCorner<3, 3>() * R.transpose();
  const Mat3 C = R * ic.bottomRightCorner<3, 3>() * R.transpose();
  const Mat3 P = skew(pc.translation);
  const Mat3 AP = A * P;
  const Mat3 X = P * B;
  Mat6 out;
  out.topLeftCorner<3, 3>() = A;
  out.topRightCorner<3, 3>() = B - AP;
  out.bottomLeftCorner<3, 3>() = (B - AP).transpose();
  out.bottomRightCorner<3, 3>() = C + X + X.transpose() - P * AP;
  return out;
}

Mat6 spatial_inertia(double mass, const Vec3& c, const Mat3& inertia_com) {
  const Mat3 C = skew(c);
  Mat6 m;
  m.topLeftCorner<3, 3>() = mass * Mat3::Identity();
  m.topRightCorner<3, 3>() = -mass * C;
  m.bottomLeftCorner<3, 3>() = mass * C;
  // Parallel-axis theorem: I_O = I_G - m c^ c^ = I_G + m (c.c 1 - c c^T).
  m.bottomRightCorner<3, 3>() = inertia_com - mass * C * C;
  return m;
}

}  // namespace fish::mbd
