// Analytic shapes, each in its own body frame (x forward, y lateral/left, z up), as surface
// meshes: 2D closed polylines in the XY plane, 3D closed triangle meshes (or sheets).
// `resolution` is the number of points around a section (and sets the other counts).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "fish/geometry/mesh.hpp"

namespace fish::geometry {

using Profile = std::function<double(double)>;

// An ellipse of axes length (x) by width (y), centred at the origin.
Mesh ellipse(double length, double width, int resolution);
// An ellipsoid of extents length (x), width (y), height (z), centred at the origin; poles on x.
Mesh ellipsoid(double length, double width, double height, int resolution);
// A NACA 4-digit foil ("0012", "2412", ...) of the given chord along x, leading edge forward
// (+x), the body origin `origin` chords behind the leading edge; closed trailing edge. 3D
// (span > 0): extruded along z from -span/2 to span/2 with flat end caps.
Mesh naca_foil(const std::string& code, double chord, double origin, double span, int resolution);
// The section s in [from, to] of a slender body of full width w(s) (2D) and height h(s) (3D,
// elliptical sections), s measured from the head. The origin sits on the midline at s = from and
// the body extends towards -x: x = -(s - from).
Mesh slender_segment(const Profile& width, const Profile& height, double from, double to, int dimension,
                     int resolution);
// A fin in its frame: rays in the x-z plane start on the root line (0, 0, z) for z from root[0] to
// root[1] and point at angles theta from angles[0] to angles[1] from x (direction (cos, 0, sin)),
// each of length length(theta). A wedge of thickness `thickness` at the root thinning to zero at the
// tip and at the first and last rays; thickness 0 gives a sheet. The ray angle of every vertex is in
// ray_angles.
struct Fin {
  double root[2] = {0, 0};
  double angles[2] = {0, 0};
  Profile length;
  double thickness = 0;
};
Mesh fin_surface(const Fin& fin, int resolution, std::vector<double>* ray_angles = nullptr);

// The NACA 4-digit half-thickness (eq. of Jacobs et al. 1933, closed trailing edge) at x/c.
double naca_half_thickness(double t, double x);

}  // namespace fish::geometry
