// The analytic test backend (plugins/analytic/analytic.cpp), whose answers the coupling tests rely
// on: drag -c1 (v - u) - c2 |v - u| (v - u) against the current u, and the equivalent ellipse's
// ideal-fluid added mass, F = -R M_a R^T a, M_a = rho pi diag(b^2, a^2) per metre of depth (a, b
// the semi-axes along body x and y), with a the body origin's change of velocity over the step.
// Exact formulas, so compared to round-off (1e-12 of the load).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fish/geometry/shapes.hpp"
#include "hydro_fixture.hpp"

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

const fish::backend::Plugin& analytic() {
  static const fish::backend::Registry registry = fish::backend::Registry::discover(fish::backend::plugin_search_path({}));
  return registry.get("analytic");
}

// An ellipse of semi-axes a = 0.1 along x and b = 0.02 along y, 1000 kg/m^3; its equivalent
// ellipse is itself (to the polygon's mass properties: 1e-3 at 256 points).
const double a = 0.1, b = 0.02, rho = 1000;
fish::backend::Instance ellipse(const nlohmann::json& config) {
  return fish::backend::Instance(analytic(), config,
                                 fish::test::hydro_model(2, {{"B", -1, fish::geometry::ellipse(2 * a, 2 * b, 256), rho}}));
}
Vector3d force(fish::backend::Instance& backend, double dt, const Quaterniond& q, const Vector3d& v) {
  std::vector<fish_wrench> loads;
  backend.solve(0, dt, {fish::test::motion(q, Vector3d::Zero(), v, Vector3d::Zero())}, loads);
  return fish::test::force(loads[0]);
}

TEST(Analytic, DragAgainstTheCurrent) {
  auto backend = ellipse({{"added_mass", false}, {"linear_drag", 0.3}, {"quadratic_drag", 2.0}, {"current", {0.1, -0.2, 0}}});
  const Vector3d v(0.5, 0.1, 0), rel = v - Vector3d(0.1, -0.2, 0);
  const Vector3d expected = -0.3 * rel - 2.0 * rel.norm() * rel;
  EXPECT_LE((force(backend, 0.01, Quaterniond::Identity(), v) - expected).norm(), 1e-12 * expected.norm());
}

// Accelerated from rest over one step along body x, then along body y of a body turned by 0.6 rad:
// the added mass of the major axis, rho pi b^2, and of the minor one, rho pi a^2, each along its axis.
TEST(Analytic, AddedMassOfTheEquivalentEllipseAlongEachAxis) {
  const double dt = 0.01, dv = 0.2, tol = 1e-3;  // the polygon's mass properties
  auto backend = ellipse(nlohmann::json::object());
  EXPECT_EQ(force(backend, 0, Quaterniond::Identity(), Vector3d::Zero()).norm(), 0.0);  // at rest, dt = 0
  backend.accept();
  const Vector3d along_x = force(backend, dt, Quaterniond::Identity(), Vector3d(dv, 0, 0));
  EXPECT_NEAR(along_x.x(), -rho * M_PI * b * b * dv / dt, tol * rho * M_PI * b * b * dv / dt);
  EXPECT_NEAR(along_x.y(), 0, 1e-12);

  const Quaterniond q(Eigen::AngleAxisd(0.6, Vector3d::UnitZ()));
  const Vector3d y_axis = q * Vector3d::UnitY();
  const Vector3d along_y = force(backend, dt, q, dv * y_axis);
  const double expected = rho * M_PI * a * a * dv / dt;
  EXPECT_NEAR(along_y.dot(y_axis), -expected, tol * expected);
  EXPECT_NEAR(along_y.dot(q * Vector3d::UnitX()), 0, 1e-12 * expected);
  // The trial is not the accepted state: the same acceleration from rest again.
  EXPECT_EQ(force(backend, dt, q, dv * y_axis), along_y);
  backend.accept();
  EXPECT_LE(force(backend, dt, q, dv * y_axis).norm(), 1e-12 * expected);  // steady now
}

// With cfl, the largest stable step is cfl r / |v - u|, r the smallest semi-axis.
TEST(Analytic, TheStepLimitOfCfl) {
  auto backend = ellipse({{"cfl", 0.5}, {"added_mass", false}});
  EXPECT_EQ(backend.max_dt(), HUGE_VAL);  // at rest
  force(backend, 0.01, Quaterniond::Identity(), Vector3d(0.4, 0.3, 0));
  backend.accept();
  EXPECT_NEAR(backend.max_dt(), 0.5 * b / 0.5, 1e-3 * b);
}

}  // namespace
