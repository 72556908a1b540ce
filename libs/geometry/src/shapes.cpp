#include "fish/geometry/shapes.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "fish/geometry/mass.hpp"

namespace fish::geometry {

namespace {

constexpr double pi = std::numbers::pi;

void check_resolution(int n) {
  if (n < 8) throw std::invalid_argument("resolution must be at least 8");
}

// Signed area (2D) or volume (3D) of a closed mesh, for orientation.
double signed_measure(const Mesh& m) {
  double v = 0;
  if (m.dimension == 2) {
    for (std::size_t i = 0; i < m.vertices.size(); ++i) {
      const Point& a = m.vertices[i];
      const Point& b = m.vertices[(i + 1) % m.vertices.size()];
      v += a.x() * b.y() - a.y() * b.x();
    }
  } else {
    for (const Triangle& t : m.triangles) v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]]));
  }
  return v;
}

// Counter-clockwise polylines, outward triangles.
void orient_outward(Mesh& m) {
  if (signed_measure(m) >= 0) return;
  if (m.dimension == 2) std::reverse(m.vertices.begin(), m.vertices.end());
  else
    for (Triangle& t : m.triangles) std::swap(t[1], t[2]);
}

// A closed tube over rings of `around` vertices each, rings[k] starting at index k * around, with
// end caps: a fan to `cap_start` and `cap_end` vertices (indices), or none when < 0.
void tube(Mesh& m, int rings, int around, int first, int cap_start, int cap_end) {
  for (int k = 0; k + 1 < rings; ++k)
    for (int j = 0; j < around; ++j) {
      const int a = first + k * around + j, b = first + k * around + (j + 1) % around;
      const int c = a + around, d = b + around;
      m.triangles.push_back({a, b, d});
      m.triangles.push_back({a, d, c});
    }
  for (int j = 0; j < around; ++j) {
    const int jn = (j + 1) % around;
    if (cap_start >= 0) m.triangles.push_back({cap_start, first + jn, first + j});
    const int last = first + (rings - 1) * around;
    if (cap_end >= 0) m.triangles.push_back({cap_end, last + j, last + jn});
  }
}

}  // namespace

Mesh ellipse(double length, double width, int n) {
  check_resolution(n);
  Mesh m;
  m.dimension = 2;
  for (int i = 0; i < n; ++i) {
    const double phi = 2 * pi * i / n;
    m.vertices.emplace_back(0.5 * length * std::cos(phi), 0.5 * width * std::sin(phi), 0);
  }
  return m;
}

Mesh ellipsoid(double length, double width, double height, int n) {
  check_resolution(n);
  Mesh m;
  const int rings = n / 2 - 1;  // latitude rings between the poles on x
  for (int i = 1; i <= rings; ++i) {
    const double theta = pi * i / (rings + 1);
    for (int j = 0; j < n; ++j) {
      const double phi = 2 * pi * j / n;
      m.vertices.emplace_back(0.5 * length * std::cos(theta), 0.5 * width * std::sin(theta) * std::cos(phi),
                              0.5 * height * std::sin(theta) * std::sin(phi));
    }
  }
  const int front = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0.5 * length, 0, 0);
  m.vertices.emplace_back(-0.5 * length, 0, 0);
  tube(m, rings, n, 0, front, front + 1);
  orient_outward(m);
  return m;
}

double naca_half_thickness(double t, double x) {
  return 5 * t * (0.2969 * std::sqrt(x) - 0.1260 * x - 0.3516 * x * x + 0.2843 * x * x * x - 0.1036 * x * x * x * x);
}

