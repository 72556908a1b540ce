// The blade-element model of the hydro backend (plugins/hydro/blade.cpp) on a flat sheet: steady
// translation at an angle of attack gives Dickinson's lift and drag (Dickinson, Lehmann & Sane,
// Science 284 (1999)) on the sheet's area, lift across the velocity against the normal motion;
// accelerating normal to itself it feels the added mass of the disk of its area (Lamb sec. 108,
// (8/3) rho R^3); pitching at a rate q while translating adds the rotational force
// C_rot rho U q c A (Sane & Dickinson 2002, C_rot = pi (3/4 - x0)), raising the normal force
// when the angle of attack grows. Round-off bars (1e-9); the finite-difference pitch rate
// sin(q dt)/dt is within 1e-8 of q here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "appended_vtk.hpp"
#include "file_bytes.hpp"
#include "fish/geometry/shapes.hpp"
#include "hydro_fixture.hpp"
#include "temp_path.hpp"

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

// A flat fan-shaped sheet in the body x-z plane (normal along y).
fish::geometry::Mesh sheet() {
  fish::geometry::Fin fin;
  fin.root[0] = 0, fin.root[1] = 0.02;
  fin.angles[0] = -0.5, fin.angles[1] = 0.5;
  fin.length = [](double) { return 0.05; };
  return fish::geometry::fin_surface(fin, 16);
}

