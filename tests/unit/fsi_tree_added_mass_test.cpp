// The whole tree's added mass beyond its bodies' own estimates (libs/fsi/src/tree_added_mass.cpp),
// against the equivalent ellipse worked out by hand. Two rods of mass m, length L and width w, one
// behind the other along -x (B0 from 0 to -L, B1 from -L to -2L): together a rod of mass 2m and
// length 2L, centred at x = -L, whose central moments m_tot (2L)^2 / 12 and m_tot w^2 / 12 give
// the ellipse semi-axes a^2 = 4 I_yy / m_tot = 4 L^2 / 3, b^2 = w^2 / 3. In potential flow (Lamb
// sec. 72) that ellipse has m_x = rho pi b^2, m_y = rho pi a^2, I_z = rho pi (a^2 - b^2)^2 / 8 at its
// centre; at B0's origin the yaw row picks up the lateral mass at arm -L. Tolerances: rounding.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fish/fsi/tree_added_mass.hpp"
#include "fish/mbd/dynamics.hpp"

namespace {

using namespace fish;
using fish::mbd::Mat6;
using fish::mbd::Vec3;

constexpr double m = 0.2, L = 0.01, w = 0.002, rho = 1000, pi = std::numbers::pi;

mbd::BodySpec rod(const std::string& name, const std::string& parent) {
  mbd::BodySpec b;
  b.name = name, b.parent = parent, b.mass = m;
  b.center_of_mass = Vec3(-L / 2, 0, 0);
  b.inertia = Vec3(m * w * w / 12, m * L * L / 12, m * (L * L + w * w) / 12).asDiagonal();
  return b;
}

mbd::Model two_rods(double yaw) {
  mbd::ModelSpec spec;
  spec.dimension = 2;
  spec.bodies = {rod("B0", ""), rod("B1", "B0")};
  spec.bodies[1].joint.name = "J1";
  spec.bodies[1].joint.kind = mbd::JointKind::fixed;
  mbd::set_axis_placement(spec.bodies[1].joint, Vec3(-L, 0, 0), Vec3::UnitZ(), Vec3::Zero(), 0);
  spec.reference.orientation = Vec3(0, 0, yaw);
  spec.reference.position = Vec3(0.3, -0.1, 0);
  return mbd::build_model(spec);
}

Mat6 excess(const mbd::Model& model, const std::vector<Mat6>& estimates) {
  mbd::Data data(model);
  mbd::forward_kinematics(model, data, mbd::initial_state(model), 0);
  return fsi::tree_added_mass_excess(model, data, estimates, 2, rho);
}

// The two rods' equivalent ellipse at B0's origin, B0's frame.
Mat6 expected_whole() {
  const double a2 = 4 * L * L / 3, b2 = w * w / 3, my = rho * pi * a2;
  Mat6 e = Mat6::Zero();
  e(0, 0) = rho * pi * b2;
  e(1, 1) = my;
  e(5, 5) = rho * pi * (a2 - b2) * (a2 - b2) / 8 + my * L * L;
  e(1, 5) = e(5, 1) = -L * my;  // the moment about B0's origin of a lateral force at x = -L
  return e;
}

TEST(FsiTreeAddedMass, WithoutEstimatesItIsTheWholeTreesEquivalentEllipse) {
  const Mat6 e = expected_whole();
  const Mat6 got = excess(two_rods(0), {Mat6::Zero(), Mat6::Zero()});
  EXPECT_LE((got - e).norm(), 1e-12 * e.norm()) << got;
}

TEST(FsiTreeAddedMass, IsWrittenInTheReferenceBodysFrameWhateverItsPose) {
  const Mat6 straight = excess(two_rods(0), {Mat6::Zero(), Mat6::Zero()});
  const Mat6 turned = excess(two_rods(0.7), {Mat6::Zero(), Mat6::Zero()});
  EXPECT_LE((turned - straight).norm(), 1e-12 * straight.norm());
}

TEST(FsiTreeAddedMass, SubtractsTheBodiesEstimatesAndDropsWhatTheyAlreadyExceed) {
  // B1's own estimate: a lateral mass of 0.3 m_y at its origin (x = -L in B0), and an axial one
  // 100 times the whole's. The lateral excess is the rest; the axial direction is dropped.
  const Mat6 whole = expected_whole();
  Mat6 b1 = Mat6::Zero();
  b1(1, 1) = 0.3 * whole(1, 1);
  b1(0, 0) = 100 * whole(0, 0);
  const Mat6 got = excess(two_rods(0), {Mat6::Zero(), b1});
  Mat6 e = whole;
  e(0, 0) = 0;
  e(1, 1) -= b1(1, 1);
  e(1, 5) = e(5, 1) = whole(1, 5) + L * b1(1, 1);
  e(5, 5) -= b1(1, 1) * L * L;
  EXPECT_LE((got - e).norm(), 1e-12 * whole.norm()) << got << "\n\n" << e;
}

TEST(FsiTreeAddedMass, IsZeroForOneBodyAndChecksSizes) {
  mbd::ModelSpec spec;
  spec.dimension = 2;
  spec.bodies = {rod("B0", "")};
  EXPECT_EQ(excess(mbd::build_model(spec), {Mat6::Identity()}), Mat6::Zero());
  EXPECT_THROW(excess(two_rods(0), {Mat6::Zero()}), std::invalid_argument);
}

}  // namespace
