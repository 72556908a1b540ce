// The model's data and state (libs/mbd/src/data.cpp): sizes checked on entry, and the state at
// t = 0 from the case's initial conditions.
#include "fish/mbd/data.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "fish/case/case.hpp"
#include "fish/mbd/case_model.hpp"
#include "fish/mbd/spatial.hpp"

namespace fish::mbd {
namespace {

Model model_of(const std::string& reference, const std::string& passive = "{stiffness: 2, damping: 0.1}") {
  cases::LoadOptions o;
  o.backend_schemas["vacuum"] = nlohmann::json::object();
  const std::string text = "name: d\ndimension: 3\ntime: {dt: 0.01, end: 1}\nbodies:\n"
                           "  - {name: A, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}\n"
                           "  - {name: B, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}\n"
                           "  - {name: C, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}\n"
                           "joints:\n"
                           "  - {name: J1, parent: A, child: B, origin: [1, 0, 0], passive: " + passive + "}\n"
                           "  - {name: J2, parent: A, child: C, origin: [-1, 0, 0], actuated: {angle: '0.3*cos(t)'}}\n"
                           "reference: " + reference + "\n";
  return build_model(cases::load_case(cases::parse_yaml_document(text, "d.yaml"), o));
}

// The reference body's initial velocities are given in the earth frame; the state's twist is in
// the body's: turned a quarter about z, an earth x velocity is the body's -y.
TEST(MbdData, TheInitialStateTakesTheCasesInitialConditions) {
  const Model m = model_of("{body: A, initial: {position: [1, 2, 3], orientation: [0, 0, 1.5707963267948966], "
                           "velocity: [1, 0, 0], angular_velocity: [0, 0, 0.5]}}",
                           "{stiffness: 2, damping: 0.1, initial_angle: 0.2, initial_rate: -0.4}");
  const State s = initial_state(m);
  EXPECT_EQ(s.position, Vec3(1, 2, 3));
  EXPECT_NEAR(s.orientation.angularDistance(Quat(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitZ()))), 0, 1e-15);
  EXPECT_NEAR((linear(s.twist) - Vec3(0, -1, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((angular(s.twist) - Vec3(0, 0, 0.5)).norm(), 0, 1e-15);
  const int b = m.body_index("B"), c = m.body_index("C");
  EXPECT_EQ(s.angle[b], 0.2);
  EXPECT_EQ(s.rate[b], -0.4);
  EXPECT_EQ(s.angle[c], 0);  // an actuated joint's angle is its law's (0.3 at t = 0), not the state's
  EXPECT_EQ(s.rate[c], 0);
}

// A prescribed DOF starts on its law: x = 0.5 + 0.1 sin(2 t) at x 0.5 moving at 0.2 (the rate by
// the expression's fourth-order central difference, h = 1e-3: truncation and round-off about 1e-13,
// cases::TimeFunction).
TEST(MbdData, APrescribedDofStartsOnItsLaw) {
  const State s = initial_state(model_of("{body: A, dofs: {x: {prescribed: '0.5 + 0.1*sin(2*t)'}}}"));
  EXPECT_NEAR(s.position.x(), 0.5, 1e-15);
  EXPECT_NEAR(linear(s.twist).x(), 0.2, 1e-12);
}

TEST(MbdData, DataAndStateOfAnotherModelAreRefused) {
  const Model three = model_of("{body: A}");
  Model two = three;
  two.bodies.pop_back();
  const Data data(three);
  EXPECT_EQ(data.twist.size(), 3u);
  EXPECT_EQ(data.angle.size(), 3);
  EXPECT_NO_THROW(check_sizes(three, data));
  try {
    check_sizes(two, data);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "mbd: Data was made for a model of 3 bodies, this one has 2");
  }
  EXPECT_THROW(check_sizes(two, initial_state(three)), std::invalid_argument);
  EXPECT_NO_THROW(check_sizes(three, initial_state(three)));
}

}  // namespace
}  // namespace fish::mbd
