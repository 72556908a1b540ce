// Building a model (libs/mbd/src/model.cpp): ordering, joint placements, and the errors.
#include "fish/mbd/model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fish/mbd/dynamics.hpp"

namespace fish::mbd {
namespace {

BodySpec body(const std::string& name, const std::string& parent) {
  BodySpec b;
  b.name = name, b.parent = parent, b.mass = 1, b.inertia = 0.1 * Mat3::Identity();
  b.joint.name = "to_" + name;
  b.joint.motion = [](double) { return Motion{}; };
  return b;
}

std::string error_of(const ModelSpec& spec) {
  try {
    build_model(spec);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(MbdModel, OrdersParentsFirst) {
  ModelSpec spec;
  spec.bodies = {body("tail", "mid"), body("fin", "head"), body("mid", "head"), body("head", "")};
  const Model m = build_model(spec);
  ASSERT_EQ(m.size(), 4);
  EXPECT_EQ(m.bodies[0].name, "head");
  for (int k = 1; k < m.size(); ++k) EXPECT_LT(m.bodies[k].parent, k);
  EXPECT_EQ(m.bodies[m.body_index("tail")].parent, m.body_index("mid"));
  EXPECT_EQ(m.bodies[0].children.size(), 2u);
}

TEST(MbdModel, RefusesBadTrees) {
  ModelSpec two_roots;
  two_roots.bodies = {body("a", ""), body("b", "")};
  EXPECT_NE(error_of(two_roots).find("both have no parent"), std::string::npos);
  ModelSpec cycle;
  cycle.bodies = {body("a", ""), body("b", "c"), body("c", "b")};
  EXPECT_NE(error_of(cycle).find("cycle"), std::string::npos);
  ModelSpec unknown;
  unknown.bodies = {body("a", ""), body("b", "x")};
  EXPECT_NE(error_of(unknown).find("parent x is not a body"), std::string::npos);
  ModelSpec massless;
  massless.bodies = {body("a", "")};
  massless.bodies[0].mass = 0;
  EXPECT_NE(error_of(massless).find("mass must be positive"), std::string::npos);
  ModelSpec bad_inertia;
  bad_inertia.bodies = {body("a", "")};
  bad_inertia.bodies[0].inertia(0, 0) = -1;
  EXPECT_NE(error_of(bad_inertia).find("positive semi-definite"), std::string::npos);
  ModelSpec no_law;
  no_law.bodies = {body("a", ""), body("b", "a")};
  no_law.bodies[1].joint.motion = nullptr;
  EXPECT_NE(error_of(no_law).find("needs an angle law"), std::string::npos);
  ModelSpec mixed;
  mixed.bodies = {body("a", "")};
  mixed.reference.dofs[5] = {DofMode::prescribed, [](double) { return Motion{}; }};
  EXPECT_NE(error_of(mixed).find("reference rotations"), std::string::npos);
}

// The user-facing form (origin, axis, child origin, zero angle) and Khalil's parameters (eq. 3.13)
// describe the same hinge: alpha = pi/2 turns z onto -y, so rot(x, pi/2) rot(z, q + theta) =
// rot(-y, q + theta) rot(x, pi/2): the same motion, child frames a fixed rot(x, pi/2) apart.
TEST(MbdModel, AxisFormMatchesKhalilForm) {
  Joint a, k;
  set_axis_placement(a, Vec3(0.7, 0, 0), Vec3(0, -1, 0), Vec3::Zero(), 0.25);
  set_khalil_placement(k, std::numbers::pi / 2, 0.7, 0.25, 0);
  for (double theta : {0.0, 0.4, -1.3}) {
    const Placement pa = joint_placement(a, theta), pk = joint_placement(k, theta);
    EXPECT_LE((pa.translation - pk.translation).norm(), 1e-15);
    EXPECT_LE((pa.rotation * rotation_x(std::numbers::pi / 2).rotation - pk.rotation).norm(), 1e-15);
  }
}

TEST(MbdModel, JointAxisIsTheChildFrameTwistOfTheHinge) {
  // Joint at (1, 0, 0) in the parent, at (-0.5, 0, 0) in the child, about z: the child origin
  // sits 0.5 ahead of the hinge, so a unit rate moves it with (0, 0.5, 0) and turns it about z.
  ModelSpec spec;
  spec.bodies = {body("a", ""), body("b", "a")};
  set_axis_placement(spec.bodies[1].joint, Vec3(1, 0, 0), Vec3::UnitZ(), Vec3(-0.5, 0, 0), 0);
  const Model m = build_model(spec);
  Vec6 expected;
  expected << 0, 0.5, 0, 0, 0, 1;  // child_origin x axis = (-0.5, 0, 0) x (0, 0, 1) = (0, 0.5, 0)
  EXPECT_LE((m.bodies[1].joint.axis - expected).norm(), 1e-15);
  // The child origin is 1.5 from the parent's: at theta = 0 it is at (1.5, 0, 0).
  EXPECT_LE((joint_placement(m.bodies[1].joint, 0).translation - Vec3(1.5, 0, 0)).norm(), 1e-15);
}

}  // namespace
}  // namespace fish::mbd
