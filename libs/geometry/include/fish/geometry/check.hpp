// Reading user meshes (STL ASCII and binary, OFF, PLY, OBJ), checking them and repairing what is
// safe to repair, with CGAL's Polygon Mesh Processing.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "fish/geometry/mesh.hpp"

namespace fish::geometry {

// Reads a triangle soup; polygons with more than three corners are fanned into triangles, exact
// duplicate points (STL stores each triangle's corners apart) merged. Throws std::runtime_error
// naming the file when it cannot be read. The result may be broken: check it.
Mesh read_mesh(const std::filesystem::path& file, double scale = 1.0);

struct MeshReport {
  std::size_t vertices = 0, triangles = 0;
  std::size_t degenerate_faces = 0;        // repeated corners or zero area
  std::size_t non_manifold = 0;            // edges with more than two faces, or pinched vertices
  bool consistently_oriented = true;       // neighbours agree on the orientation
  std::size_t border_edges = 0, holes = 0; // open boundary: edges with one face, and their loops
  std::size_t self_intersections = 0;      // pairs of faces that cross
  std::vector<Point> intersection_sample;  // up to 5 places where faces cross
  bool outward = true;                     // closed meshes: normals point out
  double volume = 0, area = 0;
  double min_angle_deg = 0, min_edge = 0, max_edge = 0;
  std::vector<std::string> problems;       // one line each, with counts and places
  bool closed() const { return border_edges == 0 && non_manifold == 0; }
  bool ok() const { return problems.empty(); }
};

// Checks a 3D mesh. A sheet (mesh.sheet) may be open and has no orientation requirement.
MeshReport check_mesh(const Mesh& mesh);

// The text of a report, one `key: value` line each, then the problems.
std::string report_text(const MeshReport& report);

// Fixes what is safe: merges duplicate points, drops degenerate and duplicate faces, makes the
// orientation consistent and outward, fills holes of at most max_hole_edges edges. Appends one
// line per action to `actions`. Throws std::runtime_error when the result is still not closed.
Mesh repair_mesh(const Mesh& mesh, std::vector<std::string>& actions, std::size_t max_hole_edges = 32);

}  // namespace fish::geometry
