#include "fish/geometry/check.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "fish/case/diagnostic.hpp"
#include "fish/geometry/mass.hpp"

namespace fish::geometry {

namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using CPoint = K::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<CPoint>;
using Polygon = std::vector<std::size_t>;

std::string where(const Point& p) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

void soup_of(const Mesh& m, std::vector<CPoint>& points, std::vector<Polygon>& polygons) {
  points.clear();
  polygons.clear();
  for (const Point& p : m.vertices) points.emplace_back(p.x(), p.y(), p.z());
  for (const Triangle& t : m.triangles)
    polygons.push_back({static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2])});
}

Mesh mesh_of(const std::vector<CPoint>& points, const std::vector<Polygon>& polygons, bool sheet) {
  Mesh m;
  m.sheet = sheet;
  for (const CPoint& p : points) m.vertices.emplace_back(p.x(), p.y(), p.z());
  for (const Polygon& f : polygons)
    for (std::size_t k = 1; k + 1 < f.size(); ++k)  // fan larger polygons
      m.triangles.push_back({static_cast<int>(f[0]), static_cast<int>(f[k]), static_cast<int>(f[k + 1])});
  return m;
}

Mesh mesh_of(const SurfaceMesh& sm) {
  Mesh m;
  std::map<SurfaceMesh::Vertex_index, int> index;
  for (auto v : sm.vertices()) {
    index[v] = static_cast<int>(m.vertices.size());
    const CPoint& p = sm.point(v);
    m.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto f : sm.faces()) {
    std::vector<int> c;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) c.push_back(index[v]);
    for (std::size_t k = 1; k + 1 < c.size(); ++k) m.triangles.push_back({c[0], c[k], c[k + 1]});
  }
  return m;
}

bool degenerate(const Mesh& m, const Triangle& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const Point& a = m.vertices[t[0]];
  const Point& b = m.vertices[t[1]];
  const Point& c = m.vertices[t[2]];
  const double scale = std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (c - b).squaredNorm()});
  return (b - a).cross(c - a).norm() <= 1e-14 * scale;
}

// CGAL's PLY reader dereferences the last element for a property line that comes before any
// element line (a segmentation fault): such a header is refused before it reads the file.
void check_ply_header(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  char magic[3] = {};
  if (!in.read(magic, 3) || std::string(magic, 3) != "ply") return;  // not PLY (a binary STL may have no line ends)
  std::string line;
  std::getline(in, line);
  bool element = false;
  for (int n = 2; std::getline(in, line) && line.rfind("end_header", 0) != 0; ++n) {
    std::istringstream words(line);
    std::string first;
    words >> first;
    if (first == "element") element = true;
    if (first == "property" && !element)
      throw std::runtime_error(file.string() + ":" + std::to_string(n) + ": a PLY property before any element line");
  }
}

// CGAL's STL reader merges equal corners as it reads, and a NaN corner (unordered) merges with
// another before read_mesh sees the points: a binary STL's corners are checked here. A file is
// binary STL when its size is 84 bytes plus 50 per the triangles its header counts (an ASCII STL's
// text never reads as a float that is not finite, whose top byte would be 0x7f or 0xff).
void check_binary_stl(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  char header[84];
  if (!in.read(header, 84)) return;
  std::uint32_t count = 0;
  std::memcpy(&count, header + 80, 4);
  std::error_code error;
  const auto size = std::filesystem::file_size(file, error);
  if (error || size != 84 + 50 * static_cast<std::uintmax_t>(count)) return;
  char triangle[50];
  for (std::uint32_t t = 0; t < count && in.read(triangle, 50); ++t)
    for (int corner = 0; corner < 3; ++corner) {
      float x[3];
      std::memcpy(x, triangle + 12 + 12 * corner, 12);
      if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
        throw std::runtime_error(file.string() + ": triangle " + std::to_string(t + 1) + ", corner " + std::to_string(corner + 1) +
                                 " has a coordinate that is infinite or NaN");
    }
}

}  // namespace

