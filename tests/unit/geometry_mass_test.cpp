// Mass properties from meshes (libs/geometry/src/mass.cpp) against analytic values: ellipse,
// ellipsoid, box. The bar: relative error <= 1e-3 at the default resolution, converging
// under refinement (second order for inscribed polygons and polyhedra: error ~ 1/n^2).
#include "fish/geometry/mass.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fish/geometry/case_shapes.hpp"
#include "fish/geometry/check.hpp"
#include "fish/geometry/shapes.hpp"

namespace fish::geometry {
namespace {

constexpr double pi = std::numbers::pi;

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

// Ellipse of semi-axes a, b: area pi a b; Ixx = m b^2/4, Iyy = m a^2/4, Izz = m (a^2 + b^2)/4.
std::array<double, 4> ellipse_errors(int n) {
  const double a = 0.5, b = 0.05, rho = 3;
  const MassProperties p = solid_properties(ellipse(2 * a, 2 * b, n), rho);
  const double m = rho * pi * a * b;
  return {rel(p.mass, m), rel(p.inertia(0, 0), m * b * b / 4), rel(p.inertia(1, 1), m * a * a / 4),
          rel(p.inertia(2, 2), m * (a * a + b * b) / 4)};
}

TEST(GeometryMass, EllipseAtDefaultResolutionAndUnderRefinement) {
  const auto e = ellipse_errors(default_resolution(2));
  for (double x : e) EXPECT_LE(x, 1e-3);
  const auto coarse = ellipse_errors(64), fine = ellipse_errors(128);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(coarse[k] / fine[k], 4.0, 0.1) << k;  // second order
  const MassProperties p = solid_properties(ellipse(1, 0.1, 256), 1);
  EXPECT_LE(p.center_of_mass.norm(), 1e-15);
}

// Ellipsoid of semi-axes a, b, c: volume 4/3 pi a b c; Ixx = m (b^2 + c^2)/5, ...
std::array<double, 4> ellipsoid_errors(int n) {
  const double a = 0.055, b = 0.02, c = 0.015, rho = 1000;
  const MassProperties p = solid_properties(ellipsoid(2 * a, 2 * b, 2 * c, n), rho);
  const double m = rho * 4.0 / 3.0 * pi * a * b * c;
  return {rel(p.mass, m), rel(p.inertia(0, 0), m * (b * b + c * c) / 5), rel(p.inertia(1, 1), m * (a * a + c * c) / 5),
          rel(p.inertia(2, 2), m * (a * a + b * b) / 5)};
}

TEST(GeometryMass, EllipsoidAtDefaultResolutionAndUnderRefinement) {
  const auto e = ellipsoid_errors(default_resolution(3));
  for (double x : e) EXPECT_LE(x, 1e-3);
  const auto coarse = ellipsoid_errors(40), fine = ellipsoid_errors(80);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(coarse[k] / fine[k], 4.0, 0.3) << k;
}

// A box is exact: 12 triangles give volume, centroid and inertia to round-off (1e-14).
TEST(GeometryMass, BoxIsExact) {
  const Mesh cube = read_mesh(std::string(FISHKIT_SOURCE_DIR) + "/tests/data/meshes/cube.stl", 2.0);  // 2 x 2 x 2 m
  const MassProperties p = solid_properties(cube, 10);
  EXPECT_NEAR(p.mass, 80, 1e-12);
  EXPECT_LE((p.center_of_mass - Point(1, 1, 1)).norm(), 1e-14);
  const double I = 80 * (4 + 4) / 12.0;  // m (a^2 + b^2) / 12
  EXPECT_LE((p.inertia - I * Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(p.area, 24, 1e-12);
  // Moved and turned, the same tensor turned.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Point(1, 2, 3).normalized()).toRotationMatrix();
  const MassProperties q = solid_properties(transformed(cube, R, Point(5, -1, 2)), 10);
  EXPECT_LE((q.center_of_mass - (R * Point(1, 1, 1) + Point(5, -1, 2))).norm(), 1e-13);
  EXPECT_LE((q.inertia - R * p.inertia * R.transpose()).norm(), 1e-11);
}

TEST(GeometryMass, SheetFromAreaAndScaling) {
  // A flat square sheet 0.1 x 0.1 m of 2 kg/m^2 in the x-z plane: m = 0.02 kg, Iyy = m (a^2 + b^2)/12.
  Fin fin;
  fin.root[0] = 0, fin.root[1] = 0.1;
  fin.length = [](double) { return 0.1; };
  const Mesh sheet = fin_surface(fin, 16);
  ASSERT_TRUE(sheet.sheet);
  const MassProperties p = sheet_properties(sheet, 2.0);
  EXPECT_NEAR(p.mass, 0.02, 1e-15);
  EXPECT_LE((p.center_of_mass - Point(0.05, 0, 0.05)).norm(), 1e-15);
  EXPECT_NEAR(p.inertia(1, 1), 0.02 * 0.02 / 12, 1e-15);
  EXPECT_NEAR(p.inertia(0, 0), 0.02 * 0.01 / 12, 1e-15);
  EXPECT_THROW(solid_properties(sheet, 1000), std::invalid_argument);
  const MassProperties s = with_mass(p, 0.04);
  EXPECT_NEAR(s.inertia(1, 1), 2 * p.inertia(1, 1), 1e-18);
}

}  // namespace
}  // namespace fish::geometry
