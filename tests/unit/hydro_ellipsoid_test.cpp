// The ellipsoid model of the hydro backend (plugins/hydro/ellipsoid.cpp): the added mass of an
// ellipse and of prolate and oblate spheroids accelerated in still fluid, against the closed forms
// of potential flow, at the default mesh resolution. The bar is 1 %; the meshes' inertia
// (from which the model takes its ellipsoid) is within about 1e-3 of the exact shapes'.
// References: Lamb, Hydrodynamics, secs. 72, 373 (closed forms of alpha0, beta0 for spheroids);
// Newman, Marine Hydrodynamics, sec. 4.13 (the ellipse; the spheroids' k1, k2, k').
#include <gtest/gtest.h>

#include <cmath>

#include "fish/geometry/case_shapes.hpp"
#include "fish/geometry/shapes.hpp"
#include "fishrun_lib.hpp"
#include "hydro_fixture.hpp"
#include "last_series_row.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
using fish::test::HydroBody;

const nlohmann::json no_drag = {{"drag_coefficient", 0}, {"friction_coefficient", 0}, {"angular_drag_coefficient", 0}};

// The load on a body at rest whose velocity grows as a t and angular velocity as alpha t (earth
// frame) at a fixed orientation q: the model's reactive load over one step, -(P(t + dt) - P(t)) / dt,
// exactly -R M R^T a (and -R I R^T alpha about its centre).
fish_wrench reaction(const fish::backend::ModelDescription& d, const Quaterniond& q, const Vector3d& a, const Vector3d& alpha) {
  auto backend = fish::test::hydro(d, no_drag);
  std::vector<fish_wrench> loads;
  const double dt = 1e-3;
  backend->solve(0, 0, {fish::test::motion(q, Vector3d::Zero(), Vector3d::Zero(), Vector3d::Zero())}, loads);
  backend->accept();
  backend->solve(0, dt, {fish::test::motion(q, Vector3d::Zero(), a * dt, alpha * dt)}, loads);
  return loads[0];
}
Vector3d accelerated(const fish::backend::ModelDescription& d, const Quaterniond& q, const Vector3d& a) {
  return fish::test::force(reaction(d, q, a, Vector3d::Zero()));
}
Vector3d turned(const fish::backend::ModelDescription& d, const Quaterniond& q, const Vector3d& alpha) {
  return fish::test::moment(reaction(d, q, Vector3d::Zero(), alpha));
}

const Quaterniond tilted = Quaterniond(Eigen::AngleAxisd(0.5, Vector3d::UnitZ()) * Eigen::AngleAxisd(0.3, Vector3d::UnitX()));

// The force -R diag(m) R^T a, compared component by component with 1 % of its size.
void expect_added_mass(const Vector3d& got, const Vector3d& m_body, const Quaterniond& q, const Vector3d& a, const char* what) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const Vector3d want = -R * m_body.asDiagonal() * R.transpose() * a;
  std::printf("%s: force (%.6g, %.6g, %.6g), potential flow (%.6g, %.6g, %.6g)\n", what, got.x(), got.y(), got.z(), want.x(),
              want.y(), want.z());
  EXPECT_LE((got - want).norm(), 0.01 * want.norm()) << what;
}

TEST(HydroEllipsoid, AnEllipseHasItsPotentialFlowAddedMass) {
  const double a = 0.1, b = 0.05, rho = 1000;
  const auto d = fish::test::hydro_model(2, {{"E", -1, fish::geometry::ellipse(2 * a, 2 * b, fish::geometry::default_resolution(2))}});
  const Quaterniond q(Eigen::AngleAxisd(0.7, Vector3d::UnitZ()));
  const Vector3d acc(0.3, -0.2, 0);
  expect_added_mass(accelerated(d, q, acc), Vector3d(rho * M_PI * b * b, rho * M_PI * a * a, 0), q, acc, "ellipse");
  const Vector3d m = turned(d, q, Vector3d(0, 0, 2.0));
  const double I = rho * M_PI * std::pow(a * a - b * b, 2) / 8;
  std::printf("ellipse: moment %.6g, potential flow %.6g\n", m.z(), -2.0 * I);
  EXPECT_NEAR(m.z(), -2.0 * I, 0.01 * 2.0 * I);
}