Mesh read_mesh(const std::filesystem::path& file, double scale) {
  if (!std::filesystem::exists(file)) throw std::runtime_error(file.string() + ": no such file");
  std::vector<CPoint> points;
  std::vector<Polygon> polygons;
  check_ply_header(file);
  check_binary_stl(file);
  bool read = false;
  try {
    read = CGAL::IO::read_polygon_soup(file.string(), points, polygons);
  } catch (const std::bad_alloc&) {  // a count in the file (of vertices, faces, a face's corners) too large
    throw std::runtime_error(file.string() + ": cannot read a surface mesh: a count in it asks for more memory than there is");
  } catch (const std::length_error&) {
    throw std::runtime_error(file.string() + ": cannot read a surface mesh: a count in it is larger than a list can hold");
  }
  if (!read || polygons.empty())
    throw std::runtime_error(file.string() + ": cannot read a surface mesh (STL, OFF, PLY or OBJ)");
  for (std::size_t v = 0; v < points.size(); ++v)
    if (!std::isfinite(points[v].x()) || !std::isfinite(points[v].y()) || !std::isfinite(points[v].z()))
      throw std::runtime_error(file.string() + ": vertex " + std::to_string(v + 1) + " has a coordinate that is infinite or NaN");
  // CGAL's readers take a face's vertex numbers as written (an OBJ face's 0 or negative number
  // reads as a huge one): each must name a vertex of the file.
  for (std::size_t f = 0; f < polygons.size(); ++f) {
    if (polygons[f].size() < 3)
      throw std::runtime_error(file.string() + ": face " + std::to_string(f + 1) + " has " + std::to_string(polygons[f].size()) +
                               " vertices (a face needs at least 3)");
    for (const std::size_t v : polygons[f])
      if (v >= points.size())
        throw std::runtime_error(file.string() + ": face " + std::to_string(f + 1) + " names a vertex the file does not have (" +
                                 std::to_string(points.size()) + " vertices; an OBJ's count from 1, OFF's and PLY's from 0)");
  }
  PMP::merge_duplicate_points_in_polygon_soup(points, polygons);
  for (CPoint& p : points) {
    p = CPoint(scale * p.x(), scale * p.y(), scale * p.z());
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      throw std::runtime_error(file.string() + ": a vertex scaled by " + fish::cases::shown(scale) + " is not finite");
  }
  return mesh_of(points, polygons, false);
}

