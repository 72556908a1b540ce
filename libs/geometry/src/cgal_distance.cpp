#include "fish/geometry/distance.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>
#include <map>
#include <stdexcept>

namespace fish::geometry {

namespace {

using K = CGAL::Simple_cartesian<double>;
using Triangles = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

Point point_of(const K::Point_3& p) { return {p.x(), p.y(), p.z()}; }

// Closest point of segment ab to p, and the parameter s in [0, 1].
Point closest_on_segment(const Point& a, const Point& b, const Point& p, double& s) {
  const Point d = b - a;
  const double len2 = d.squaredNorm();
  s = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return a + s * d;
}

}  // namespace

struct DistanceField::Impl {
  Mesh mesh;
  bool closed = false;
  // 3D
  Triangles triangles;
  Tree tree;
  std::vector<Point> face_normal;
  std::vector<std::array<Point, 3>> edge_normal;     // per face, edge k = (t[k], t[k+1]): the sum of its faces' normals
  std::vector<Point> vertex_normal;                  // angle-weighted (Baerentzen and Aanaes 2005)
  // 2D
  std::vector<Point> segment_normal, corner_normal;

  explicit Impl(const Mesh& m) : mesh(m) {
    if (m.dimension == 2) {
      build_2d();
      return;
    }
    if (m.triangles.empty()) throw std::invalid_argument("distance field of an empty mesh");
    const std::size_t n = m.vertices.size();
    vertex_normal.assign(n, Point::Zero());
    std::map<std::pair<int, int>, int> edge_faces;
    std::map<std::pair<int, int>, Point> edge_sum;
    for (const Triangle& t : m.triangles) {
      const Point& a = m.vertices[t[0]];
      const Point& b = m.vertices[t[1]];
      const Point& c = m.vertices[t[2]];
      triangles.emplace_back(K::Point_3(a.x(), a.y(), a.z()), K::Point_3(b.x(), b.y(), b.z()), K::Point_3(c.x(), c.y(), c.z()));
      Point normal = (b - a).cross(c - a);
      normal = normal.norm() > 0 ? Point(normal.normalized()) : Point::Zero();
      face_normal.push_back(normal);
      for (int k = 0; k < 3; ++k) {
        const int i = t[k], j = t[(k + 1) % 3], l = t[(k + 2) % 3];
        const Point e1 = (m.vertices[j] - m.vertices[i]), e2 = (m.vertices[l] - m.vertices[i]);
        const double angle = std::acos(std::clamp(e1.normalized().dot(e2.normalized()), -1.0, 1.0));
        if (std::isfinite(angle)) vertex_normal[i] += angle * normal;
        const auto key = std::make_pair(std::min(i, j), std::max(i, j));
        edge_sum.try_emplace(key, Point::Zero()).first->second += normal;  // an Eigen vector is not zeroed by default
        edge_faces[key]++;
      }
    }
    for (const Triangle& t : m.triangles) {
      std::array<Point, 3> e;
      for (int k = 0; k < 3; ++k) e[k] = edge_sum[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
      edge_normal.push_back(e);
    }
    closed = !m.sheet;
    for (const auto& [e, count] : edge_faces) closed = closed && count == 2;
    tree.insert(triangles.begin(), triangles.end());
    tree.build();
    tree.accelerate_distance_queries();
  }

  void build_2d() {
    const std::size_t n = mesh.vertices.size();
    if (n < 2) throw std::invalid_argument("distance field of an empty polyline");
    closed = !mesh.sheet;
    for (std::size_t i = 0; i < n; ++i) {
      const Point d = mesh.vertices[(i + 1) % n] - mesh.vertices[i];
      segment_normal.push_back(Point(d.y(), -d.x(), 0).normalized());  // outward for counter-clockwise
    }
    for (std::size_t i = 0; i < n; ++i) corner_normal.push_back(segment_normal[i] + segment_normal[(i + n - 1) % n]);
  }

  Closest query_2d(const Point& p) const {
    const std::size_t n = mesh.vertices.size();
    Closest best;
    best.distance = std::numeric_limits<double>::infinity();
    std::size_t segment = 0;
    double at = 0;
    for (std::size_t i = 0; i < n; ++i) {
      double s;
      const Point q = closest_on_segment(mesh.vertices[i], mesh.vertices[(i + 1) % n], p, s);
      const double d = (p - q).norm();
      if (d < best.distance) best.distance = d, best.point = q, segment = i, at = s;
    }
    best.normal = segment_normal[segment];
    Point pseudo = best.normal;
    if (at <= 1e-12) pseudo = corner_normal[segment];
    else if (at >= 1 - 1e-12) pseudo = corner_normal[(segment + 1) % n];
    best.signed_distance = closed && (p - best.point).dot(pseudo) < 0 ? -best.distance : best.distance;
    return best;
  }

  Closest query(const Point& p) const {
    if (mesh.dimension == 2) return query_2d(p);
    const auto hit = tree.closest_point_and_primitive(K::Point_3(p.x(), p.y(), p.z()));
    const std::size_t f = static_cast<std::size_t>(hit.second - triangles.begin());
    Closest c;
    c.point = point_of(hit.first);
    c.normal = face_normal[f];
    c.distance = (p - c.point).norm();
    c.signed_distance = c.distance;
    if (!closed) return c;
    // Which feature is the closest point on: a vertex, an edge or the face (barycentric coordinates).
    const Triangle& t = mesh.triangles[f];
    const Point& a = mesh.vertices[t[0]];
    const Point& b = mesh.vertices[t[1]];
    const Point& cc = mesh.vertices[t[2]];
    const Point n = (b - a).cross(cc - a);
    const double area2 = n.squaredNorm();
    double w[3] = {1, 0, 0};
    if (area2 > 0) {
      w[0] = (b - c.point).cross(cc - c.point).dot(n) / area2;
      w[1] = (cc - c.point).cross(a - c.point).dot(n) / area2;
      w[2] = 1 - w[0] - w[1];
    }
    const double eps = 1e-9;
    int zeros = 0, nonzero[3], count = 0;
    for (int k = 0; k < 3; ++k) {
      if (w[k] < eps) ++zeros;
      else nonzero[count++] = k;
    }
    Point pseudo = face_normal[f];
    if (zeros == 2) pseudo = vertex_normal[t[nonzero[0]]];
    else if (zeros == 1) {
      // The edge opposite the corner whose coordinate vanished: corners nonzero[0], nonzero[1].
      const int i = nonzero[0], j = nonzero[1];
      pseudo = edge_normal[f][(j == (i + 1) % 3) ? i : j];
    }
    if ((p - c.point).dot(pseudo) < 0) c.signed_distance = -c.distance;
    return c;
  }
};

DistanceField::DistanceField(const Mesh& mesh) : impl_(std::make_unique<Impl>(mesh)) {}
DistanceField::~DistanceField() = default;
DistanceField::DistanceField(DistanceField&&) noexcept = default;
DistanceField& DistanceField::operator=(DistanceField&&) noexcept = default;
Closest DistanceField::closest(const Point& p) const { return impl_->query(p); }
bool DistanceField::closed() const { return impl_->closed; }

}  // namespace fish::geometry
