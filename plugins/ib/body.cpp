#include "body.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include <omp.h>

#include "nearest.hpp"

namespace fish::ib {

namespace {

Vec sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec add(const Vec& a, const Vec& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec scale(const Vec& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec cross(const Vec& a, const Vec& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }

// The closest point of segment ab to p: its weights on a and b.
std::array<double, 3> closest_on_segment(const Vec& p, const Vec& a, const Vec& b) {
  const Vec ab = sub(b, a);
  const double len2 = dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(dot(sub(p, a), ab) / len2, 0.0, 1.0) : 0.0;
  return {1 - t, t, 0};
}

// The closest point of triangle abc to p: its barycentric weights (Ericson, Real-Time Collision
// Detection, sec. 5.1.5, by Voronoi regions).
std::array<double, 3> closest_on_triangle(const Vec& p, const Vec& a, const Vec& b, const Vec& c) {
  const Vec ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Vec bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  const Vec cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  const double denom = 1 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return {1 - v - w, v, w};
}

}  // namespace

double smoothed_fraction(double phi, double eps) {
  if (phi <= -eps) return 1;
  if (phi >= eps) return 0;
  const double x = -phi / eps;
  return 0.5 * (1 + x + std::sin(M_PI * x) / M_PI);
}

Shape Shape::of(int dimension, std::vector<Vec> vertices, std::vector<std::array<std::int64_t, 3>> elements) {
  Shape s;
  s.dimension = dimension;
  s.vertices = std::move(vertices);
  s.elements = std::move(elements);
  const int per = dimension == 2 ? 2 : 3;
  for (const auto& e : s.elements)
    for (int i = 0; i < per; ++i)
      if (e[i] < 0 || e[i] >= static_cast<std::int64_t>(s.vertices.size())) throw std::invalid_argument("a surface element names a vertex the mesh lacks");
  // Closed: 2D every vertex in two segments, 3D every edge in two triangles.
  std::map<std::pair<std::int64_t, std::int64_t>, int> uses;
  for (const auto& e : s.elements) {
    if (per == 2) {
      ++uses[{e[0], -1}], ++uses[{e[1], -1}];
    } else {
      for (int i = 0; i < 3; ++i) ++uses[{std::min(e[i], e[(i + 1) % 3]), std::max(e[i], e[(i + 1) % 3])}];
    }
  }
  s.closed = !s.elements.empty();
  for (const auto& [key, count] : uses) s.closed = s.closed && count == 2;
  if (s.closed) {
    // The vertices' covariance; its eigenvector of least eigenvalue is the direction of least
    // spread, along which the extent is the thickness.
    const int n = dimension == 2 ? 2 : 3;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Vec& v : s.vertices) mean += Eigen::Vector3d(v[0], v[1], v[2]);
    mean /= static_cast<double>(s.vertices.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const Vec& v : s.vertices) {
      const Eigen::Vector3d r = Eigen::Vector3d(v[0], v[1], v[2]) - mean;
      cov += r * r.transpose();
    }
    const Eigen::MatrixXd c = cov.topLeftCorner(n, n);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(c);
    const Eigen::VectorXd axis = eigen.eigenvectors().col(0);  // eigenvalues ascending
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (const Vec& v : s.vertices) {
      double along = 0;
      for (int i = 0; i < n; ++i) along += axis[i] * v[static_cast<std::size_t>(i)];
      lo = std::min(lo, along), hi = std::max(hi, along);
    }
    s.thickness = hi - lo;
  }
  return s;
}

template <int D>
Bodies<D>::Bodies(const Grid<D>& g, std::vector<Shape> shapes, double thickness, int order, double smoothing, bool thicken)
    : grid_(g), shapes_(std::move(shapes)), thickness_(thickness), thicken_(thicken), boxes_(shapes_.size()), at_(shapes_.size()),
      surfaces_(shapes_.size()), tree_(shapes_.size()), tree_rigid_(shapes_.size(), 0), exchange_(shapes_.size()), occupied_(shapes_.size()), radius_(shapes_.size(), 0.0), order_(order), eps_(smoothing * g.h) {
  if (!(smoothing > 0)) throw std::invalid_argument("smoothing: the half width in cells must be > 0");
  for (int d = 0; d < D; ++d) chi_[d].assign(g.size, 0.0), slot_[d].assign(g.size, -1);
  for (const Shape& s : shapes_)
    if (s.dimension != D) throw std::invalid_argument("a body's surface is " + std::to_string(s.dimension) + "D on a " + std::to_string(D) + "D grid");
}

// What a thin body is thickened by, so that every body is at least two cells thick (issue 7): an
// open surface (a sheet) is given half of thickness or 2 h, whichever is larger, on each side; a
// closed one thinner than 2 h (a fin meshed as a thin solid, a slender tail on a coarse grid: its
// Shape::thickness) has its signed distance taken down by h - t / 2, which puts its mid-surface h
// inside and its 1/2 contour h out each side, as a sheet's. A closed body at least 2 h thick is
// left as it is. Without it a fin thinner than the smoothing band would be immersed as a
// half-solid haze (chi below 3/4 everywhere at t = h / 2), which the flow leaks through.
template <int D>
double Bodies<D>::half_thickness(std::size_t b) const {
  const Shape& s = shapes_[b];
  if (!s.closed) return 0.5 * std::max(thickness_, 2 * grid_.h);
  return thicken_ ? std::max(0.0, grid_.h - 0.5 * s.thickness) : 0.0;
}

template <int D>
void Bodies<D>::rasterise(std::size_t b, double offset, const Placement& p) {
  const Shape& shape = shapes_[b];
  const Grid<D>& g = grid_;
  const double h = g.h, eps = eps_;
  const bool open = !shape.closed;
  const double half = half_thickness(b);
  const std::size_t nv = shape.vertices.size();
  radius_[b] = 0;
  // Vertices and their velocities, in grid coordinates (x - offset).
  std::vector<Vec> x(nv), v(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    Vec e;
    if (p.vertices) {
      e = {p.vertices[3 * i], p.vertices[3 * i + 1], p.vertices[3 * i + 2]};
    } else {
      const Vec& r = shape.vertices[i];
      for (int a = 0; a < 3; ++a) e[a] = p.position[a] + p.rotation[3 * a] * r[0] + p.rotation[3 * a + 1] * r[1] + p.rotation[3 * a + 2] * r[2];
    }
    v[i] = p.vertex_velocities ? Vec{p.vertex_velocities[3 * i], p.vertex_velocities[3 * i + 1], p.vertex_velocities[3 * i + 2]}
                               : add(p.velocity, cross(p.angular_velocity, sub(e, p.position)));
    if (p.vertex_velocities) max_speed_ = std::max(max_speed_, std::sqrt(dot(v[i], v[i])));
    const Vec r = sub(e, p.position);
    radius_[b] = std::max(radius_[b], std::sqrt(dot(r, r)));
    e[0] -= offset;
    x[i] = e;
  }
  surfaces_[b].vertices = x;
  surfaces_[b].velocities = v;
  Box& box = boxes_[b];
  box.phi.clear();
  box.vel.clear();
  if (nv == 0) {
    box.n.fill(0);
    return;
  }
  // Distances are needed where a face's phi (the mean of two centres' phi, which differ by at
  // most h) can be within eps of the surface.
  const double margin = eps + half + h;
  std::array<double, D> lo, hi;
  lo.fill(HUGE_VAL), hi.fill(-HUGE_VAL);
  for (const Vec& q : x)
    for (int d = 0; d < D; ++d) lo[d] = std::min(lo[d], q[d]), hi[d] = std::max(hi[d], q[d]);
  bool empty = false;
  for (int d = 0; d < D; ++d) {
    const int a = std::max(-1, cell_index(std::floor((lo[d] - margin - g.origin[d]) / h - 0.5)) - 1);
    const int z = std::min(g.n[d] - 1, cell_index(std::ceil((hi[d] + margin - g.origin[d]) / h - 0.5)));
    box.lo[d] = a, box.n[d] = std::max(0, z - a + 1);
    empty = empty || box.n[d] == 0;
  }
  if (empty) {
    box.n.fill(0);
    return;
  }
  std::size_t count = 1;
  for (int d = 0; d < D; ++d) count *= static_cast<std::size_t>(box.n[d]);
  std::vector<double> dist(count, HUGE_VAL);
  const bool deforming = p.vertex_velocities != nullptr;  // only then is the surface velocity read
  if (deforming) box.vel.assign(count, Vec{0, 0, 0});
  const auto centre = [&](const Cell<D>& c) {
    Vec q{0, 0, 0};
    for (int d = 0; d < D; ++d) q[d] = g.origin[d] + (c[d] + 0.5) * h;
    return q;
  };
  const int per = D == 2 ? 2 : 3;
  // Unsigned distances: each cell's nearest element (ties to the lower index) of those within
  // the band, found in a bounding-box tree of the elements; +inf beyond the band. A face's phi is
  // the mean of its two centres' phi, which differ by at most h, so only a centre with |phi| <
  // eps + h / 2 can give a face |phi| < eps, a fraction other than exactly 0 or 1, and both
  // centres of a face with chi > 0 outside a body have phi below it: the band is that (in
  // distance, plus the half thickness a thin surface is given) and 1e-6 h, more than any rounding of
  // the distances, so a face the band leaves out has |phi| > eps by a margin and the same
  // fraction as with its distances, and a deforming body's faces read its surface velocity at
  // both centres (deeper inside a closed one they take the frame's, place). Two cells wider for
  // the first-moment normals (order 1), read at the centres beside a face's.
  const bool rigid = p.vertices == nullptr;
  const double band = order_ == 1 ? margin + h : eps + half + 0.5 * h + 1e-6 * h;
  // The tree: a rigid body's over its rest elements in the body frame (built once), the query
  // points taken there; a deforming body's over this placement's elements (built at its first
  // placement, refitted at each later one: its elements stay the same, only their boxes move).
  // It only prunes: every distance compared is the exact one to the placed element (so the answer
  // is the same either way, the slack covering the frames' rounding).
  std::vector<ElementTree::Point> elo, ehi;
  const auto element_boxes = [&](const std::vector<Vec>& at) {
    elo.resize(shape.elements.size()), ehi.resize(shape.elements.size());
    for (std::size_t t = 0; t < shape.elements.size(); ++t) {
      elo[t].fill(HUGE_VAL), ehi[t].fill(-HUGE_VAL);
      for (int i = 0; i < per; ++i)
        for (int d = 0; d < 3; ++d) elo[t][d] = std::min(elo[t][d], at[shape.elements[t][i]][d]), ehi[t][d] = std::max(ehi[t][d], at[shape.elements[t][i]][d]);
    }
  };
  if (!tree_[b] || tree_rigid_[b] != rigid) {  // (a body given vertices once and not another time: rebuilt in the other frame)
    element_boxes(rigid ? shape.vertices : x);
    tree_[b].emplace(std::move(elo), std::move(ehi));
    tree_rigid_[b] = rigid;
  } else if (!rigid) {
    element_boxes(x);
    tree_[b]->refit(std::move(elo), std::move(ehi));
  }
  const ElementTree& tree = *tree_[b];
  // A point in grid coordinates in the tree's frame: the body frame's R^T (x_earth - position).
  const auto in_tree = [&](const Vec& q) {
    if (!rigid) return q;
    const Vec r = sub(Vec{q[0] + offset, q[1], q[2]}, p.position);
    Vec out;
    for (int a = 0; a < 3; ++a) out[a] = p.rotation[a] * r[0] + p.rotation[3 + a] * r[1] + p.rotation[6 + a] * r[2];
    return out;
  };
  const auto closest = [&](const Vec& q, std::size_t t) {
    const auto& e = shape.elements[t];
    return per == 2 ? closest_on_segment(q, x[e[0]], x[e[1]]) : closest_on_triangle(q, x[e[0]], x[e[1]], x[e[2]]);
  };
  const auto distance = [&](const Vec& q, std::int32_t t) {
    const auto w = closest(q, static_cast<std::size_t>(t));
    const auto& e = shape.elements[static_cast<std::size_t>(t)];
    Vec cp{0, 0, 0};
    for (int i = 0; i < per; ++i) cp = add(cp, scale(x[e[i]], w[i]));
    const Vec r = sub(q, cp);
    return std::sqrt(dot(r, r));
  };
  // Blocks of 4^D cells: one query from a block's centre, bounded by the band plus the block's
  // half-diagonal, finds nothing when every cell of the block lies beyond the band (the distance
  // changes by at most the distance moved), so the block is skipped: the inside of a body and
  // the corners of its box cost one query per block.
  constexpr int B = 4;
  Cell<D> blocks;
  for (int d = 0; d < D; ++d) blocks[d] = (box.n[d] + B - 1) / B;
  // The threads share rows of blocks along x (a small body's box has too few planes to share),
  // even for a small box: a fin meshed finer than the grid costs tens of element distances a cell.
  int rows = 1;
  for (int d = 1; d < D; ++d) rows *= blocks[d];
  parallel_region(rows > 1 && count >= 256, [&] {
#pragma omp for schedule(dynamic) nowait
    for (int m = 0; m < rows; ++m) {
      Cell<D> first{}, last;
      last[0] = blocks[0] - 1;
      for (int d = 1, r = m; d < D; r /= blocks[d], ++d) first[d] = last[d] = r % blocks[d];
      for_each_in_box<D>(first, last, [&](const Cell<D>& block) {
        Cell<D> a, z;
        Vec mid{0, 0, 0};
        double reach = 0;
        for (int d = 0; d < D; ++d) {
          a[d] = box.lo[d] + block[d] * B, z[d] = std::min(a[d] + B - 1, box.lo[d] + box.n[d] - 1);
          mid[d] = g.origin[d] + (0.5 * (a[d] + z[d]) + 0.5) * h;
          reach += 0.25 * (z[d] - a[d]) * (z[d] - a[d]) * h * h;
        }
        reach = std::sqrt(reach);
        const auto any = tree.nearest(in_tree(mid), band + reach + 1e-9 * h, 1e-9 * h, [&](std::int32_t t) { return distance(mid, t); });
        if (any.element < 0) return;
        for_each_in_box<D>(a, z, [&](const Cell<D>& c) {
          const Vec q = centre(c);
          const auto found = tree.nearest(in_tree(q), band, 1e-9 * h, [&](std::int32_t t) { return distance(q, t); });
          if (found.element < 0) return;
          const std::size_t t = static_cast<std::size_t>(found.element), k = box.at(c);
          dist[k] = found.distance;
          if (!deforming) return;
          const auto w = closest(q, t);
          Vec cv{0, 0, 0};
          for (int i = 0; i < per; ++i) cv = add(cv, scale(v[shape.elements[t][i]], w[i]));
          box.vel[k] = cv;
        });
      });
    }
  });
  // Inside by ray parity along x: the crossings of each line of cell centres (fixed y, z) with
  // the surface, the line nudged off the mesh's vertices by a fraction of a cell. The elements
  // are shared among the threads, each with its own lists; a line's lists are joined and sorted,
  // so the order they were found in does not matter.
  std::vector<char> inside(count, 0);
  if (!open) {
    std::size_t lines = 1;
    for (int d = 1; d < D; ++d) lines *= static_cast<std::size_t>(box.n[d]);
    const std::ptrdiff_t elements = static_cast<std::ptrdiff_t>(shape.elements.size());
    const int threads = elements >= 1024 ? omp_get_max_threads() : 1;
    std::vector<std::vector<std::vector<double>>> found(static_cast<std::size_t>(threads), std::vector<std::vector<double>>(lines));
    const double nudge[2] = {1.2345678e-7 * h, 2.3456789e-7 * h};
    const auto line_coordinate = [&](int d, int m) { return g.origin[d] + (m + 0.5) * h + nudge[d - 1]; };
    // The lines along axis d that an element spanning lo .. hi there can cross: those within
    // 1e-6 h of the span (more than the nudge and any rounding of the crossing test, which fails
    // farther out), so a small element between two lines is passed over at once.
    const auto first_line = [&](int d, double lo) { return cell_index(std::ceil((lo - g.origin[d]) / h - 0.5 - 1e-6)); };
    const auto last_line = [&](int d, double hi) { return cell_index(std::floor((hi - g.origin[d]) / h - 0.5 + 1e-6)); };
    // The crossings of element e with the lines, into one thread's lists.
    const auto cross = [&](const std::array<std::int64_t, 3>& e, std::vector<std::vector<double>>& crossings) {
      if constexpr (D == 2) {
        const Vec &p0 = x[e[0]], &p1 = x[e[1]];
        const int j0 = std::max(box.lo[1], first_line(1, std::min(p0[1], p1[1])));
        const int j1 = std::min(box.lo[1] + box.n[1] - 1, last_line(1, std::max(p0[1], p1[1])));
        for (int j = j0; j <= j1; ++j) {
          const double y = line_coordinate(1, j);
          if ((p0[1] > y) == (p1[1] > y)) continue;
          crossings[static_cast<std::size_t>(j - box.lo[1])].push_back(p0[0] + (y - p0[1]) * (p1[0] - p0[0]) / (p1[1] - p0[1]));
        }
      } else {
        const Vec &p0 = x[e[0]], &p1 = x[e[1]], &p2 = x[e[2]];
        const int lo1 = std::max(box.lo[1], first_line(1, std::min({p0[1], p1[1], p2[1]})));
        const int hi1 = std::min(box.lo[1] + box.n[1] - 1, last_line(1, std::max({p0[1], p1[1], p2[1]})));
        if (lo1 > hi1) return;
        const int lo2 = std::max(box.lo[2], first_line(2, std::min({p0[2], p1[2], p2[2]})));
        const int hi2 = std::min(box.lo[2] + box.n[2] - 1, last_line(2, std::max({p0[2], p1[2], p2[2]})));
        for (int k = lo2; k <= hi2; ++k)
          for (int j = lo1; j <= hi1; ++j) {
            const double y = line_coordinate(1, j), zc = line_coordinate(2, k);
            // Edge functions of (y, z) in the triangle's yz projection.
            const auto edge = [&](const Vec& a, const Vec& b) { return (b[1] - a[1]) * (zc - a[2]) - (b[2] - a[2]) * (y - a[1]); };
            const double w0 = edge(p1, p2), w1 = edge(p2, p0), w2 = edge(p0, p1);
            if (!((w0 >= 0 && w1 >= 0 && w2 >= 0) || (w0 <= 0 && w1 <= 0 && w2 <= 0))) continue;
            const double sum = w0 + w1 + w2;
            if (sum == 0) continue;  // edge-on
            const double xc = (w0 * p0[0] + w1 * p1[0] + w2 * p2[0]) / sum;
            crossings[static_cast<std::size_t>(j - box.lo[1]) + static_cast<std::size_t>(k - box.lo[2]) * static_cast<std::size_t>(box.n[1])].push_back(xc);
          }
      }
    };
    parallel_region(threads > 1, [&] {
      auto& mine = found[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(static)
      for (std::ptrdiff_t t = 0; t < elements; ++t) cross(shape.elements[static_cast<std::size_t>(t)], mine);
    });
    parallel_region(threads > 1 && lines >= 64, [&] {
#pragma omp for schedule(dynamic, 16) nowait
      for (std::size_t l = 0; l < lines; ++l) {
        auto& cr = found[0][l];
        for (std::size_t t = 1; t < found.size(); ++t) cr.insert(cr.end(), found[t][l].begin(), found[t][l].end());
        if (cr.empty()) continue;
        std::sort(cr.begin(), cr.end());
        std::size_t next = 0;
        bool in = false;
        for (int i = 0; i < box.n[0]; ++i) {
          const double xc = g.origin[0] + (box.lo[0] + i + 0.5) * h;
          while (next < cr.size() && cr[next] < xc) in = !in, ++next;
          if (in) inside[l * static_cast<std::size_t>(box.n[0]) + static_cast<std::size_t>(i)] = 1;
        }
      }
    });
  }
  box.phi.resize(count);
  for (std::size_t k = 0; k < count; ++k)
    box.phi[k] = (open || !inside[k] ? dist[k] : -dist[k]) - half;
}

template <int D>
void Bodies<D>::place(double offset, const std::vector<Placement>& at) {
  if (at.size() != shapes_.size()) throw std::invalid_argument("a placement per body is needed");
  const Grid<D>& g = grid_;
  const double h = g.h, eps = eps_;
  for (int d = 0; d < D; ++d) {
    for (std::size_t k : touched_[d]) chi_[d][k] = 0, slot_[d][k] = -1;
    touched_[d].clear();
    us_[d].clear();
    owner_[d].clear();
    mu1n_[d].clear();
  }
  const std::vector<Placement> previous = at_;
  const double previous_offset = offset_;
  const bool placed = placed_;
  at_ = at;
  offset_ = offset;
  max_speed_ = 0;
  placed_ = true;
  moved_ = false;
  for (std::size_t b = 0; b < shapes_.size(); ++b) {
    // A rigid body whose pose has not changed (a fixed one) keeps its distances.
    const Placement& was = previous[b];
    const bool same = !at[b].vertices && placed && offset == previous_offset && was.position == at[b].position && was.rotation == at[b].rotation;
    if (!same) rasterise(b, offset, at[b]);
    moved_ = moved_ || !same;
    if (!at[b].vertex_velocities) {  // rigid: |v| + |omega| r_max
      const Vec& v = at[b].velocity;
      const Vec& w = at[b].angular_velocity;
      max_speed_ = std::max(max_speed_, std::sqrt(dot(v, v)) + std::sqrt(dot(w, w)) * radius_[b]);
    }
    const Box& box = boxes_[b];
    const Placement& p = at[b];
    for (int d = 0; d < D; ++d) {
      if (box.phi.empty()) break;
      Cell<D> start = box.lo, last;
      start[d] += 1;  // the face's low neighbour must be in the box
      for (int e = 0; e < D; ++e) last[e] = box.lo[e] + box.n[e] - 1;
      for_each_in_box<D>(start, last, [&](const Cell<D>& c) {
        bool in_grid = true;
        for (int e = 0; e < D; ++e) in_grid = in_grid && c[e] >= 0 && c[e] < g.n[e];
        if (in_grid) {
          Cell<D> below = c;
          below[d] -= 1;
          const std::size_t ka = box.at(c), kb = box.at(below);
          const double pa = box.phi[ka], pb = box.phi[kb];
          const double phi = 0.5 * (pa + pb);
          const double chi = std::isfinite(phi) ? smoothed_fraction(phi, eps) : (phi < 0 ? 1.0 : 0.0);
          const std::size_t k = g.at(c);
          if (chi > 0 && chi > chi_[d][k]) {
            Vec xf{0, 0, 0};
            for (int e = 0; e < D; ++e) xf[e] = g.origin[e] + (c[e] + (e == d ? 0.0 : 0.5)) * h;
            xf[0] += offset;
            double us;
            if (at[b].vertex_velocities && std::isfinite(pa) && std::isfinite(pb)) {
              us = 0.5 * (box.vel[ka][d] + box.vel[kb][d]);
            } else {
              us = add(p.velocity, cross(p.angular_velocity, sub(xf, p.position)))[d];
            }
            if (slot_[d][k] < 0) {
              slot_[d][k] = static_cast<std::int32_t>(touched_[d].size());
              touched_[d].push_back(k);
              us_[d].push_back(0);
              owner_[d].push_back(-1);
              mu1n_[d].push_back(Vec{0, 0, 0});
            }
            const std::size_t t = static_cast<std::size_t>(slot_[d][k]);
            chi_[d][k] = chi, us_[d][t] = us, owner_[d][t] = static_cast<std::int32_t>(b);
            if (order_ == 1 && std::isfinite(phi) && std::abs(phi) < eps) {
              // mu_1 = eps kern_1(phi / eps) (WaterLily's kern1), n = grad phi at the face.
              const double x = phi / eps;
              const double mu1 = eps * (0.25 * (1 - x * x) - 0.5 * (x * std::sin(M_PI * x) + (1 + std::cos(M_PI * x)) / M_PI) / M_PI);
              Vec n{0, 0, 0};
              n[d] = (pa - pb) / h;
              for (int e = 0; e < D; ++e) {
                if (e == d) continue;
                Cell<D> up = c, dn = c, up_b = below, dn_b = below;
                up[e] += 1, dn[e] -= 1, up_b[e] += 1, dn_b[e] -= 1;
                const auto inside = [&](const Cell<D>& q) {
                  for (int a = 0; a < D; ++a)
                    if (q[a] < box.lo[a] || q[a] >= box.lo[a] + box.n[a]) return false;
                  return true;
                };
                if (!inside(up) || !inside(dn) || !inside(up_b) || !inside(dn_b)) continue;
                const double g1 = box.phi[box.at(up)] - box.phi[box.at(dn)], g2 = box.phi[box.at(up_b)] - box.phi[box.at(dn_b)];
                if (std::isfinite(g1) && std::isfinite(g2)) n[e] = 0.25 * (g1 + g2) / h;
              }
              const double norm = std::sqrt(dot(n, n));
              mu1n_[d][t] = norm > 0 && std::isfinite(norm) ? scale(n, mu1 / norm) : Vec{0, 0, 0};
            }
          }
        }
      });
    }
  }
  for (auto& x : exchange_) x = Exchange{};
  occupied_ = momenta([&](int d, std::size_t t, std::size_t) { return us_[d][t]; });
}

template <int D>
std::vector<Occupied> Bodies<D>::held(const Staggered<D>& u) const {
  return momenta([&](int d, std::size_t, std::size_t k) { return u.u[d][k]; });
}

template <int D>
template <class V>
std::vector<Occupied> Bodies<D>::momenta(V&& velocity) const {
  const double cell = std::pow(grid_.h, D);
  std::vector<Occupied> out(shapes_.size());
  for (int d = 0; d < D; ++d)
    for (std::size_t t = 0; t < touched_[d].size(); ++t) {
      const std::size_t k = touched_[d][t];
      Occupied& o = out[static_cast<std::size_t>(owner_[d][t])];
      Vec m{0, 0, 0};
      m[d] = chi_[d][k] * velocity(d, t, k) * cell;
      o.momentum[d] += m[d];
      o.moment = add(o.moment, cross(face_position(k, d), m));
    }
  return out;
}

// The earth position of face k of component d.
template <int D>
Vec Bodies<D>::face_position(std::size_t k, int d) const {
  const Grid<D>& g = grid_;
  Vec xf{0, 0, 0};
  for (int a = D - 1; a >= 0; --a) {
    const int ca = static_cast<int>(k / static_cast<std::size_t>(g.stride[a])) - Grid<D>::ghosts;
    k %= static_cast<std::size_t>(g.stride[a]);
    xf[a] = g.origin[a] + (ca + (a == d ? 0.0 : 0.5)) * g.h;
  }
  xf[0] += offset_;
  return xf;
}

template <int D>
void Bodies<D>::apply(Staggered<D>& u, double weight) {
  const Grid<D>& g = grid_;
  const double cell = std::pow(g.h, D);
  std::vector<double> change;
  for (int d = 0; d < D; ++d) {
    Field& f = u.u[d];
    change.assign(touched_[d].size(), 0.0);
    for (std::size_t t = 0; t < touched_[d].size(); ++t) {
      const std::size_t k = touched_[d][t];
      double du = chi_[d][k] * (us_[d][t] - f[k]);
      const Vec& m = mu1n_[d][t];
      if (order_ == 1 && (m[0] != 0 || m[1] != 0 || m[2] != 0)) {
        // + mu_1 n . grad (u - u_s), central differences; u_s beyond the touched faces from the
        // owner's rigid motion.
        const Placement& p = at_[static_cast<std::size_t>(owner_[d][t])];
        const auto relative = [&](std::size_t j) {
          if (slot_[d][j] >= 0) return f[j] - us_[d][static_cast<std::size_t>(slot_[d][j])];
          return f[j] - add(p.velocity, cross(p.angular_velocity, sub(face_position(j, d), p.position)))[d];
        };
        double ddn = 0;
        for (int i = 0; i < D; ++i) {
          const std::size_t s = static_cast<std::size_t>(g.stride[i]);
          ddn += m[i] * (relative(k + s) - relative(k - s)) / (2 * g.h);
        }
        du += ddn;
      }
      change[t] = du;
    }
    for (std::size_t t = 0; t < touched_[d].size(); ++t) {
      const std::size_t k = touched_[d][t];
      const double du = change[t];
      f[k] += du;
      exchange_at(d, t, weight * du * cell);
    }
  }
}

// Face t of component d gave the fluid momentum m (per unit density): its body's exchange, and
// that exchange's work at the face's body velocity (and at its deformation's part of it).
template <int D>
void Bodies<D>::exchange_at(int d, std::size_t t, double m) {
  const std::size_t k = touched_[d][t];
  const std::size_t b = static_cast<std::size_t>(owner_[d][t]);
  const Placement& p = at_[b];
  Exchange& x = exchange_[b];
  Vec e{0, 0, 0};
  e[d] = m;
  const Vec r = sub(face_position(k, d), p.position);
  x.linear[d] += m;
  x.angular = add(x.angular, cross(r, e));
  const double us = us_[d][t];
  x.work += m * us;
  if (p.vertex_velocities) x.deformation_work += m * (us - add(p.velocity, cross(p.angular_velocity, r))[d]);
}

// The weighted projection changes the fluid's momentum by -sum (1 - chi) grad phi h^D: the plain
// projection's -sum grad phi h^D (a telescoping sum, the pressure on the domain's ends only) plus
// sum chi grad phi h^D, which the plain one put into the bodies' own faces for the next immersion
// to take out, and so counted there. Here nothing takes it out again, so it is counted now: the
// momentum the body gave the fluid through the pressure, -(the pressure's impulse on the body).
template <int D>
void Bodies<D>::absorb(const Field& phi, double weight) {
  const Grid<D>& g = grid_;
  const double cell = std::pow(g.h, D);
  for (int d = 0; d < D; ++d)
    for (std::size_t t = 0; t < touched_[d].size(); ++t) {
      const std::size_t k = touched_[d][t];
      exchange_at(d, t, weight * chi_[d][k] * (phi[k] - phi[k - static_cast<std::size_t>(g.stride[d])]) / g.h * cell);
    }
}

template <int D>
Field Bodies<D>::mask() const {
  const Grid<D>& g = grid_;
  Field m(g.size, 0.0);
  for (const Box& box : boxes_) {
    if (box.phi.empty()) continue;
    Cell<D> last;
    for (int e = 0; e < D; ++e) last[e] = box.lo[e] + box.n[e] - 1;
    for_each_in_box<D>(box.lo, last, [&](const Cell<D>& c) {
      bool in_grid = true;
      for (int e = 0; e < D; ++e) in_grid = in_grid && c[e] >= 0 && c[e] < g.n[e];
      if (in_grid) {
        const double phi = box.phi[box.at(c)];
        const double chi = std::isfinite(phi) ? smoothed_fraction(phi, eps_) : (phi < 0 ? 1.0 : 0.0);
        double& slot = m[g.at(c)];
        slot = std::max(slot, chi);
      }
    });
  }
  return m;
}

template class Bodies<2>;
template class Bodies<3>;

}  // namespace fish::ib
