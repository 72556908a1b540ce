// Time integration (libs/mbd/src/integrator.cpp): RK4 order and exactness on polynomials.
#include "fish/mbd/integrator.hpp"

#include <gtest/gtest.h>

#include "mbd_random_model.hpp"

namespace fish::mbd {
namespace {

using testing::random_tree;
using testing::RandomTree;

BodySpec body(const std::string& name, const std::string& parent, double mass, const Vec3& com, const Mat3& inertia) {
  BodySpec b;
  b.name = name, b.parent = parent, b.mass = mass, b.center_of_mass = com, b.inertia = inertia;
  return b;
}

// RK4 is fourth order: halving dt divides the error of a passive chain at t = 1 s by 16 (between
// 14 and 18: the asymptotic ratio with the next term still present).
TEST(MbdIntegrator, RungeKuttaIsFourthOrder) {
  RandomTree o;
  o.bodies = 4;
  o.seed = 31;
  const Model model = build_model(random_tree(o));
  auto run = [&](int steps) {
    Data data(model);
    State s = initial_state(model);
    for (int n = 0; n < steps; ++n) rk4_step(model, data, s, n * (1.0 / steps), 1.0 / steps);
    Eigen::VectorXd y(13 + 2 * model.size());
    y << s.position, s.orientation.coeffs(), s.twist, s.angle, s.rate;
    return y;
  };
  const Eigen::VectorXd reference = run(3200);
  const double e1 = (run(50) - reference).norm(), e2 = (run(100) - reference).norm();
  std::printf("RK4 error ratio dt -> dt/2: %.3f\n", e1 / e2);
  EXPECT_GT(e1 / e2, 14.0);
  EXPECT_LT(e1 / e2, 18.0);
}

// The stage observer sees each of the four stages once, with weights dt/6, dt/3, dt/3, dt/6, and
// the weighted sum of the reference body's stage accelerations is the step's change of its twist
// (the RK4 update itself): to round-off, 1e-14 relative, on a passive random tree.
TEST(MbdIntegrator, TheStageObserverSumsAsTheStepIntegrates) {
  RandomTree o;
  o.bodies = 4;
  o.seed = 7;
  const Model model = build_model(random_tree(o));
  Data data(model);
  State s = initial_state(model);
  rk4_step(model, data, s, 0.0, 0.05);  // away from the initial state's symmetries
  const Vec6 before = s.twist;
  std::vector<double> weights;
  Vec6 sum = Vec6::Zero();
  const double dt = 0.05;
  rk4_step(model, data, s, 0.05, dt, {}, [&](const Model&, const Data& d, double w) {
    weights.push_back(w);
    sum += w * d.acceleration[0];
  });
  ASSERT_EQ(weights.size(), 4u);
  const double expected[4] = {dt / 6, dt / 3, dt / 3, dt / 6};
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(weights[static_cast<std::size_t>(i)], expected[i]) << i;
  EXPECT_GT((s.twist - before).norm(), 1e-6);
  EXPECT_LE((sum - (s.twist - before)).norm(), 1e-14 * (1 + before.norm()));
}

// One free body under gravity falls at g: z = -g t^2 / 2 exactly for RK4 (a quadratic); with its
// buoyancy equal to its weight it stays at rest. Tolerance: round-off, 1e-12 m.
TEST(MbdIntegrator, FreeFallAndNeutralBuoyancy) {
  ModelSpec spec;
  spec.gravity = Vec3(0, 0, -9.81);
  spec.fluid_density = 1000;
  spec.bodies = {body("B0", "", 2, Vec3(0.1, 0, 0), 0.1 * Mat3::Identity())};
  {
    const Model model = build_model(spec);
    Data data(model);
    State state = initial_state(model);
    for (int n = 0; n < 100; ++n) rk4_step(model, data, state, n * 0.01, 0.01);
    EXPECT_NEAR(state.position.z(), -0.5 * 9.81 * 1.0, 1e-12);
    EXPECT_NEAR(state.twist.tail<3>().norm(), 0, 1e-12);
  }
  spec.bodies[0].volume = 2.0 / 1000;
  spec.bodies[0].center_of_buoyancy = Vec3(0.1, 0, 0);
  const Model model = build_model(spec);
  Data data(model);
  State state = initial_state(model);
  for (int n = 0; n < 100; ++n) rk4_step(model, data, state, n * 0.01, 0.01);
  EXPECT_NEAR(state.position.norm(), 0, 1e-12);
}

// A free DOF held until t_h (ReferenceDof::held_until) stays exactly at rest up to t_h and then
// falls. RK4 meets the release inside the step that starts at t_h: its first stage (t = t_h) still
// sees the DOF held, the other three free, so that step ends at z = -g dt^2 / 3, v = -5 g dt / 6,
// and the exact fall from there gives z(1 s) = -g dt^2 / 3 - 5 g dt s / 6 - g s^2 / 2 with
// s = 1 - t_h - dt (to round-off, 1e-12 m): the release is sharp to within one step. x, free
// throughout with no force along it, stays at 0.
TEST(MbdIntegrator, AHeldDofIsLockedUntilItsTimeThenFree) {
  ModelSpec spec;
  spec.gravity = Vec3(0, 0, -9.81);
  spec.fluid_density = 1000;
  spec.bodies = {body("B0", "", 2, Vec3::Zero(), 0.1 * Mat3::Identity())};  // no moment about the hold
  spec.reference.dofs[2].held_until = 0.5;
  const Model model = build_model(spec);
  Data data(model);
  State state = initial_state(model);
  int n = 0;
  for (; n < 50; ++n) rk4_step(model, data, state, n * 0.01, 0.01);
  EXPECT_EQ(state.position.z(), 0.0);
  EXPECT_EQ(state.twist.head<3>().norm(), 0.0);
  for (; n < 100; ++n) rk4_step(model, data, state, n * 0.01, 0.01);
  const double g = 9.81, dt = 0.01, s = 1 - 0.5 - dt;
  EXPECT_NEAR(state.position.z(), -g * dt * dt / 3 - 5 * g * dt * s / 6 - g * s * s / 2, 1e-12);
  EXPECT_NEAR(state.position.x(), 0, 1e-12);

  spec.reference.dofs[2].mode = DofMode::locked;  // only a free DOF can be held
  EXPECT_THROW(build_model(spec), std::invalid_argument);
}

}  // namespace
}  // namespace fish::mbd