double area(const fish::geometry::Mesh& m) {
  double a = 0;
  for (const auto& t : m.triangles) a += 0.5 * (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
  return a;
}

const double rho = 1000, degree = M_PI / 180;

TEST(HydroBlade, SteadyTranslationGivesDickinsonsLiftAndDrag) {
  const auto mesh = sheet();
  const double A = area(mesh), U = 0.3;
  auto backend = fish::test::hydro(fish::test::hydro_model(3, {{"F", -1, mesh, 1.0}}), {{"bodies", {{"F", {{"model", "blade"}}}}}});
  // Angles across both of the model's tables (by sin(alpha) below 45 degrees, by cos(alpha) above),
  // at their meeting and near the ends (at 0 and 90 degrees the lift's direction is not defined).
  std::vector<double> angles{0.05, 5.0, 20.0, 44.99, 45.0, 45.01, 70.0, 89.9, 89.95};
  for (double a = 0.37; a < 90; a += 1.31) angles.push_back(a);
  double worst = 0;
  for (double alpha_deg : angles) {
    const double a = alpha_deg * degree;
    // The sheet moves along -x, and along +y at the angle of attack: V = U (-cos a, sin a, 0).
    const Vector3d V = U * Vector3d(-std::cos(a), std::sin(a), 0);
    std::vector<fish_wrench> loads;
    backend->solve(0, 0, {fish::test::motion(Quaterniond::Identity(), Vector3d::Zero(), V, Vector3d::Zero())}, loads);
    const double cl = 0.225 + 1.58 * std::sin((2.13 * alpha_deg - 7.2) * degree);
    const double cd = 1.92 - 1.55 * std::cos((2.04 * alpha_deg - 9.82) * degree);
    const Vector3d drag = -0.5 * rho * A * cd * U * V;
    // Lift: across V in the plane of V and the normal y, against the normal motion (V.y > 0).
    const Vector3d across = (Vector3d::UnitY() - Vector3d::UnitY().dot(V) / (U * U) * V).normalized();
    const Vector3d want = drag - 0.5 * rho * A * cl * U * U * across;
    const Vector3d got = fish::test::force(loads[0]);
    EXPECT_LE((got - want).norm(), 1e-6 * want.norm()) << alpha_deg;  // the table's interpolation: 1e-6
    worst = std::max(worst, (got - want).norm() / want.norm());
  }
  std::printf("%zu angles of attack: largest relative error of the force %.3g\n", angles.size(), worst);
}

TEST(HydroBlade, ANormalAccelerationMeetsTheDisksAddedMass) {
  const auto mesh = sheet();
  const double S = area(mesh), a = 2.0, dt = 1e-3;
  auto backend = fish::test::hydro(fish::test::hydro_model(3, {{"F", -1, mesh, 1.0}}),
                                   {{"bodies", {{"F", {{"model", "blade"}, {"blade_scale", 0}}}}}});
  const Quaterniond q(Eigen::AngleAxisd(0.6, Vector3d(1, 1, 0).normalized()));
  const Vector3d n = q * Vector3d::UnitY();
  std::vector<fish_wrench> loads;
  backend->solve(0, 0, {fish::test::motion(q, Vector3d::Zero(), Vector3d::Zero(), Vector3d::Zero())}, loads);
  backend->accept();
  backend->solve(0, dt, {fish::test::motion(q, Vector3d::Zero(), a * dt * n, Vector3d::Zero())}, loads);
  const double disk = 8.0 / 3.0 * rho * std::pow(S / M_PI, 1.5);
  EXPECT_LE((fish::test::force(loads[0]) + disk * a * n).norm(), 1e-9 * disk * a);
}

TEST(HydroBlade, PitchingAddsTheRotationalForce) {
  const auto mesh = sheet();
  const double A = area(mesh), U = 0.3, c = 0.05, x0 = 0.25, rate = 0.8, dt = 1e-4;
  const auto d = fish::test::hydro_model(3, {{"F", -1, mesh, 1.0}});
  const nlohmann::json plain = {{"added_mass", false}, {"bodies", {{"F", {{"model", "blade"}}}}}};
  nlohmann::json rotating = plain;
  rotating["bodies"]["F"]["rotational_lift"] = {{"chord", c}, {"pitch_axis", x0}};
  // Moving along -x, the sheet turns about z (its span) at `rate`: its normal turns from y
  // towards -x, raising its angle of attack from 20 degrees. The twist given has no angular
  // velocity, so every panel moves at exactly -U and the model sees the turn through its normal
  // alone: the force is the formula's, with no spread of panel speeds.
  auto motions = [&](double t) {
    const Quaterniond q(Eigen::AngleAxisd(20 * degree + rate * t, Vector3d::UnitZ()));
    return std::vector<fish_body_motion>{fish::test::motion(q, Vector3d(-U * t, 0, 0), Vector3d(-U, 0, 0), Vector3d::Zero())};
  };
  Vector3d forces[2];
  int k = 0;
  for (const auto& config : {plain, rotating}) {
    auto backend = fish::test::hydro(d, config);
    std::vector<fish_wrench> loads;
    backend->solve(0, 0, motions(0), loads);
    backend->accept();
    backend->solve(0, dt, motions(dt), loads);
    forces[k++] = fish::test::force(loads[0]);
  }
  const Quaterniond q(Eigen::AngleAxisd(20 * degree + rate * dt, Vector3d::UnitZ()));
  const Vector3d n = q * Vector3d::UnitY();
  // The spanwise axis n x V / |n x V| is +z or -z with the sign of the turn: q = rate there.
  const double Crot = M_PI * (0.75 - x0);
  const Vector3d extra = forces[1] - forces[0];
  const double want = Crot * rho * U * rate * c * A;
  std::printf("rotational force %.6g N (normal), expected %.6g N\n", -extra.dot(n), want);
  EXPECT_NEAR(-extra.dot(n), want, 1e-6 * want);
  EXPECT_LE((extra + extra.dot(n) * -n).norm(), 1e-9 * want);  // along the normal only
  // It adds to the normal force of the growing angle of attack (both against the normal motion).
  EXPECT_GT(std::abs(forces[1].dot(n)), std::abs(forces[0].dot(n)));
}

// A sheet of many panels (several of the model's blocks of 2,048, taken on threads): the loads are
// the same bits on one thread as on two, and in steady translation they are Dickinson's on the
// whole area (to the tables' 1e-6), so no block is lost or counted twice.
TEST(HydroBlade, ABodyOfManyPanelsHasTheSameLoadsOnAnyNumberOfThreads) {
  fish::geometry::Fin fin;
  fin.root[0] = 0, fin.root[1] = 0.02;
  fin.angles[0] = -0.5, fin.angles[1] = 0.5;
  fin.length = [](double) { return 0.05; };
  const auto mesh = fish::geometry::fin_surface(fin, 160);
  ASSERT_GT(mesh.triangles.size(), 3u * 2048);
  const double A = area(mesh), U = 0.3, alpha = 20 * degree;
  const Vector3d V = U * Vector3d(-std::cos(alpha), std::sin(alpha), 0);
  const Quaterniond q(Eigen::AngleAxisd(0.3, Vector3d(0, 1, 1).normalized()));
  fish_wrench got[2][2];  // [threads - 1][translating, turning]
  for (int threads : {1, 2}) {
    auto backend = fish::test::hydro(fish::test::hydro_model(3, {{"F", -1, mesh, 1.0}}),
                                     {{"threads", threads}, {"bodies", {{"F", {{"model", "blade"}}}}}});
    std::vector<fish_wrench> loads;
    backend->solve(0, 0, {fish::test::motion(Quaterniond::Identity(), Vector3d::Zero(), V, Vector3d::Zero())}, loads);
    got[threads - 1][0] = loads[0];
    backend->solve(0, 1e-3, {fish::test::motion(q, Vector3d(0.01, 0, 0), V, Vector3d(0.5, -1, 2))}, loads);
    got[threads - 1][1] = loads[0];
  }
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(got[0][k].force[i], got[1][k].force[i]) << k << " " << i;
      EXPECT_EQ(got[0][k].moment[i], got[1][k].moment[i]) << k << " " << i;
    }
  const double a = 20, cl = 0.225 + 1.58 * std::sin((2.13 * a - 7.2) * degree), cd = 1.92 - 1.55 * std::cos((2.04 * a - 9.82) * degree);
  const Vector3d across = (Vector3d::UnitY() - Vector3d::UnitY().dot(V) / (U * U) * V).normalized();
  const Vector3d want = -0.5 * rho * A * cd * U * V - 0.5 * rho * A * cl * U * U * across;
  EXPECT_LE((fish::test::force(got[1][0]) - want).norm(), 1e-6 * want.norm());
}

