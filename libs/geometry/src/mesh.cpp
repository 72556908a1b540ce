#include "fish/geometry/mesh.hpp"

namespace fish::geometry {

Mesh transformed(const Mesh& mesh, const Eigen::Matrix3d& rotation, const Point& translation) {
  Mesh out = mesh;
  for (Point& p : out.vertices) p = rotation * p + translation;
  return out;
}

}  // namespace fish::geometry
