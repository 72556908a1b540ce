#include "fish/geometry/writers.hpp"

#include <cerrno>
#include <fstream>
#include <iomanip>
#include <stdexcept>

#include "fish/case/diagnostic.hpp"

namespace fish::geometry {

namespace {

// Each file is written to a temporary beside it and renamed over it when whole, so that a stopped
// fishmesh (or a full disk) leaves the earlier file, not a torn one: `--repair -o` may name the
// mesh it repairs.
std::filesystem::path temporary(const std::filesystem::path& file) { return file.string() + ".tmp"; }

std::ofstream open(const std::filesystem::path& file) {
  errno = 0;
  std::ofstream out(temporary(file));
  if (!out) throw cases::write_error(file, true);
  out << std::setprecision(9);
  return out;
}

void closed_ok(std::ofstream& out, const std::filesystem::path& file) {
  out.close();
  std::error_code ec;
  if (out) std::filesystem::rename(temporary(file), file, ec);
  if (!out || ec) {
    std::filesystem::remove(temporary(file), ec);
    throw cases::write_error(file);
  }
}

}  // namespace

Mesh extruded(const Mesh& outline, double depth) {
  Mesh m;
  const int n = static_cast<int>(outline.vertices.size());
  for (double z : {-0.5 * depth, 0.5 * depth})
    for (const Point& p : outline.vertices) m.vertices.emplace_back(p.x(), p.y(), z);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.triangles.push_back({i, j, n + j});  // counter-clockwise outline: outward sides
    m.triangles.push_back({i, n + j, n + i});
  }
  // Caps: fans from the first vertex (the shapes' outlines are star-shaped enough for a picture;
  // the STL is for viewing, the mass properties come from the outline itself).
  for (int i = 1; i + 1 < n; ++i) {
    m.triangles.push_back({0, i + 1, i});
    m.triangles.push_back({n, n + i, n + i + 1});
  }
  return m;
}

void write_vtp(const Mesh& mesh, const std::filesystem::path& file) {
  std::ofstream out = open(file);
  const std::size_t np = mesh.vertices.size();
  const bool lines = mesh.dimension == 2;
  const std::size_t cells = lines ? 1 : mesh.triangles.size();
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n"
      << "<Piece NumberOfPoints=\"" << np << "\" NumberOfVerts=\"0\" NumberOfLines=\"" << (lines ? 1 : 0)
      << "\" NumberOfStrips=\"0\" NumberOfPolys=\"" << (lines ? 0 : cells) << "\">\n"
      << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const Point& p : mesh.vertices) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  out << "</DataArray>\n</Points>\n" << (lines ? "<Lines>\n" : "<Polys>\n")
      << "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  if (lines) {
    for (std::size_t i = 0; i < np; ++i) out << i << ' ';
    out << "0\n";
  } else {
    for (const Triangle& t : mesh.triangles) out << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  }
  out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  if (lines) out << np + 1 << '\n';
  else
    for (std::size_t i = 1; i <= cells; ++i) out << 3 * i << '\n';
  out << "</DataArray>\n" << (lines ? "</Lines>\n" : "</Polys>\n") << "</Piece>\n</PolyData>\n</VTKFile>\n";
  closed_ok(out, file);
}

void write_stl(const Mesh& mesh, const std::filesystem::path& file, const std::string& name) {
  const Mesh m = mesh.dimension == 2 ? extruded(mesh, 1.0) : mesh;
  std::ofstream out = open(file);
  out << "solid " << name << '\n';
  for (const Triangle& t : m.triangles) {
    const Point& a = m.vertices[t[0]];
    const Point& b = m.vertices[t[1]];
    const Point& c = m.vertices[t[2]];
    Point n = (b - a).cross(c - a);
    if (n.norm() > 0) n.normalize();
    out << "  facet normal " << n.x() << ' ' << n.y() << ' ' << n.z() << "\n    outer loop\n";
    for (const Point* p : {&a, &b, &c}) out << "      vertex " << p->x() << ' ' << p->y() << ' ' << p->z() << '\n';
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid " << name << '\n';
  closed_ok(out, file);
}

}  // namespace fish::geometry
