// A mesh moved rigidly (libs/geometry/src/mesh.cpp): every vertex rotated then translated, the
// triangles and the mesh's kind kept.
#include "fish/geometry/mesh.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "fish/geometry/shapes.hpp"

namespace fish::geometry {
namespace {

TEST(GeometryMesh, TransformedRotatesThenTranslatesEveryVertex) {
  const Mesh m = ellipsoid(0.2, 0.1, 0.05, 12);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Point t(1, 2, -3);
  const Mesh moved = transformed(m, R, t);
  ASSERT_EQ(moved.vertices.size(), m.vertices.size());
  for (std::size_t i = 0; i < m.vertices.size(); ++i) EXPECT_LT((moved.vertices[i] - (R * m.vertices[i] + t)).norm(), 1e-15);
  EXPECT_EQ(moved.triangles, m.triangles);
  EXPECT_EQ(moved.dimension, m.dimension);
  EXPECT_EQ(moved.sheet, m.sheet);
}

}  // namespace
}  // namespace fish::geometry