// With panel_forces, a field frame holds each panel's force at its centre (binary .vtp, exact):
// they sum to the body's force, and their moments about the body's origin to its moment, to
// round-off (1e-12 of the largest panel force, times the panel count; for the moment times 0.1 m,
// above every lever arm here), and the per-body power file beside it holds the backend's power.
TEST(HydroBlade, APanelForceFrameHoldsEachPanelsForceAtItsCentre) {
  const auto mesh = sheet();
  auto backend = fish::test::hydro(fish::test::hydro_model(3, {{"F", -1, mesh, 1.0}}),
                                   {{"panel_forces", true}, {"bodies", {{"F", {{"model", "blade"}}}}}});
  const Quaterniond q(Eigen::AngleAxisd(0.3, Vector3d(0, 1, 1).normalized()));
  const Vector3d origin(0.01, -0.02, 0.03);
  std::vector<fish_wrench> loads;
  backend->solve(0, 1e-3, {fish::test::motion(q, origin, Vector3d(-0.3, 0.1, 0.05), Vector3d(0.5, -1, 2))}, loads);
  backend->accept();
  const auto dir = fish::test::temp_path("hydro_panel_frame");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  backend->write_fields(dir, 0);
  const std::string bytes = fish::test::file_bytes(dir / "hydro_000000.vtp");
  const auto arrays = fish::test::appended_arrays(bytes);
  ASSERT_EQ(arrays.size(), 4u);  // force, points, connectivity, offsets
  EXPECT_NE(arrays[0].tag.find("Name=\"force\""), std::string::npos);
  const auto force = fish::test::values_of<std::array<double, 3>>(arrays[0].bytes);
  const auto at = fish::test::values_of<std::array<double, 3>>(arrays[1].bytes);
  ASSERT_EQ(force.size(), mesh.triangles.size());
  ASSERT_EQ(at.size(), force.size());
  Vector3d F = Vector3d::Zero(), M = Vector3d::Zero();
  double largest = 0;
  for (std::size_t i = 0; i < force.size(); ++i) {
    const Vector3d f(force[i].data()), r = Vector3d(at[i].data()) - origin;
    F += f, M += r.cross(f), largest = std::max(largest, f.norm());
  }
  ASSERT_GT(largest, 0);
  EXPECT_LE((F - fish::test::force(loads[0])).norm(), 1e-12 * largest * force.size());
  EXPECT_LE((M - fish::test::moment(loads[0])).norm(), 1e-12 * largest * 0.1 * force.size());
  const auto power = backend->power();
  ASSERT_EQ(power.size(), 1u);
  const std::string csv = fish::test::file_bytes(dir / "hydro_000000.csv"), head = "body,power,deformation_power\nF,";
  ASSERT_EQ(csv.rfind(head, 0), 0u) << csv;
  char* end = nullptr;
  EXPECT_EQ(std::strtod(csv.c_str() + head.size(), &end), power[0][0]);
  EXPECT_NE(power[0][0], 0);
  EXPECT_EQ(std::strtod(end + 1, nullptr), power[0][1]);
}

}  // namespace
