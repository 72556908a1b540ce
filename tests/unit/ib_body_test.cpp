// The ib backend's immersed bodies (plugins/ib/body.*): closedness, the rasterised volume
// fraction's integral against the exact area and volume, the distances against a brute-force
// search at any thread count, sheets' and thin solids' least thickness, and the immersion's velocity.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "body.hpp"

using namespace fish::ib;

namespace {

Shape circle(double r, int n) {
  std::vector<Vec> v;
  std::vector<std::array<std::int64_t, 3>> e;
  for (int i = 0; i < n; ++i) {
    v.push_back({r * std::cos(2 * M_PI * i / n), r * std::sin(2 * M_PI * i / n), 0});
    e.push_back({i, (i + 1) % n, 0});
  }
  return Shape::of(2, v, e);
}

// A UV sphere, triangles counter-clockwise seen from outside.
Shape sphere(double r, int rings, int segments) {
  std::vector<Vec> v{{0, 0, r}};
  std::vector<std::array<std::int64_t, 3>> t;
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double th = M_PI * i / rings, ph = 2 * M_PI * j / segments;
      v.push_back({r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph), r * std::cos(th)});
    }
  v.push_back({0, 0, -r});
  const auto at = [&](int i, int j) { return static_cast<std::int64_t>(1 + (i - 1) * segments + (j % segments)); };
  const std::int64_t south = static_cast<std::int64_t>(v.size() - 1);
  for (int j = 0; j < segments; ++j) t.push_back({0, at(1, j), at(1, j + 1)});
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      t.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      t.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  for (int j = 0; j < segments; ++j) t.push_back({at(rings - 1, j), south, at(rings - 1, j + 1)});
  return Shape::of(3, v, t);
}

template <int D>
double integral(const Bodies<D>& b, const Grid<D>& g, int component) {
  double sum = 0;
  for_each_cell(g, [&](const Cell<D>&, std::size_t k) { sum += b.fractions()[component][k]; });
  return sum * std::pow(g.h, D);
}

// The distance from p to triangle abc, found another way than the rasteriser's Voronoi regions:
// the foot of the perpendicular on the plane if it lies inside, else the nearest of the edges.
double triangle_distance(const Vec& p, const Vec& a, const Vec& b, const Vec& c) {
  const auto sub = [](const Vec& x, const Vec& y) { return Vec{x[0] - y[0], x[1] - y[1], x[2] - y[2]}; };
  const auto dot = [](const Vec& x, const Vec& y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
  const auto cross = [](const Vec& x, const Vec& y) { return Vec{x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]}; };
  const Vec n = cross(sub(b, a), sub(c, a));
  const double along = dot(sub(p, a), n) / dot(n, n);
  const Vec foot{p[0] - along * n[0], p[1] - along * n[1], p[2] - along * n[2]};
  const bool inside = dot(cross(sub(b, a), sub(foot, a)), n) >= 0 && dot(cross(sub(c, b), sub(foot, b)), n) >= 0 &&
                      dot(cross(sub(a, c), sub(foot, c)), n) >= 0;
  if (inside) return std::abs(along) * std::sqrt(dot(n, n));
  const auto segment = [&](const Vec& x, const Vec& y) {
    const Vec xy = sub(y, x);
    const double t = std::clamp(dot(sub(p, x), xy) / dot(xy, xy), 0.0, 1.0);
    const Vec r = sub(p, Vec{x[0] + t * xy[0], x[1] + t * xy[1], x[2] + t * xy[2]});
    return std::sqrt(dot(r, r));
  };
  return std::min({segment(a, b), segment(b, c), segment(c, a)});
}

}  // namespace

