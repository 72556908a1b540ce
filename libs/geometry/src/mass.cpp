#include "fish/geometry/mass.hpp"

#include <cmath>
#include <stdexcept>

namespace fish::geometry {

namespace {

using Mat3 = Eigen::Matrix3d;

// Inertia tensor about the origin from the second-moment matrix S = integral of x x^T dm:
// I = trace(S) 1 - S.
Mat3 inertia_from_second_moments(const Mat3& S) { return S.trace() * Mat3::Identity() - S; }

// Shift an inertia tensor about the origin to the centre of mass c (parallel-axis theorem):
// I_G = I_O - m (c.c 1 - c c^T).
Mat3 about_center(const Mat3& inertia_origin, double mass, const Point& c) {
  return inertia_origin - mass * (c.dot(c) * Mat3::Identity() - c * c.transpose());
}

}  // namespace

MassProperties solid_properties(const Mesh& mesh, double density) {
  if (mesh.sheet) throw std::invalid_argument("a sheet has no volume: give it an areal density");
  MassProperties p = solid_properties_unchecked(mesh);
  if (!std::isfinite(p.volume))
    throw std::invalid_argument("its volume is out of a double's range (a size too large?)");
  if (!(p.volume > 0)) throw std::invalid_argument("the shape encloses no positive volume (is it closed and outward oriented?)");
  p.mass = density * p.volume;
  p.inertia *= density;
  return p;
}

MassProperties solid_properties_unchecked(const Mesh& mesh) {
  MassProperties p;
  Mat3 S = Mat3::Zero();  // integral of x x^T dV
  if (mesh.dimension == 2) {
    // Green's theorem on the closed polygon: each edge (a, b) with the origin spans a signed
    // triangle of area a x b / 2; its centroid (a + b)/3 and second moments
    // (a a^T + b b^T + (a b^T + b a^T)/2) * area / 6.
    const std::size_t n = mesh.vertices.size();
    Point first = Point::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      const Point& a = mesh.vertices[i];
      const Point& b = mesh.vertices[(i + 1) % n];
      const double A = 0.5 * (a.x() * b.y() - a.y() * b.x());
      p.volume += A;
      first += A * (a + b) / 3.0;
      S += A / 6.0 * (a * a.transpose() + b * b.transpose() + 0.5 * (a * b.transpose() + b * a.transpose()));
      p.area += (b - a).norm();
    }
    if (p.volume != 0) p.center_of_mass = first / p.volume;
  } else {
    // Each triangle (a, b, c) with the origin spans a signed tetrahedron of volume
    // a . (b x c) / 6, centroid (a + b + c)/4 and second moments
    // V/20 (a a^T + b b^T + c c^T + (a + b + c)(a + b + c)^T) (Tonon 2004; Eberly).
    Point first = Point::Zero();
    for (const Triangle& t : mesh.triangles) {
      const Point& a = mesh.vertices[t[0]];
      const Point& b = mesh.vertices[t[1]];
      const Point& c = mesh.vertices[t[2]];
      const double V = a.dot(b.cross(c)) / 6.0;
      const Point s = a + b + c;
      p.volume += V;
      first += V * s / 4.0;
      S += V / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
      p.area += 0.5 * (b - a).cross(c - a).norm();
    }
    if (p.volume != 0) p.center_of_mass = first / p.volume;
  }
  // At unit density; a planar slab (2D) has no z extent: S_zz = 0, so I_xx = S_yy, I_yy = S_xx and
  // I_zz is the polar moment.
  p.mass = p.volume;
  if (p.volume != 0) p.inertia = about_center(inertia_from_second_moments(S), p.mass, p.center_of_mass);
  return p;
}

MassProperties sheet_properties(const Mesh& mesh, double areal_density) {
  if (mesh.dimension != 3) throw std::invalid_argument("sheet mass properties are for 3D surfaces");
  // Each triangle: area A, centroid (a + b + c)/3, second moments A/12 (a a^T + b b^T + c c^T + s s^T).
  MassProperties p;
  Point first = Point::Zero();
  Mat3 S = Mat3::Zero();
  for (const Triangle& t : mesh.triangles) {
    const Point& a = mesh.vertices[t[0]];
    const Point& b = mesh.vertices[t[1]];
    const Point& c = mesh.vertices[t[2]];
    const double A = 0.5 * (b - a).cross(c - a).norm();
    const Point s = a + b + c;
    p.area += A;
    first += A * s / 3.0;
    S += A / 12.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (!(p.area > 0)) throw std::invalid_argument("the sheet has no area");
  p.center_of_mass = first / p.area;
  p.mass = areal_density * p.area;
  p.inertia = about_center(areal_density * inertia_from_second_moments(S), p.mass, p.center_of_mass);
  return p;
}

MassProperties with_mass(MassProperties p, double mass) {
  if (!(p.mass > 0)) throw std::invalid_argument("cannot scale zero mass");
  p.inertia *= mass / p.mass;
  p.mass = mass;
  return p;
}

}  // namespace fish::geometry