Mesh naca_foil(const std::string& code, double chord, double origin, double span, int n) {
  check_resolution(n);
  if (code.size() != 4 || code.find_first_not_of("0123456789") != std::string::npos)
    throw std::invalid_argument("NACA code must be four digits, e.g. 0012");
  const double mc = (code[0] - '0') / 100.0, p = (code[1] - '0') / 10.0, t = std::stoi(code.substr(2)) / 100.0;
  if (t <= 0) throw std::invalid_argument("NACA thickness (last two digits) must be positive");
  // Stations with cosine spacing, x/c from 0 (leading edge) to 1 (trailing edge).
  const int stations = n / 2;
  std::vector<Point> upper, lower;
  for (int i = 0; i <= stations; ++i) {
    const double x = 0.5 * (1 - std::cos(pi * i / stations));
    double yc = 0, dyc = 0;
    if (mc > 0 && p > 0) {
      if (x < p) yc = mc / (p * p) * (2 * p * x - x * x), dyc = 2 * mc / (p * p) * (p - x);
      else yc = mc / ((1 - p) * (1 - p)) * (1 - 2 * p + 2 * p * x - x * x), dyc = 2 * mc / ((1 - p) * (1 - p)) * (p - x);
    }
    const double yt = naca_half_thickness(t, x), th = std::atan(dyc);
    // Leading edge forward: body x = (origin - x/c) * chord.
    upper.emplace_back((origin - (x - yt * std::sin(th))) * chord, (yc + yt * std::cos(th)) * chord, 0);
    lower.emplace_back((origin - (x + yt * std::sin(th))) * chord, (yc - yt * std::cos(th)) * chord, 0);
  }
  // One loop: upper from the leading edge to the trailing edge, lower back; the leading and
  // trailing points are shared.
  std::vector<Point> loop(upper.begin(), upper.end());
  for (int i = stations - 1; i >= 1; --i) loop.push_back(lower[i]);
  Mesh m;
  if (span <= 0) {
    m.dimension = 2;
    m.vertices = loop;
    orient_outward(m);
    return m;
  }
  const int around = static_cast<int>(loop.size());
  for (double z : {-0.5 * span, 0.5 * span})
    for (const Point& q : loop) m.vertices.emplace_back(q.x(), q.y(), z);
  tube(m, 2, around, 0, -1, -1);
  // End caps: strips between upper[i] and lower[i] (the same chord station), valid for any foil.
  for (int side = 0; side < 2; ++side) {
    const int base = side * around;
    auto up = [&](int i) { return base + i; };
    auto lo = [&](int i) { return i == 0 ? base : (i == stations ? base + stations : base + around - i); };
    for (int i = 0; i < stations; ++i) {
      Triangle a{up(i), up(i + 1), lo(i + 1)}, b{up(i), lo(i + 1), lo(i)};
      if (side == 0) std::swap(a[1], a[2]), std::swap(b[1], b[2]);  // z = -span/2 faces -z
      if (a[1] != a[2] && a[0] != a[1] && a[0] != a[2]) m.triangles.push_back(a);
      if (b[1] != b[2] && b[0] != b[1] && b[0] != b[2]) m.triangles.push_back(b);
    }
  }
  // The caps' winding follows the tube's; orient the whole once.
  orient_outward(m);
  return m;
}

Mesh slender_segment(const Profile& width, const Profile& height, double from, double to, int dimension, int n) {
  check_resolution(n);
  if (!(to > from)) throw std::invalid_argument("a slender segment needs from < to");
  const int stations = std::max(4, n / 4);
  Mesh m;
  m.dimension = dimension;
  auto s_at = [&](int k) { return from + (to - from) * k / stations; };
  if (dimension == 2) {
    // Upper side head to tail, then the lower side tail to head; zero width gives one point.
    for (int k = 0; k <= stations; ++k) {
      const double w = width(s_at(k));
      if (!(w >= 0)) {  // a negative width crosses the sides over: a polygon that cuts itself
        char where[96];
        std::snprintf(where, sizeof where, " (%g at s = %g)", w, s_at(k));
        throw std::invalid_argument(std::string("a slender segment needs a width >= 0 over it") + where);
      }
      m.vertices.emplace_back(-(s_at(k) - from), 0.5 * w, 0);
    }
    for (int k = stations; k >= 0; --k) {
      const double w = width(s_at(k));
      if (w > 0) m.vertices.emplace_back(-(s_at(k) - from), -0.5 * w, 0);
    }
    orient_outward(m);
    return m;
  }
  for (int k = 0; k <= stations; ++k) {
    const double s = s_at(k), w = width(s), h = height(s);
    if (!(w > 0 && h > 0)) throw std::invalid_argument("a 3D slender segment needs positive width and height over it");
    for (int j = 0; j < n; ++j) {
      const double phi = 2 * pi * j / n;
      m.vertices.emplace_back(-(s - from), 0.5 * w * std::cos(phi), 0.5 * h * std::sin(phi));
    }
  }
  const int head = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0, 0, 0);
  m.vertices.emplace_back(-(to - from), 0, 0);
  tube(m, stations + 1, n, 0, head, head + 1);
  orient_outward(m);
  return m;
}

