// preview.png of fishmesh: the assembled swimmer at t = 0 in three orthographic views (top: XY,
// side: XZ, front: YZ; 2D cases: XY only), each body in its own colour and labelled, drawn with
// OpenCV.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "fish/geometry/mesh.hpp"

namespace fish::apps {

struct PlacedMesh {
  std::string name;
  geometry::Mesh mesh;  // in the earth frame
};

void write_preview(const std::vector<PlacedMesh>& bodies, int dimension, const std::filesystem::path& file);

}  // namespace fish::apps
