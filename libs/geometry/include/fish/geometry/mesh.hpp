// A body's surface in its body frame (DESIGN.md): triangles in 3D, a closed polyline in the XY
// plane in 2D. Plain arrays, so that backends and writers need nothing else.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fish::geometry {

using Point = Eigen::Vector3d;
using Triangle = std::array<int, 3>;

struct Mesh {
  int dimension = 3;
  std::vector<Point> vertices;
  // 3D: triangles, counter-clockwise seen from outside (outward normals).
  // 2D: empty; the vertices are a closed polyline, counter-clockwise, the last joined to the first.
  std::vector<Triangle> triangles;
  // A zero-thickness sheet (3D) or an open polyline (2D): no inside, no volume.
  bool sheet = false;

  std::size_t size() const { return dimension == 2 ? vertices.size() : triangles.size(); }
};

// Moves and turns a mesh: x -> rotation * x + translation.
Mesh transformed(const Mesh& mesh, const Eigen::Matrix3d& rotation, const Point& translation);

}  // namespace fish::geometry