Mesh fin_surface(const Fin& fin, int n, std::vector<double>* ray_angles) {
  check_resolution(n);
  if (!fin.length) throw std::invalid_argument("a fin needs ray lengths");
  const int rays = n / 2, along = std::max(4, n / 4);  // rays + 1 rays, along + 1 points on each
  Mesh m;
  std::vector<double> angles;
  auto point = [&](int i, int k, double side) {
    const double u = static_cast<double>(i) / rays, v = static_cast<double>(k) / along;
    const double theta = fin.angles[0] + u * (fin.angles[1] - fin.angles[0]);
    const double L = fin.length(theta);
    if (!(L > 0)) throw std::invalid_argument("fin ray length must be positive at every ray angle");
    const double z0 = fin.root[0] + u * (fin.root[1] - fin.root[0]);
    const double t = fin.thickness * (1 - v) * (1 - std::abs(2 * u - 1));  // the wedge
    angles.push_back(theta);
    return Point(v * L * std::cos(theta), side * 0.5 * t, z0 + v * L * std::sin(theta));
  };
  // Top (y >= 0) grid; with thickness, a bottom grid sharing the zero-thickness edges.
  // Rays from one point (a fan, root[0] == root[1]) share their first vertex.
  const bool fan = fin.root[0] == fin.root[1];
  std::vector<int> top((rays + 1) * (along + 1)), bottom(top.size());
  for (int i = 0; i <= rays; ++i)
    for (int k = 0; k <= along; ++k) {
      if (fan && k == 0 && i > 0) {
        top[i * (along + 1)] = top[0];
        continue;
      }
      top[i * (along + 1) + k] = static_cast<int>(m.vertices.size());
      m.vertices.push_back(point(i, k, 1));
    }
  const bool solid = fin.thickness > 0;
  m.sheet = !solid;
  for (int i = 0; i <= rays; ++i)
    for (int k = 0; k <= along; ++k) {
      const bool edge = i == 0 || i == rays || k == along || (fan && k == 0);
      if (!solid || edge) {
        bottom[i * (along + 1) + k] = top[i * (along + 1) + k];
      } else {
        bottom[i * (along + 1) + k] = static_cast<int>(m.vertices.size());
        m.vertices.push_back(point(i, k, -1));
      }
    }
  // Quads split on the diagonal a-c, or b-d where a-c would give a triangle whose three corners
  // are all on the shared (zero-thickness) edges: top and bottom would both hold it.
  auto on_edge = [&](int i, int k) { return i == 0 || i == rays || k == along || (fan && k == 0); };
  auto quad = [&](const std::vector<int>& g, bool flip) {
    for (int i = 0; i < rays; ++i)
      for (int k = 0; k < along; ++k) {
        const int a = g[i * (along + 1) + k], b = g[(i + 1) * (along + 1) + k];
        const int c = g[(i + 1) * (along + 1) + k + 1], d = g[i * (along + 1) + k + 1];
        const bool ea = on_edge(i, k), eb = on_edge(i + 1, k), ec = on_edge(i + 1, k + 1), ed = on_edge(i, k + 1);
        const bool other = solid && ((ea && eb && ec) || (ea && ec && ed));
        Triangle t1 = other ? Triangle{a, b, d} : Triangle{a, b, c};
        Triangle t2 = other ? Triangle{b, c, d} : Triangle{a, c, d};
        if (flip) std::swap(t1[1], t1[2]), std::swap(t2[1], t2[2]);
        for (const Triangle& t : {t1, t2})
          if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) m.triangles.push_back(t);  // a fan's apex
      }
  };
  quad(top, false);
  if (solid) {
    quad(bottom, true);
    // The root wall between the top and bottom root edges (k = 0); none for a fan.
    for (int i = 0; i < rays && !fan; ++i) {
      const int a = top[i * (along + 1)], b = top[(i + 1) * (along + 1)];
      const int c = bottom[(i + 1) * (along + 1)], d = bottom[i * (along + 1)];
      if (b != c) m.triangles.push_back({a, c, b});
      if (a != d) m.triangles.push_back({a, d, c});
    }
    orient_outward(m);
  }
  if (ray_angles) {
    // angles was filled in vertex order (top grid, then the bottom's own vertices).
    *ray_angles = angles;
  }
  return m;
}

}  // namespace fish::geometry
