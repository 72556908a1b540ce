// Distance queries (libs/geometry/src/cgal_distance.cpp): signed distance to a sphere and a cube
// against the analytic values, inside tests at vertices, edges and faces, 2D polygons.
#include "fish/geometry/distance.hpp"

#include <gtest/gtest.h>

#include <random>

#include "fish/geometry/check.hpp"
#include "fish/geometry/shapes.hpp"

namespace fish::geometry {
namespace {

// Points near a cube whose closest feature is a face, an edge or a corner: the pseudo-normal
// sign must be right in every region; distances are exact for a polyhedron (1e-14).
TEST(GeometryDistance, CubeSignedDistanceInEveryRegion) {
  const DistanceField field(read_mesh(std::string(FISHKIT_SOURCE_DIR) + "/tests/data/meshes/cube.stl"));
  EXPECT_TRUE(field.closed());
  struct Case {
    Point p;
    double d;
  } cases[] = {{{0.5, 0.5, 0.5}, -0.5},  {{0.5, 0.5, 1.25}, 0.25},          {{1.2, 1.2, 0.5}, std::sqrt(0.08)},
               {{1.1, 1.1, 1.1}, std::sqrt(0.03)}, {{0.9, 0.5, 0.5}, -0.1}, {{0.0, 0.0, 0.0}, 0.0},
               {{-0.3, 0.5, -0.4}, 0.5}, {{0.5, 0.99, 0.98}, -0.01}};
  for (const auto& c : cases) {
    EXPECT_NEAR(field.signed_distance(c.p), c.d, 1e-14) << c.p.transpose();
  }
  const Closest top = field.closest({0.3, 0.4, 2});
  EXPECT_LE((top.normal - Point(0, 0, 1)).norm(), 1e-15);
  EXPECT_LE((top.point - Point(0.3, 0.4, 1)).norm(), 1e-15);
}

// A sphere of radius 1 as an ellipsoid mesh: the signed distance of random points matches |p| - 1
// to the mesh's chordal error (1 - cos(pi/n) ~ 2e-3 at n = 64) and the sign is always right away
// from the surface.
TEST(GeometryDistance, SphereMatchesAnalytic) {
  const DistanceField field(ellipsoid(2, 2, 2, 64));
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int i = 0; i < 2000; ++i) {
    const Point p(u(rng), u(rng), u(rng));
    const double exact = p.norm() - 1;
    const double d = field.signed_distance(p);
    EXPECT_NEAR(d, exact, 3e-3) << p.transpose();
    if (std::abs(exact) > 3e-3) {
      EXPECT_EQ(d < 0, exact < 0);
    }
  }
}

TEST(GeometryDistance, PolygonSignedDistance) {
  Mesh square;
  square.dimension = 2;
  square.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const DistanceField field(square);
  EXPECT_NEAR(field.signed_distance({0.5, 0.5, 0}), -0.5, 1e-15);
  EXPECT_NEAR(field.signed_distance({1.3, 1.4, 0}), 0.5, 1e-15);
  EXPECT_NEAR(field.signed_distance({0.5, -0.2, 0}), 0.2, 1e-15);
  EXPECT_NEAR(field.signed_distance({0.95, 0.9, 0}), -0.05, 1e-15);
  const DistanceField circle(ellipse(2, 2, 512));
  EXPECT_NEAR(circle.signed_distance({0.3, 0.1, 0}), std::hypot(0.3, 0.1) - 1, 1e-4);
  EXPECT_TRUE(circle.inside({0.7, 0.7, 0}));
  EXPECT_FALSE(circle.inside({0.72, 0.72, 0}));
}

TEST(GeometryDistance, SheetsHaveUnsignedDistance) {
  Fin fin;
  fin.root[0] = 0, fin.root[1] = 1;
  fin.length = [](double) { return 1.0; };
  const DistanceField field(fin_surface(fin, 16));
  EXPECT_FALSE(field.closed());
  EXPECT_NEAR(field.signed_distance({0.5, -0.3, 0.5}), 0.3, 1e-15);
  EXPECT_NEAR(field.signed_distance({0.5, 0.3, 0.5}), 0.3, 1e-15);
}

}  // namespace
}  // namespace fish::geometry