TEST(IbBody, ClosedSurfacesAreRecognised) {
  EXPECT_TRUE(circle(1, 12).closed);
  EXPECT_TRUE(sphere(1, 6, 8).closed);
  const Shape segment = Shape::of(2, {{0, 0, 0}, {1, 0, 0}}, {{0, 1, 0}});
  EXPECT_FALSE(segment.closed);
  EXPECT_THROW(Shape::of(2, {{0, 0, 0}}, {{0, 1, 0}}), std::invalid_argument);
}

// The smoothed fraction integrates to the enclosed area to O(h^2) (the kernel is odd about the
// surface); tolerance 0.5 % at R = 10 h, the polygon's own area deficit (256 sides) is 0.01 %.
TEST(IbBody, ACircleOccupiesItsArea) {
  const Grid<2> g({64, 64}, 1.0 / 64);
  Bodies<2> b(g, {circle(0.15, 256)}, 0);
  Placement p;
  p.position = {0.5, 0.5, 0};
  b.place(0, {p});
  const double exact = M_PI * 0.15 * 0.15;
  for (int d = 0; d < 2; ++d) EXPECT_NEAR(integral(b, g, d), exact, 5e-3 * exact);
  // Turned and moved by a grid offset (the following frame): the same area.
  p.position = {0.8, 0.5, 0};
  p.rotation = {std::cos(0.3), -std::sin(0.3), 0, std::sin(0.3), std::cos(0.3), 0, 0, 0, 1};
  b.place(0.3, {p});
  EXPECT_NEAR(integral(b, g, 0), exact, 5e-3 * exact);
}

// smoothing (the kernel's half width in cells): the fraction goes from 1 to 0 within eps = s h
// of the surface, so the faces with a fraction strictly between hold |r - R| < s h (+ 0.05 h for
// the curvature, a face's phi being the mean of its two centres'), their number scales with s
// (to 15 %: the circle's faces are not evenly spaced in phi), and the area stays the circle's
// (the kernel is odd about the surface; 0.5 % as above).
TEST(IbBody, TheSmoothingWidthIsWhereTheFractionChanges) {
  const Grid<2> g({64, 64}, 1.0 / 64);
  const double R = 0.15;
  std::vector<double> counts;
  for (const double s : {0.5, 1.0, 2.0}) {
    Bodies<2> b(g, {circle(R, 256)}, 0, 0, s);
    Placement p;
    p.position = {0.5, 0.5, 0};
    b.place(0, {p});
    double count = 0, worst = 0;
    for (int d = 0; d < 2; ++d)
      for_each_cell(g, [&](const Cell<2>& c, std::size_t k) {
        const double chi = b.fractions()[d][k];
        if (!(chi > 0 && chi < 1)) return;
        ++count;
        const double x = (c[0] + (d == 0 ? 0.0 : 0.5)) * g.h - 0.5, y = (c[1] + (d == 1 ? 0.0 : 0.5)) * g.h - 0.5;
        worst = std::max(worst, std::abs(std::hypot(x, y) - R));
      });
    EXPECT_LT(worst, (s + 0.05) * g.h) << "smoothing " << s;
    EXPECT_GT(worst, (s - 0.5) * g.h) << "smoothing " << s;  // and the band is as wide as asked
    for (int d = 0; d < 2; ++d) EXPECT_NEAR(integral(b, g, d), M_PI * R * R, 5e-3 * M_PI * R * R) << "smoothing " << s;
    counts.push_back(count);
  }
  EXPECT_NEAR(counts[0] / counts[1], 0.5, 0.075);
  EXPECT_NEAR(counts[2] / counts[1], 2.0, 0.3);
  EXPECT_THROW(Bodies<2>(g, {circle(R, 256)}, 0, 0, 0.0), std::invalid_argument);
}

