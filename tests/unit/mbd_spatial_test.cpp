// Spatial algebra (libs/mbd/src/spatial.cpp) against dense 6x6 forms. Tolerances: round-off, 1e-13.
#include "fish/mbd/spatial.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fish::mbd {
namespace {

Placement random_placement(int seed) {
  std::srand(seed);
  Placement p;
  p.rotation = Quat(Eigen::Vector4d::Random().normalized()).toRotationMatrix();
  p.translation = Vec3::Random();
  return p;
}

// Eq. 3.15 as a dense matrix: Ad = [[E, -E p^], [0, E]], E = R^T.
Mat6 adjoint(const Placement& p) {
  const Mat3 E = p.rotation.transpose();
  Mat6 A = Mat6::Zero();
  A.topLeftCorner<3, 3>() = E;
  A.topRightCorner<3, 3>() = -E * skew(p.translation);
  A.bottomRightCorner<3, 3>() = E;
  return A;
}

TEST(MbdSpatial, TransformsMatchTheDenseAdjoint) {
  for (int seed = 1; seed < 20; ++seed) {
    const Placement p = random_placement(seed);
    const Mat6 Ad = adjoint(p);
    const Vec6 v = Vec6::Random(), f = Vec6::Random();
    EXPECT_LE((motion_to_child(p, v) - Ad * v).norm(), 1e-13);
    EXPECT_LE((force_to_parent(p, f) - Ad.transpose() * f).norm(), 1e-13);
    Mat6 I = Mat6::Random();
    I = I * I.transpose();
    EXPECT_LE((inertia_to_parent(p, I) - Ad.transpose() * I * Ad).norm(), 1e-12);
    // Power is frame independent: f_c . v_c = (Ad^T f_c) . v_p.
    EXPECT_NEAR(f.dot(motion_to_child(p, v)), force_to_parent(p, f).dot(v), 1e-13);
  }
}

TEST(MbdSpatial, MovingAMomentsPointIsTheParentMapWithoutTurning) {
  // A wrench at C's origin moved to P's by force_to_parent with no rotation is the same force and
  // its moment about the other point; moving it back returns it.
  for (int seed = 1; seed < 10; ++seed) {
    Placement p = random_placement(seed);
    p.rotation.setIdentity();
    const Vec6 f = Vec6::Random();
    const Vec3 at_parent = moment_about(angular(f), linear(f), p.translation, Vec3::Zero());
    EXPECT_LE((at_parent - angular(force_to_parent(p, f))).norm(), 1e-14);
    EXPECT_LE((moment_about(at_parent, linear(f), Vec3::Zero(), p.translation) - angular(f)).norm(), 1e-14);
  }
}

TEST(MbdSpatial, CrossProductsAreDual) {
  // crf(v) = -crm(v)^T: f . crm(v) m = -(crf(v) f) . m.
  const Vec6 v = Vec6::Random(), m = Vec6::Random(), f = Vec6::Random();
  EXPECT_NEAR(f.dot(cross_motion(v, m)), -cross_force(v, f).dot(m), 1e-14);
  EXPECT_LE(cross_motion(v, v).norm(), 1e-15);
}

TEST(MbdSpatial, SpatialInertiaGivesMomentumAndEnergy) {
  // A point mass m at c moving with the body twist (V, Omega): momentum m (V + Omega x c),
  // angular momentum about O c x m (V + Omega x c), energy m |V + Omega x c|^2 / 2.
  const double m = 2.5;
  const Vec3 c(0.3, -0.2, 0.7), V(1, 2, -1), W(0.5, -0.3, 0.2);
  const Mat6 M = spatial_inertia(m, c, Mat3::Zero());
  const Vec6 h = M * stack(V, W);
  const Vec3 vc = V + W.cross(c);
  EXPECT_LE((linear(h) - m * vc).norm(), 1e-14);
  EXPECT_LE((angular(h) - c.cross(m * vc)).norm(), 1e-14);
  EXPECT_NEAR(0.5 * stack(V, W).dot(h), 0.5 * m * vc.squaredNorm(), 1e-14);
}

TEST(MbdSpatial, KhalilTransformIsEquation313) {
  const double alpha = 0.3, d = 0.7, q = -1.1, r = 0.4;
  const Placement T = rotation_x(alpha) * translation({d, 0, 0}) * rotation_z(q) * translation({0, 0, r});
  Eigen::Matrix4d expected;  // eq. 3.13 as printed
  expected << std::cos(q), -std::sin(q), 0, d, std::cos(alpha) * std::sin(q), std::cos(alpha) * std::cos(q),
      -std::sin(alpha), -r * std::sin(alpha), std::sin(alpha) * std::sin(q), std::sin(alpha) * std::cos(q),
      std::cos(alpha), r * std::cos(alpha), 0, 0, 0, 1;
  EXPECT_LE((T.rotation - expected.topLeftCorner<3, 3>()).norm(), 1e-15);
  EXPECT_LE((T.translation - expected.topRightCorner<3, 1>()).norm(), 1e-15);
}

TEST(MbdSpatial, RollPitchYawRoundTrip) {
  const Vec3 rpy(0.3, -0.4, 2.0);
  EXPECT_LE((rpy_angles(rpy_rotation(rpy)) - rpy).norm(), 1e-14);
  EXPECT_LE((align_z_with(Vec3(1, 2, 3).normalized()) * Vec3::UnitZ() - Vec3(1, 2, 3).normalized()).norm(), 1e-15);
}

}  // namespace
}  // namespace fish::mbd
