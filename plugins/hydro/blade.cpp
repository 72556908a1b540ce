// The blade-element model (fins and plates): per panel of the body's mesh (triangles in 3D,
// segments in 2D), rigid or deforming, with the panel's velocity V relative to the fluid, its
// normal n, area A and the angle of attack alpha, sin(alpha) = |V.n| / |V|:
//   translational  drag -1/2 rho A C_D(alpha) |V| V and lift 1/2 rho A C_L(alpha) |V|^2 l, l the unit
//                  vector normal to V in the plane of V and n, against the panel's normal motion;
//                  Dickinson, Lehmann & Sane, Science 284 (1999), fits (alpha in degrees):
//                  C_L = 0.225 + 1.58 sin(2.13 alpha - 7.2), C_D = 1.92 - 1.55 cos(2.04 alpha - 9.82);
//   added mass     the panel's normal impulse p = mu A (V.n) n, f = -dp/dt as (p(t + dt) - p(t)) / dt,
//                  with mu the added mass per area of the circular disk of the fin's area S,
//                  (8/3) rho (S/pi)^(3/2) / S (Lamb sec. 108; 2D: the plate of chord S, rho pi S / 4).
//   rotational     (optional, rotational_lift) the circulation of a blade turning about its
//                  spanwise axis s = n x V / |n x V| at the rate q = Omega.s: the normal force
//                  -C_rot rho |V| q c A n per panel, C_rot = pi (3/4 - x0), c the chord and x0 the
//                  pitch axis as a fraction of it (Sane & Dickinson, J. Exp. Biol. 205 (2002), F_rot,
//                  per unit area); Omega from the panel normal's turn over the step, n(t) x n(t + dt) / dt.
//                  Positive q raises the normal velocity V.n, and the force opposes it, as lift does.
// A closed thin mesh (a wedge fin) has both faces: each counts half, which gives the mid-surface
// (the forces are even in n).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hydro.hpp"

