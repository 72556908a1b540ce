// Analytic shapes (libs/geometry/src/shapes.cpp): closed, outward, the right size.
#include "fish/geometry/shapes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fish/geometry/check.hpp"
#include "fish/geometry/mass.hpp"

namespace fish::geometry {
namespace {

constexpr double pi = std::numbers::pi;

void expect_clean(const Mesh& m) {
  const MeshReport r = check_mesh(m);
  for (const auto& p : r.problems) ADD_FAILURE() << p;
  EXPECT_TRUE(r.closed());
  EXPECT_TRUE(r.outward);
}

TEST(GeometryShapes, EllipsoidIsClosedAndOutward) { expect_clean(ellipsoid(0.11, 0.04, 0.03, 48)); }

TEST(GeometryShapes, NacaFoil) {
  // NACA 0012: maximum thickness 12 % of the chord at 30 %; area of the symmetric section
  // 10 t c^2 times the integral over [0, 1] of the closed-trailing-edge thickness form,
  // 0.2969 (2/3) - 0.1260/2 - 0.3516/3 + 0.2843/4 - 0.1036/5 = 0.0680883, so 0.680883 t c^2;
  // 400 points resolve it to ~1e-5 (the sqrt at the nose converges slowest).
  const Mesh foil = naca_foil("0012", 0.1, 0.5, 0, 400);
  double thickness = 0;
  for (const Point& p : foil.vertices) thickness = std::max(thickness, 2 * std::abs(p.y()));
  EXPECT_NEAR(thickness, 0.012, 2e-5);
  const MassProperties p = solid_properties(foil, 1);
  EXPECT_NEAR(p.volume / (0.12 * 0.01), 0.680883, 5e-5);
  // Leading edge forward: the origin half a chord behind it, so x from -0.05 to 0.05.
  double lo = 1, hi = -1;
  for (const Point& q : foil.vertices) lo = std::min(lo, q.x()), hi = std::max(hi, q.x());
  EXPECT_NEAR(hi, 0.05, 1e-12);
  EXPECT_NEAR(lo, -0.05, 1e-12);
  EXPECT_GT(p.center_of_mass.x(), 0);  // thicker towards the leading edge
  // Extruded (3D) and cambered: closed and outward.
  expect_clean(naca_foil("0012", 0.1, 0.25, 0.3, 64));
  expect_clean(naca_foil("2412", 0.1, 0.25, 0.3, 64));
  EXPECT_THROW(naca_foil("12", 0.1, 0.5, 0, 64), std::invalid_argument);
}

TEST(GeometryShapes, SlenderSegmentsTileTheBody) {
  // The Carling eel (cases.md section 2): 8 segments; their areas add up to the whole body's.
  const double l = 0.08;
  const Profile w = [l](double s) { return 0.0064 - 0.0048 * (3 - 2 * s / l) * s * s / (l * l); };
  const Profile none = [](double) { return 0.0; };
  double sum = 0;
  for (int k = 0; k < 8; ++k) sum += solid_properties(slender_segment(w, none, k * l / 8, (k + 1) * l / 8, 2, 128), 1).volume;
  const double whole = solid_properties(slender_segment(w, none, 0, l, 2, 1024), 1).volume;
  // Exact area: integral of w over [0, l] = l (0.0064 - 0.0048 (1 - 1/2)) = l * 0.004.
  EXPECT_NEAR(whole, l * 0.004, 1e-9);
  EXPECT_NEAR(sum, l * 0.004, 1e-8);
  // 3D: elliptical sections, closed and outward.
  expect_clean(slender_segment(w, w, 0.01, 0.02, 3, 32));
}

TEST(GeometryShapes, FinsWedgeAndFanAreClosed) {
  Fin fin;
  fin.root[0] = -0.0075, fin.root[1] = 0.0075;
  fin.angles[0] = -0.6, fin.angles[1] = -0.1;
  fin.length = [](double) { return 0.018; };
  fin.thickness = 0.001;
  std::vector<double> angles;
  const Mesh wedge = fin_surface(fin, 32, &angles);
  expect_clean(wedge);
  EXPECT_EQ(angles.size(), wedge.vertices.size());
  Fin fan = fin;
  fan.root[0] = fan.root[1] = 0;
  fan.angles[0] = -40 * pi / 180, fan.angles[1] = 40 * pi / 180;
  expect_clean(fin_surface(fan, 32));
  fan.thickness = 0;
  const Mesh sheet = fin_surface(fan, 32);
  EXPECT_TRUE(sheet.sheet);
  EXPECT_TRUE(check_mesh(sheet).ok());
  // A fan of radius R over 80 degrees: area R^2 * (80 pi / 180) / 2, to the polygon's O(1/n^2).
  EXPECT_NEAR(sheet_properties(sheet, 1).area / (0.018 * 0.018 * 80 * pi / 360), 1.0, 2e-3);
}

}  // namespace
}  // namespace fish::geometry
