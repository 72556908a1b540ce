// The shapes of a case's bodies (the `shape` section) as meshes, and their mass properties.
#pragma once

#include <optional>
#include <vector>

#include "fish/case/case.hpp"
#include "fish/geometry/mass.hpp"
#include "fish/geometry/mesh.hpp"

namespace fish::geometry {

struct BodyGeometry {
  Mesh mesh;                        // rest shape, body frame (empty when the body has no shape)
  std::vector<double> ray_angles;   // fins: the ray angle of each vertex
  MassProperties mass;              // as given in the case, or computed from the shape
  bool computed = false;            // mass properties from the shape
  double volume = 0;                // displaced volume for buoyancy (given, or the shape's)
  Point center_of_buoyancy = Point::Zero();
};

// Default points around a section.
int default_resolution(int dimension);

// One body's geometry. Throws cases::InputError at the shape's place in the case file.
BodyGeometry body_geometry(const cases::Case& c, const cases::Body& body);
// Every body's, in case order.
std::vector<BodyGeometry> case_geometry(const cases::Case& c);

}  // namespace fish::geometry