namespace fish::hydro {

namespace {

struct Panel {
  Vec3 center, normal;  // body frame (rest shape)
  double area = 0;
};

// Centre, unit normal and area (2D: length per metre of depth) of element e (count vertices: 3
// or 2) from vertex positions.
Panel panel(const int* e, int count, const double* x) {
  auto p = [&](int i) { return Vec3(x[3 * e[i]], x[3 * e[i] + 1], x[3 * e[i] + 2]); };
  Panel out;
  if (count == 3) {
    const Vec3 a = p(0), b = p(1), c = p(2), n = (b - a).cross(c - a);
    out.center = (a + b + c) / 3, out.area = 0.5 * n.norm();
    out.normal = out.area > 0 ? Vec3(n / n.norm()) : Vec3::Zero();
  } else {
    const Vec3 a = p(0), b = p(1), d = b - a;
    out.center = 0.5 * (a + b), out.area = d.norm();
    out.normal = out.area > 0 ? Vec3(d.y() / out.area, -d.x() / out.area, 0) : Vec3::Zero();  // outward of a CCW outline
  }
  return out;
}

constexpr double degree = M_PI / 180;

// Dickinson's C_L and C_D read from tables by linear interpolation, without the angle itself: by
// y = sin(alpha) = |V.n| / |V| below 45 degrees and by y = cos(alpha) = |n - (V.n) V / |V|^2| above,
// alpha = asin(y) or acos(y), each smooth on y in [0, 1/sqrt(2)] (saves an asin, a sine and a
// cosine per panel). 1800 intervals a table: interpolation error below 5e-7 of the coefficients
// (h^2/8 max|C''(y)|, h = 3.9e-4, |C''(y)| <= 21).
struct Dickinson {
  static constexpr int n = 1800;
  static constexpr double y_max = 0.70710678118654757;  // 1/sqrt(2), where the tables meet
  double lift[2][n + 1], drag[2][n + 1];                // [0]: by sin(alpha), [1]: by cos(alpha)
  Dickinson() {
    for (int i = 0; i <= n; ++i) {
      const double y = y_max * i / n;
      for (int t = 0; t < 2; ++t) {
        const double alpha = (t == 0 ? std::asin(y) : std::acos(y)) / degree;
        lift[t][i] = 0.225 + 1.58 * std::sin((2.13 * alpha - 7.2) * degree);
        drag[t][i] = 1.92 - 1.55 * std::cos((2.04 * alpha - 9.82) * degree);
      }
    }
  }
  // sine, cosine: sin(alpha) and cos(alpha) for alpha in [0, pi/2].
  void operator()(double sine, double cosine, double& cl, double& cd) const {
    const int t = sine <= cosine ? 0 : 1;
    const double x = std::min((t == 0 ? sine : cosine) / y_max, 1.0) * n;
    const int i = std::min(static_cast<int>(x), n - 1);
    const double f = x - i;
    cl = lift[t][i] + f * (lift[t][i + 1] - lift[t][i]), cd = drag[t][i] + f * (drag[t][i + 1] - drag[t][i]);
  }
};
const Dickinson dickinson;

class Blade final : public ElementImpulses {
 public:
  Blade(const BodyGeometry& g, double rho, const Coefficients& c) : rho_(rho), c_(c), deforming_(g.deforming) {
    if (g.elements.empty()) throw std::invalid_argument("body " + g.name + ": the blade model needs the body's mesh");
    per_ = static_cast<int>(g.elements.front().size());
    for (const auto& e : g.elements) elements_.insert(elements_.end(), e.begin(), e.end());
    std::vector<double> x;
    for (const Vec3& v : g.vertices) x.insert(x.end(), {v.x(), v.y(), v.z()});
    Vec3 sum = Vec3::Zero();
    double total = 0;
    for (std::size_t e = 0; e < elements_.size(); e += per_) {
      rest_.push_back(panel(&elements_[e], per_, x.data()));
      sum += rest_.back().area * rest_.back().normal, total += rest_.back().area;
    }
    weight_ = sum.norm() < 0.1 * total ? 0.5 : 1.0;  // closed: both faces of a thin body
    const double S = weight_ * total;
    mu_ = g.dimension == 2 ? rho * M_PI * S / 4 : 8.0 / 3.0 * rho * std::pow(S / M_PI, 1.5) / S;
    resize(rest_.size());
    rotational_ = c_.rotational_chord > 0;
    if (rotational_) normal_.assign(rest_.size(), Vec3::Zero()), trial_normal_ = normal_;
  }
  const char* name() const override { return "blade"; }
  void accept() override {
    ElementImpulses::accept();
    normal_ = trial_normal_;
  }
  // The impulses, then (with rotational lift) the normals of the accepted step.
  std::vector<double> state() const override {
    std::vector<double> s = ElementImpulses::state();
    for (const Vec3& n : normal_) s.insert(s.end(), {n.x(), n.y(), n.z()});
    return s;
  }
  void set_state(const std::vector<double>& s) override {
    const std::size_t k = 3 * impulse_.size();
    if (s.size() != k + 3 * normal_.size()) throw std::invalid_argument("blade state: wrong length");
    ElementImpulses::set_state(std::vector<double>(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(k)));
    for (std::size_t i = 0; i < normal_.size(); ++i) normal_[i] = Vec3(s[k + 3 * i], s[k + 3 * i + 1], s[k + 3 * i + 2]);
    trial_normal_ = normal_;
  }