// moved(): false only when every body kept its pose and the grid its offset (the weighted
// projection then keeps its multigrid coefficients), and the fractions are then the same bits.
TEST(IbBody, ABodyThatKeepsItsPoseHasNotMoved) {
  const Grid<2> g({64, 64}, 1.0 / 64);
  Bodies<2> b(g, {circle(0.15, 256), circle(0.1, 128)}, 0);
  Placement p, q;
  p.position = {0.3, 0.5, 0};
  q.position = {0.7, 0.5, 0};
  b.place(0, {p, q});
  EXPECT_TRUE(b.moved());  // the first placement
  const auto before = b.fractions();
  b.place(0, {p, q});
  EXPECT_FALSE(b.moved());
  EXPECT_EQ(b.fractions()[0], before[0]);
  EXPECT_EQ(b.fractions()[1], before[1]);
  q.position[1] += 1e-3;  // one body moves
  b.place(0, {p, q});
  EXPECT_TRUE(b.moved());
  b.place(0.01, {p, q});  // the grid moves
  EXPECT_TRUE(b.moved());
  b.place(0.01, {p, q});
  EXPECT_FALSE(b.moved());
}

TEST(IbBody, ASphereOccupiesItsVolume) {
  const Grid<3> g({32, 32, 32}, 1.0 / 32);
  Bodies<3> b(g, {sphere(0.3, 24, 48)}, 0);
  Placement p;
  p.position = {0.5, 0.5, 0.5};
  b.place(0, {p});
  // The UV mesh itself holds 0.6 % less than the sphere; 2 % covers both.
  const double exact = 4.0 / 3.0 * M_PI * 0.027;
  EXPECT_NEAR(integral(b, g, 0), exact, 0.02 * exact);
  EXPECT_NEAR(integral(b, g, 2), exact, 0.02 * exact);
}

// The rasteriser finds each cell's nearest element in a bounding-box tree and splits the box
// among threads, and the inside test's elements too (2,208 triangles here, over the 1,024 from
// which it does): its body mask must be the smoothed fraction of the true nearest distance (here
// by brute force over every triangle, the sign from the sphere) in every cell of the band where
// that distance matters, to rounding (1e-12), and bit for bit the same on 1 and 2 threads.
TEST(IbBody, TheDistancesAreTheNearestOnAnyThreadCount) {
  const Grid<3> g({32, 32, 32}, 1.0 / 32);
  const Shape s = sphere(0.3, 24, 48);
  Placement p;
  p.position = {0.51, 0.49, 0.5};
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  Bodies<3> one(g, {s}, 0);
  one.place(0, {p});
  omp_set_num_threads(2);
  Bodies<3> two(g, {s}, 0);
  two.place(0, {p});
  omp_set_num_threads(threads);
  for (int d = 0; d < 3; ++d) EXPECT_EQ(one.fractions()[d], two.fractions()[d]);
  const Field mask = one.mask();
  int checked = 0;
  for_each_cell(g, [&](const Cell<3>& c, std::size_t k) {
    Vec q;
    for (int d = 0; d < 3; ++d) q[d] = g.origin[d] + (c[d] + 0.5) * g.h - p.position[d];
    const double r = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    if (std::abs(r - 0.3) > 1.5 * g.h || std::abs(r - 0.3) < 0.05 * g.h) return;  // the band, less where the sphere and its chords (0.02 h apart) differ in side
    double nearest = HUGE_VAL;
    for (const auto& t : s.elements) nearest = std::min(nearest, triangle_distance(q, s.vertices[t[0]], s.vertices[t[1]], s.vertices[t[2]]));
    EXPECT_NEAR(mask[k], smoothed_fraction(r < 0.3 ? -nearest : nearest, g.h), 1e-12) << "cell " << c[0] << " " << c[1] << " " << c[2];
    ++checked;
  });
  EXPECT_GT(checked, 2000);
}