MeshReport check_mesh(const Mesh& mesh) {
  if (mesh.dimension != 3) throw std::invalid_argument("check_mesh: a 3D triangle mesh is expected");
  MeshReport r;
  r.vertices = mesh.vertices.size();
  r.triangles = mesh.triangles.size();

  // Quality, over the non-degenerate faces.
  r.min_angle_deg = 180;
  r.min_edge = std::numeric_limits<double>::infinity();
  Point first_degenerate;
  for (const Triangle& t : mesh.triangles) {
    if (degenerate(mesh, t)) {
      if (r.degenerate_faces++ == 0) first_degenerate = mesh.vertices[t[0]];
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const Point& a = mesh.vertices[t[k]];
      const Point& b = mesh.vertices[t[(k + 1) % 3]];
      const Point& c = mesh.vertices[t[(k + 2) % 3]];
      const double e = (b - a).norm();
      r.min_edge = std::min(r.min_edge, e), r.max_edge = std::max(r.max_edge, e);
      const double cosine = (b - a).normalized().dot((c - a).normalized());
      r.min_angle_deg = std::min(r.min_angle_deg, std::acos(std::clamp(cosine, -1.0, 1.0)) * 180 / std::numbers::pi);
    }
  }
  if (r.degenerate_faces)
    r.problems.push_back(std::to_string(r.degenerate_faces) + " degenerate faces (repeated corners or zero area), the first at " +
                         where(first_degenerate));

  // Edge use: each undirected edge should have two faces using it in opposite directions.
  std::map<std::pair<int, int>, std::pair<int, int>> edges;  // (min, max) -> (uses a->b, uses b->a)
  for (const Triangle& t : mesh.triangles) {
    if (degenerate(mesh, t)) continue;
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      auto& use = edges[{std::min(a, b), std::max(a, b)}];
      (a < b ? use.first : use.second)++;
    }
  }
  Point first_border, first_nonmanifold, first_flip;
  std::size_t flipped = 0;
  for (const auto& [e, use] : edges) {
    const int n = use.first + use.second;
    if (n == 1 && r.border_edges++ == 0) first_border = mesh.vertices[e.first];
    if (n > 2 && r.non_manifold++ == 0) first_nonmanifold = mesh.vertices[e.first];
    if (n == 2 && (use.first == 2 || use.second == 2) && flipped++ == 0) first_flip = mesh.vertices[e.first];
  }
  r.consistently_oriented = flipped == 0;
  if (r.non_manifold)
    r.problems.push_back(std::to_string(r.non_manifold) + " non-manifold edges (more than two faces), the first at " +
                         where(first_nonmanifold));
  if (!r.consistently_oriented)
    r.problems.push_back("inconsistent orientation: " + std::to_string(flipped) +
                         " edges where neighbouring faces disagree, the first at " + where(first_flip));

  // Holes: loops of border edges.
  std::vector<CPoint> points;
  std::vector<Polygon> polygons;
  Mesh clean = mesh;  // without the degenerate faces, counted above
  std::erase_if(clean.triangles, [&](const Triangle& t) { return degenerate(mesh, t); });
  soup_of(clean, points, polygons);
  SurfaceMesh sm;
  const bool is_mesh = PMP::is_polygon_soup_a_polygon_mesh(polygons);
  if (is_mesh) {
    PMP::polygon_soup_to_polygon_mesh(points, polygons, sm);
    std::vector<SurfaceMesh::Halfedge_index> cycles;
    PMP::extract_boundary_cycles(sm, std::back_inserter(cycles));
    r.holes = cycles.size();
  }
  if (r.border_edges && !mesh.sheet)
    r.problems.push_back("not closed: " + std::to_string(r.border_edges) + " border edges in " + std::to_string(r.holes) +
                         (r.holes == 1 ? " hole" : " holes") + ", the first at " + where(first_border));

  if (is_mesh) {
    std::vector<std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>> pairs;
    PMP::self_intersections(sm, std::back_inserter(pairs));
    r.self_intersections = pairs.size();
    auto centroid = [&](SurfaceMesh::Face_index f) {
      Point c = Point::Zero();
      int n = 0;
      for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
        const CPoint& p = sm.point(v);
        c += Point(p.x(), p.y(), p.z()), ++n;
      }
      return Point(c / n);
    };
    // Where: midway between the two faces' centroids, five pairs at most, not repeating a place.
    for (std::size_t i = 0; i < pairs.size() && r.intersection_sample.size() < 5; ++i) {
      const Point c = 0.5 * (centroid(pairs[i].first) + centroid(pairs[i].second));
      bool seen = false;
      for (const Point& q : r.intersection_sample) seen = seen || (q - c).norm() < 1e-12 * (1 + c.norm());
      if (!seen) r.intersection_sample.push_back(c);
    }
    if (r.self_intersections) {
      std::string places;
      for (const Point& p : r.intersection_sample) places += (places.empty() ? "" : ", ") + where(p);
      r.problems.push_back(std::to_string(r.self_intersections) + " pairs of faces intersect, near " + places);
    }
  }

  if (!mesh.sheet && r.closed() && r.consistently_oriented && r.degenerate_faces == 0) {
    const MassProperties p = solid_properties_unchecked(mesh);
    r.volume = std::abs(p.volume);
    r.area = p.area;
    r.outward = p.volume > 0;
    if (!r.outward) r.problems.push_back("faces point inward (the enclosed volume is negative)");
  } else {
    for (const Triangle& t : mesh.triangles)
      r.area += 0.5 * (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]).norm();
  }
  if (r.min_edge == std::numeric_limits<double>::infinity()) r.min_edge = 0;
  return r;
}