TEST(HydroEllipsoid, AProlateSpheroidHasItsPotentialFlowAddedMass) {
  const double a = 0.1, b = 0.04, rho = 1000;  // a/b = 2.5
  const auto d = fish::test::hydro_model(3, {{"P", -1, fish::geometry::ellipsoid(2 * a, 2 * b, 2 * b, fish::geometry::default_resolution(3))}});
  const double e = std::sqrt(1 - b * b / (a * a)), V = 4.0 / 3.0 * M_PI * a * b * b;
  const double alpha0 = 2 * (1 - e * e) / (e * e * e) * (std::atanh(e) - e);
  const double beta0 = 1 / (e * e) - (1 - e * e) / (e * e * e) * std::atanh(e);
  EXPECT_NEAR(alpha0 + 2 * beta0, 2.0, 1e-12);  // the closed forms are consistent
  const double k1 = alpha0 / (2 - alpha0), k2 = beta0 / (2 - beta0);
  const Vector3d acc(0.3, -0.2, 0.1);
  expect_added_mass(accelerated(d, tilted, acc), rho * V * Vector3d(k1, k2, k2), tilted, acc, "prolate a/b = 2.5");
  // Rotation about a minor axis: k' = e^4 (beta0 - alpha0) / ((2 - e^2)(2 e^2 - (2 - e^2)(beta0 - alpha0))),
  // times the displaced fluid's moment rho V (a^2 + b^2) / 5.
  const double kp = std::pow(e, 4) * (beta0 - alpha0) / ((2 - e * e) * (2 * e * e - (2 - e * e) * (beta0 - alpha0)));
  const double I = kp * rho * V * (a * a + b * b) / 5;
  const Vector3d alpha = tilted.toRotationMatrix() * Vector3d(0, 3.0, 0);
  const Vector3d m = turned(d, tilted, alpha);
  std::printf("prolate: k1 %.4f k2 %.4f k' %.4f; moment %.6g, potential flow %.6g\n", k1, k2, kp, m.norm(), 3.0 * I);
  EXPECT_LE((m + I * alpha).norm(), 0.01 * I * alpha.norm());
}

TEST(HydroEllipsoid, AnOblateSpheroidHasItsPotentialFlowAddedMass) {
  const double c = 0.03, a = 0.1, rho = 1000;  // polar semi-axis c along x, equatorial a along y and z
  const auto d = fish::test::hydro_model(3, {{"O", -1, fish::geometry::ellipsoid(2 * c, 2 * a, 2 * a, fish::geometry::default_resolution(3))}});
  const double e = std::sqrt(1 - c * c / (a * a)), V = 4.0 / 3.0 * M_PI * a * a * c;
  const double polar = 2 / (e * e) * (1 - std::sqrt(1 - e * e) * std::asin(e) / e);
  const double equatorial = std::sqrt(1 - e * e) / (e * e * e) * std::asin(e) - (1 - e * e) / (e * e);
  EXPECT_NEAR(polar + 2 * equatorial, 2.0, 1e-12);
  const Vector3d acc(0.3, -0.2, 0.1);
  const Vector3d m = rho * V * Vector3d(polar / (2 - polar), equatorial / (2 - equatorial), equatorial / (2 - equatorial));
  expect_added_mass(accelerated(d, tilted, acc), m, tilted, acc, "oblate c/a = 0.3");
}

// Terminal speed: a sphere of density 2000 kg/m^3 sinking in water under gravity and buoyancy
// (fishrun, the multibody side, explicit coupling stabilised by the model's added mass) settles
// where the pressure drag balances its weight in water: (rho_b - rho) V g = 1/2 rho C_D pi R^2 U^2,
// U = sqrt(8 (rho_b - rho) g R / (3 rho C_D)), C_D = 0.5 the ellipsoid default. After 3 s (about
// 15 time constants) within 0.5 % (the 192-point mesh's volume and radius are within 1e-3).
TEST(HydroEllipsoid, ASinkingSphereReachesItsTerminalSpeed) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("hydro_terminal_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "case.yaml") << "name: sinking\ndimension: 3\nfluid: {density: 1000}\ntime: {dt: 1e-3, end: 3}\n"
                                      "gravity: {enabled: true}\n"
                                      "bodies:\n  - {name: S, density: 2000, shape: {ellipsoid: {length: 0.05, width: 0.05, height: 0.05}}}\n"
                                      "reference: {body: S}\nbackend: hydro\noutput: {series_every: 3000}\n";
  std::ostringstream out, err;
  ASSERT_EQ(fish::apps::fishrun_main({(dir / "case.yaml").string(), "-q", "-o", (dir / "run").string()}, out, err), 0) << err.str();
  const std::map<std::string, double> last = fish::test::last_series_row(dir / "run" / "series.csv");
  const auto column = [&](const std::string& n) { return last.at(n); };
  const double R = 0.025, U = std::sqrt(8 * 1000.0 * 9.81 * R / (3 * 1000 * 0.5));
  std::printf("terminal speed %.6g m/s, quadratic-drag balance %.6g m/s\n", -column("ref.vz"), U);
  EXPECT_NEAR(-column("ref.vz"), U, 0.005 * U);
  EXPECT_NEAR(column("ref.vx"), 0, 1e-9);
  fs::remove_all(dir);
}

}  // namespace