  // The panels in blocks of a fixed size, each block's load summed in panel order and the blocks'
  // in block order: the same bits on any number of threads (and, for a body of one block, the
  // same as a plain loop). A block is about 0.1 ms of work (some 50 ns a panel), so a fin's few
  // blocks are worth threads.
  Load solve(const Motion& m, double dt, std::vector<PointForce>* points) override {
    constexpr std::size_t block = 2048;
    const std::size_t n = rest_.size(), blocks = (n + block - 1) / block, first = points ? points->size() : 0;
    if (points) points->resize(first + n);
    partial_.assign(blocks, Load{});
#pragma omp parallel for schedule(static) if (blocks > 1)
    for (std::size_t b = 0; b < blocks; ++b)
      for (std::size_t i = b * block; i < std::min(n, (b + 1) * block); ++i)
        panel_load(i, m, dt, partial_[b], points ? &(*points)[first + i] : nullptr);
    Load load = blocks ? partial_[0] : Load{};
    for (std::size_t b = 1; b < blocks; ++b) load += partial_[b];
    return load;
  }

  Mat6 added_mass() const override {
    Mat6 out = Mat6::Zero();
    if (!c_.added_mass) return out;
    for (const Panel& p : rest_) out += shifted(mu_ * weight_ * p.area * p.normal * p.normal.transpose(), p.center);
    return out;
  }

 private:
  // Panel i's load at the trial motion m, added to load (its trial impulse and normal kept).
  void panel_load(std::size_t i, const Motion& m, double dt, Load& load, PointForce* point) {
    Panel p;
    Vec3 V;
    const int* e = &elements_[i * per_];
    if (deforming_ && m.vertices) {
      p = panel(e, per_, m.vertices);
      V = Vec3::Zero();
      for (int k = 0; k < per_; ++k) V += Vec3(m.vertex_velocities + 3 * e[k]);
      V = V / per_ - m.current;
      p.center -= m.origin;  // relative to the body origin, earth axes
    } else {
      p.center = m.R * rest_[i].center, p.normal = m.R * rest_[i].normal, p.area = rest_[i].area;
      V = m.at(p.center);
    }
    const double A = weight_ * p.area, vn = V.dot(p.normal), speed = V.norm();
    trial_[i] = mu_ * A * vn * p.normal;
    Vec3 f = Vec3::Zero();
    if (c_.added_mass && dt > 0) f -= (trial_[i] - impulse_[i]) / dt;
    if (speed > 0) {
      // l: the normal's part across V, of length cos(alpha) (n is a unit vector).
      const Vec3 l = p.normal - (vn / (speed * speed)) * V;
      const double ln = l.norm();
      double cl, cd;
      dickinson(std::min(1.0, std::abs(vn) / speed), ln, cl, cd);
      cl *= c_.blade_scale, cd *= c_.blade_scale;
      f -= 0.5 * rho_ * A * cd * speed * V;
      if (ln > 1e-9) f -= (vn > 0 ? 1.0 : -1.0) * 0.5 * rho_ * A * cl * speed * speed * l / ln;
    }
    if (rotational_) {
      trial_normal_[i] = p.normal;
      const Vec3 span = p.normal.cross(V);
      if (dt > 0 && span.norm() > 1e-12 * (speed + 1)) {
        const double q = (normal_[i].cross(p.normal) / dt).dot(span / span.norm());
        f -= M_PI * (0.75 - c_.pitch_axis) * rho_ * speed * q * c_.rotational_chord * A * p.normal;
      }
    }
    load.add(f, p.center);
    load.power -= f.dot(V);
    if (deforming_ && m.vertices) load.deformation_power -= f.dot(V - m.at(p.center));
    if (point) *point = {m.origin + p.center, f};
  }

  std::vector<Load> partial_;  // solve's per-block sums
  double rho_;
  Coefficients c_;
  bool rotational_ = false;
  std::vector<Vec3> normal_, trial_normal_;  // rotational lift: the panels' normals, accepted and trial
  std::vector<int> elements_;  // per_ vertex indices per panel
  int per_ = 3;
  bool deforming_;
  std::vector<Panel> rest_;
  double weight_ = 1, mu_ = 0;
};

}  // namespace

std::unique_ptr<Model> make_blade(const BodyGeometry& g, double rho, const Coefficients& c) {
  return std::make_unique<Blade>(g, rho, c);
}

}  // namespace fish::hydro