// A rigid body's search tree is built once in its body frame and searched with the query points
// taken there: its fractions must be those of the same surface given as placed vertices (a
// deforming body, whose tree is built from them at its first placement and refitted after), bit
// for bit, at a first pose and after it moved and turned (the rest tree reused, the placed one
// refitted).
TEST(IbBody, ARigidBodysTreeInItsFrameFindsWhatThePlacedSurfaceDoes) {
  const Grid<3> g({40, 36, 32}, 1.0 / 32);
  Shape s = sphere(0.3, 24, 48);
  for (Vec& v : s.vertices) v[1] *= 0.6, v[2] *= 0.4;  // an ellipsoid: no symmetry to hide a wrong frame
  Bodies<3> rigid(g, {s}, 0), deforming(g, {s}, 0);
  const auto turned = [](double angle, Vec axis) {  // Rodrigues' rotation matrix, row-major
    const double n = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    for (double& a : axis) a /= n;
    const double c = std::cos(angle), si = std::sin(angle);
    std::array<double, 9> r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r[3 * i + j] = (i == j ? c : 0.0) + (1 - c) * axis[i] * axis[j];
    r[1] -= si * axis[2], r[2] += si * axis[1], r[3] += si * axis[2], r[5] -= si * axis[0], r[6] -= si * axis[1], r[7] += si * axis[0];
    return r;
  };
  for (const auto& [position, angle] : {std::pair{Vec{0.61, 0.55, 0.5}, 0.7}, std::pair{Vec{0.66, 0.52, 0.47}, -1.9}}) {
    Placement p;
    p.position = position;
    p.rotation = turned(angle, {0.3, -0.5, 1.0});
    std::vector<double> vertices, velocities(3 * s.vertices.size(), 0.0);
    for (const Vec& r : s.vertices)
      for (int a = 0; a < 3; ++a) vertices.push_back(p.position[a] + p.rotation[3 * a] * r[0] + p.rotation[3 * a + 1] * r[1] + p.rotation[3 * a + 2] * r[2]);
    Placement q = p;
    q.vertices = vertices.data(), q.vertex_velocities = velocities.data();
    rigid.place(0, {p});
    deforming.place(0, {q});
    int partial = 0;
    for (int d = 0; d < 3; ++d) {
      EXPECT_EQ(rigid.fractions()[d], deforming.fractions()[d]) << "component " << d << " at angle " << angle;
      for (double chi : rigid.fractions()[d]) partial += chi > 0 && chi < 1;
    }
    EXPECT_GT(partial, 2000);  // the band was searched (about 3,000 faces)
    EXPECT_EQ(rigid.mask(), deforming.mask());
  }
}

// An open polyline (a fin as a sheet) is two cells thick however thin it was given.
TEST(IbBody, ASheetIsAtLeastTwoCellsThick) {
  const Grid<2> g({64, 64}, 1.0 / 64);
  Bodies<2> b(g, {Shape::of(2, {{-0.2, 0, 0}, {0.2, 0, 0}}, {{0, 1, 0}})}, 0);
  Placement p;
  p.position = {0.5, 0.5, 0};
  b.place(0, {p});
  // Length x 2 h plus the two half-disc ends.
  const double t = 2 * g.h, exact = 0.4 * t + M_PI * t * t / 4;
  EXPECT_NEAR(integral(b, g, 0), exact, 0.05 * exact);
}