std::string report_text(const MeshReport& r) {
  std::ostringstream s;
  s.precision(6);
  s << "vertices: " << r.vertices << "\ntriangles: " << r.triangles << "\nclosed: " << (r.closed() ? "yes" : "no")
    << "\nborder_edges: " << r.border_edges << "\nholes: " << r.holes << "\nnon_manifold_edges: " << r.non_manifold
    << "\nconsistently_oriented: " << (r.consistently_oriented ? "yes" : "no")
    << "\noutward: " << (r.outward ? "yes" : "no") << "\ndegenerate_faces: " << r.degenerate_faces
    << "\nself_intersections: " << r.self_intersections << "\nvolume: " << r.volume << " m^3\narea: " << r.area
    << " m^2\nmin_angle: " << r.min_angle_deg << " deg\nedge_length: " << r.min_edge << " to " << r.max_edge << " m\n";
  for (const auto& p : r.problems) s << "problem: " << p << '\n';
  return s.str();
}

Mesh repair_mesh(const Mesh& mesh, std::vector<std::string>& actions, std::size_t max_hole_edges) {
  std::vector<CPoint> points;
  std::vector<Polygon> polygons;
  soup_of(mesh, points, polygons);
  const std::size_t v0 = points.size(), f0 = polygons.size();
  PMP::repair_polygon_soup(points, polygons);
  if (points.size() != v0) actions.push_back("merged or removed " + std::to_string(v0 - points.size()) + " duplicate or unused vertices");
  if (polygons.size() != f0) actions.push_back("removed " + std::to_string(f0 - polygons.size()) + " degenerate or duplicate faces");
  const std::size_t v1 = points.size();
  const std::vector<Polygon> before = polygons;
  if (!PMP::orient_polygon_soup(points, polygons))
    actions.push_back("split " + std::to_string(points.size() - v1) + " vertices to make the faces orientable");
  std::size_t turned = 0;
  for (std::size_t i = 0; i < polygons.size() && i < before.size(); ++i) turned += polygons[i] != before[i];
  if (turned) actions.push_back("turned " + std::to_string(turned) + " faces to agree with their neighbours");
  SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, sm);
  std::vector<SurfaceMesh::Halfedge_index> cycles;
  PMP::extract_boundary_cycles(sm, std::back_inserter(cycles));
  std::size_t filled = 0;
  for (auto h : cycles) {
    std::size_t n = 0;
    for (auto e : CGAL::halfedges_around_face(h, sm)) (void)e, ++n;
    if (n > max_hole_edges) continue;
    std::vector<SurfaceMesh::Face_index> added;
    PMP::triangulate_hole(sm, h, std::back_inserter(added));
    ++filled;
  }
  if (filled) actions.push_back("filled " + std::to_string(filled) + (filled == 1 ? " hole" : " holes") + " of at most " + std::to_string(max_hole_edges) + " edges");
  if (!CGAL::is_closed(sm))
    throw std::runtime_error("cannot repair: the mesh still has holes larger than " + std::to_string(max_hole_edges) +
                             " edges");
  // Outward by the sign of the enclosed volume, as the check decides it (CGAL's
  // is_outward_oriented asserts on a closed mesh with no volume, e.g. two faces back to back).
  Mesh out = mesh_of(sm);
  const double volume = solid_properties_unchecked(out).volume;
  if (!(volume != 0)) throw std::runtime_error("cannot repair: the closed mesh encloses no volume (its faces lie flat on each other)");
  if (volume < 0) {
    for (Triangle& t : out.triangles) std::swap(t[1], t[2]);
    actions.push_back("reversed the faces to point outward");
  }
  if (actions.empty()) actions.push_back("nothing to repair");
  return out;
}

}  // namespace fish::geometry
