// Mass properties of a closed shape from its surface, by the divergence theorem: each triangle
// with the origin spans a signed tetrahedron (3D); each polyline edge a signed triangle (2D).
#pragma once

#include <Eigen/Core>

#include "fish/geometry/mesh.hpp"

namespace fish::geometry {

struct MassProperties {
  double mass = 0;                 // kg (2D: kg per metre of depth)
  double volume = 0;               // m^3 (2D: area, m^2); 0 for sheets
  double area = 0;                 // surface area, m^2 (2D: perimeter, m); one side for sheets
  Point center_of_mass = Point::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the centre of mass, kg m^2 (tensor)
};

// A closed shape of uniform density (kg/m^3). 2D: per metre of depth, the polygon's area,
// centroid and second moments (Izz = polar moment; Ixx, Iyy the planar moments of a slab of
// unit depth, its z extent neglected).
MassProperties solid_properties(const Mesh& mesh, double density);

// A zero-thickness sheet (3D) of uniform areal density (kg/m^2): mass over its area.
MassProperties sheet_properties(const Mesh& mesh, double areal_density);

// The volume (signed: negative for inward faces), centroid, area and second moments of a closed
// mesh at unit density, without the checks (for mesh reports).
MassProperties solid_properties_unchecked(const Mesh& mesh);

// The same shape's properties scaled to a given total mass (inertia scales with it).
MassProperties with_mass(MassProperties p, double mass);

}  // namespace fish::geometry