// A closed body thinner than two cells is thickened like a sheet: a 2D slab t = h / 2 thick and
// 0.4 long (a fin meshed as a thin solid; its thickness found along its least spread), its
// distance taken down by d = h - t / 2, occupies the slab grown by d all round, (0.4 + 2 d)(t +
// 2 d) less the rounded corners' (4 - pi) d^2, 2 h thick, with its mid-line solid; without the
// thickening it would occupy its own 0.4 x h / 2 and nowhere be more than 0.62 solid. Tolerance
// 1 %: the kernel is odd about the surface, so the area is the dilated shape's to O(h^2). Turned
// by 0.5 rad, the same thickness. A circle 3 h across (its thickness) is left as it is: no band
// beyond the smoothing.
TEST(IbBody, AClosedBodyThinnerThanTwoCellsIsThickenedLikeASheet) {
  const Grid<2> g({64, 64}, 1.0 / 64);
  const double t = 0.5 * g.h;
  const Shape slab = Shape::of(2, {{-0.2, -t / 2, 0}, {0.2, -t / 2, 0}, {0.2, t / 2, 0}, {-0.2, t / 2, 0}},
                               {{0, 1, 0}, {1, 2, 0}, {2, 3, 0}, {3, 0, 0}});
  ASSERT_TRUE(slab.closed);
  EXPECT_NEAR(slab.thickness, t, 1e-15);
  std::vector<Vec> turned;
  for (const Vec& v : slab.vertices) turned.push_back({std::cos(0.5) * v[0] - std::sin(0.5) * v[1], std::sin(0.5) * v[0] + std::cos(0.5) * v[1], 0});
  EXPECT_NEAR(Shape::of(2, turned, slab.elements).thickness, t, 1e-15);
  Bodies<2> b(g, {slab}, 0);
  Placement p;
  p.position = {0.5, 0.5 + 0.5 * g.h, 0};  // the mid-line on a row of x faces
  b.place(0, {p});
  const double d = g.h - 0.5 * t;
  EXPECT_NEAR(b.band(0), g.h + d, 1e-15);
  const double exact = (0.4 + 2 * d) * (t + 2 * d) - (4 - M_PI) * d * d;
  EXPECT_NEAR(integral(b, g, 0), exact, 0.01 * exact);
  double most = 0;
  for (double chi : b.fractions()[0]) most = std::max(most, chi);
  EXPECT_EQ(most, 1.0);
  // thicken: false immerses it as it is: nowhere solid, and less than half the thickened area
  // (more than its own 0.4 t: no cell centre lies inside a slab thinner than a cell, so the
  // fraction is the kernel's at small positive distances, about 1/2, over the band).
  Bodies<2> kept(g, {slab}, 0, 0, 1, false);
  kept.place(0, {p});
  EXPECT_EQ(kept.band(0), g.h);
  EXPECT_LT(integral(kept, g, 0), 0.5 * integral(b, g, 0));
  most = 0;
  for (double chi : kept.fractions()[0]) most = std::max(most, chi);
  EXPECT_LT(most, 0.75);
  // (A 256-gon's extent is its diameter to cos(pi / 256), 1e-4, in whatever direction.)
  EXPECT_NEAR(circle(1.5 * g.h, 256).thickness, 3 * g.h, 1e-4 * 3 * g.h);
  Bodies<2> thick(g, {circle(1.5 * g.h, 256)}, 0);
  EXPECT_EQ(thick.band(0), g.h);
}

// The immersion sets a rigid body's velocity where it is solid: u_s = v + omega x r.
TEST(IbBody, TheImmersionImposesTheRigidVelocity) {
  const Grid<2> g({48, 48}, 1.0 / 48);
  Bodies<2> b(g, {circle(0.2, 128)}, 0);
  Placement p;
  p.position = {0.5, 0.5, 0};
  p.velocity = {0.3, -0.1, 0};
  p.angular_velocity = {0, 0, 2};
  b.place(0, {p});
  EXPECT_GT(b.max_speed(), 0.3);
  Staggered<2> u(g);
  b.apply(u, 1.0);
  int solid = 0;
  for_each_cell(g, [&](const Cell<2>& c, std::size_t k) {
    if (b.fractions()[0][k] < 1) return;
    ++solid;
    const double y = (c[1] + 0.5) * g.h;
    EXPECT_NEAR(u.u[0][k], 0.3 - 2 * (y - 0.5), 1e-12);
  });
  EXPECT_GT(solid, 200);  // pi (R - h)^2 / h^2 = 231 faces are wholly inside
}

