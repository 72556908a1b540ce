// A case's multibody model (libs/mbd/src/case_model.cpp).
#include "fish/mbd/case_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fish/mbd/dynamics.hpp"

namespace fish::mbd {
namespace {

cases::Case load(const std::string& relative, std::vector<std::string> overrides = {}) {
  cases::LoadOptions o;
  for (const auto& s : overrides) o.overrides.push_back(cases::parse_override(s));
  o.backend_schemas["vacuum"] = nlohmann::json::object();
  o.backend_schemas["ib"] = nlohmann::json::object();  // the swimmers' examples run on ib
  return cases::load_case(std::string(FISHKIT_SOURCE_DIR) + "/" + relative, o);
}

TEST(MbdCaseModel, ThreeLinkIsATreeOnAPlanarReference) {
  const Model m = build_model(load("examples/three-link/case.yaml"));
  ASSERT_EQ(m.size(), 3);
  EXPECT_EQ(m.bodies[0].name, "B0");
  EXPECT_EQ(m.bodies[1].parent, 0);
  EXPECT_EQ(m.bodies[2].parent, 0);
  EXPECT_EQ(m.dimension, 2);
  for (int k : {2, 3, 4}) EXPECT_EQ(m.reference.dofs[k].mode, DofMode::locked);
  for (int k : {0, 1, 5}) EXPECT_EQ(m.reference.dofs[k].mode, DofMode::free);
  EXPECT_TRUE(m.gravity.isZero());
  // The hinge is the same point seen from both bodies at any angle: origin (0.6, 0, 0) in B0,
  // child_origin (-0.6, 0, 0) in B1.
  const Joint& j = m.bodies[m.body_index("B1")].joint;
  for (double theta : {0.0, 0.5, -1.0}) {
    const Placement p = joint_placement(j, theta);
    EXPECT_LE((p.apply(Vec3(-0.6, 0, 0)) - Vec3(0.6, 0, 0)).norm(), 1e-15);
  }
  // The laws: theta1 = cos(t - pi/2) = sin t.
  const Motion q = j.motion(0.3);
  EXPECT_NEAR(q.value, std::sin(0.3), 1e-15);
  // Rates of an expression: 4th-order central differences, h = 1e-3 T = 6.3e-3 s, truncation
  // h^4/30 max|f^(5)| = 5e-11 (case_expression_test checks the bound).
  EXPECT_NEAR(q.rate, std::cos(0.3), 1e-10);
  EXPECT_NEAR(q.acceleration, -std::sin(0.3), 1e-8);
  // Mass and inertia as written: Izz = m (a^2 + b^2) / 16 for the ellipse of axes a, b.
  const double m0 = std::numbers::pi * 0.5 * 0.05;
  EXPECT_NEAR(m.bodies[0].mass, m0, 1e-15);
  EXPECT_NEAR(m.bodies[0].inertia(2, 2), m0 * (0.25 + 0.0025) / 4, 1e-15);
}

TEST(MbdCaseModel, GravityAndBuoyancy) {
  const Model m = build_model(load("examples/pufferfish/case.yaml", {"gravity.enabled=true"}));
  EXPECT_EQ(m.gravity, Vec3(0, 0, -9.81));
  // The pufferfish is at the density of water: weight and buoyancy cancel body by body.
  Data data(m);
  forward_kinematics(m, data, initial_state(m), 0);
  for (int k = 0; k < m.size(); ++k) EXPECT_LE(linear(gravity_wrench(m, data, k)).norm(), 1e-15);
  const Model no_buoyancy = build_model(load("examples/pufferfish/case.yaml", {"gravity.enabled=true", "gravity.buoyancy=false"}));
  Data d2(no_buoyancy);
  forward_kinematics(no_buoyancy, d2, initial_state(no_buoyancy), 0);
  EXPECT_NEAR(linear(gravity_wrench(no_buoyancy, d2, 0)).z(), -9.81 * no_buoyancy.bodies[0].mass, 1e-15);
}

TEST(MbdCaseModel, PassiveJointAndPrescribedReference) {
  cases::LoadOptions o;
  o.backend_schemas["vacuum"] = nlohmann::json::object();
  const std::string text = R"yaml(name: p
dimension: 2
time: {dt: 0.01, end: 1}
bodies:
  - {name: A, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
  - {name: B, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}
joints:
  - {name: J, parent: A, child: B, origin: [1, 0, 0], passive: {stiffness: 2, damping: 0.1, initial_angle: 0.2}}
reference: {body: A, dofs: {x: {prescribed: "0.1*sin(t)"}}}
)yaml";
  const Model m = build_model(cases::load_case(cases::parse_yaml_document(text, "p.yaml"), o));
  const Joint& j = m.bodies[m.body_index("B")].joint;
  EXPECT_EQ(j.drive, Drive::passive);
  EXPECT_EQ(j.stiffness, 2);
  EXPECT_EQ(j.damping, 0.1);
  EXPECT_EQ(initial_state(m).angle[1], 0.2);
  EXPECT_EQ(m.reference.dofs[0].mode, DofMode::prescribed);
  EXPECT_NEAR(m.reference.dofs[0].motion(0.5).value, 0.1 * std::sin(0.5), 1e-15);
  EXPECT_NEAR(initial_state(m).position.x(), 0.0, 1e-15);
}

}  // namespace
}  // namespace fish::mbd