// A deforming body's faces take its vertices' velocity wherever it is immersed (issue 7: moving
// and deforming bodies), up to the band's depth inside a closed one (eps + h / 2 = 1.5 h). A
// closed ellipse 2.9 cells thick (no cell centre deeper than 1.45 h), its frame at rest and
// every vertex moving at (0.2, -0.1): after the immersion from fluid at rest u = chi u_s on every
// face, u_s the vertices' velocity, never the frame's (0). Then the velocity varying along the
// body (a shear, 0.5 x in y), which the faces' nearest surface points interpolate: within the
// shear across a face's distance from its nearest point (0.5 * 2 h). And 3.9 cells thick, the
// x faces on its mid-line (1.95 h deep) take the frame's velocity (man fishkit-ib).
TEST(IbBody, ADeformingBodysFacesTakeItsVerticesVelocity) {
  const Grid<2> g({64, 64}, 1.0 / 64);
  const auto ellipse = [&](double thickness) {
    Shape e = circle(0.2, 256);
    for (Vec& v : e.vertices) v[1] *= 0.5 * thickness / 0.2;
    return Shape::of(2, e.vertices, e.elements);
  };
  const double y0 = 0.5 + 0.5 * g.h;  // the mid-line on a row of cell centres (of x faces)
  const auto immersed = [&](const Shape& shape, const std::function<Vec(const Vec&)>& velocity, Bodies<2>& b) {
    std::vector<double> vertices, velocities;
    for (const Vec& v : shape.vertices) {
      const Vec w = velocity(v);
      vertices.insert(vertices.end(), {0.5 + v[0], y0 + v[1], 0}), velocities.insert(velocities.end(), {w[0], w[1], 0});
    }
    Placement p;
    p.position = {0.5, y0, 0};
    p.vertices = vertices.data(), p.vertex_velocities = velocities.data();
    b.place(0, {p});
    Staggered<2> u(g);
    b.apply(u, 1.0);
    return u;
  };
  const Shape thin = ellipse(2.9 * g.h);
  Bodies<2> b(g, {thin}, 0);
  const Staggered<2> u = immersed(thin, [](const Vec&) { return Vec{0.2, -0.1, 0}; }, b);
  int touched = 0, solid = 0;
  for (int d = 0; d < 2; ++d)
    for_each_cell(g, [&](const Cell<2>&, std::size_t k) {
      const double chi = b.fractions()[d][k];
      if (chi == 0) return;
      ++touched, solid += chi == 1;
      EXPECT_NEAR(u.u[d][k], chi * (d == 0 ? 0.2 : -0.1), 1e-12);
    });
  EXPECT_GT(touched, 200);  // about 2 x 25.6 x (2.9 + 2) faces
  EXPECT_GT(solid, 15);     // the mid-line's x faces more than h deep, where the frame's velocity would show (about 18)
  const Staggered<2> w = immersed(thin, [](const Vec& v) { return Vec{0, 0.5 * v[0], 0}; }, b);
  for_each_cell(g, [&](const Cell<2>& c, std::size_t k) {
    const double chi = b.fractions()[1][k];
    if (chi == 0) return;
    const double x = g.origin[0] + (c[0] + 0.5) * g.h - 0.5;
    EXPECT_NEAR(w.u[1][k], chi * 0.5 * x, 0.5 * 2 * g.h);
    EXPECT_NEAR(w.u[0][k], 0.0, 1e-12);
  });
  const Shape thick = ellipse(3.9 * g.h);
  Bodies<2> t(g, {thick}, 0);
  const Staggered<2> v = immersed(thick, [](const Vec&) { return Vec{0.2, -0.1, 0}; }, t);
  const int row = static_cast<int>(y0 / g.h);
  int framed = 0;
  for (int i = 24; i < 40; ++i) {  // the middle of the body, x within 0.13 of its centre
    const std::size_t k = g.at(Cell<2>{i, row});
    ASSERT_EQ(t.fractions()[0][k], 1.0);
    framed += v.u[0][k] == 0.0;
  }
  EXPECT_EQ(framed, 16);
}
