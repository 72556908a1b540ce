// The ib backend: the Navier-Stokes core (flow.hpp) with the bodies immersed (body.hpp), behind
// the backend table. One instance holds a 2D or a 3D solver (Instance<D>); a trial step repeated
// (implicit coupling calls solve again) first rewinds the flow to the accepted state (Flow::rewind,
// no copy: accept only leaves the trial in place).
#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <omp.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "body.hpp"
#include "fishkit_plugin_schema.h"
#include "flow.hpp"
#include "plugin_api.hpp"
#include "point_vtp.hpp"
#include "fish/geometry/potential_flow.hpp"
#include "vti.hpp"

using namespace fish::ib;

namespace {

// The memory a grid needs, at least, per sample (a cell with the ghosts counted): the largest
// resident size of a short run on two grids, less the smaller grid's, per added sample (the DFG
// channel 704 x 128 and 1408 x 256 in 2D, the sphere 72 x 56 x 56 and 144 x 112 x 112 in 3D;
// measured 2026-12-23, bytes 2D / 3D): the weighted projection 273 / 278 (its coefficients and
// solid fractions), the plain one with the multigrid 177 / 214, with fft 162 / 197 (no multigrid
// levels; a dense copy of the cells and the last axis's factors). Each floor is under both of
// its figures, so a grid that fits is never refused.
double bytes_per_cell(bool weighted, bool fft) { return weighted ? 250 : fft ? 150 : 170; }

// The memory this process may use: the machine's, or its control group's limit if lower.
double usable_memory() {
  double bytes = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  std::ifstream limit("/sys/fs/cgroup/memory.max");
  if (std::string s; limit >> s && !s.empty() && s.find_first_not_of("0123456789") == std::string::npos) bytes = std::min(bytes, std::stod(s));
  return bytes;
}

// x printed by a printf format, for messages.
std::string number(const char* format, double x) {
  char text[40];
  std::snprintf(text, sizeof text, format, x);
  return text;
}

std::string gib(double bytes) {
  const double g = bytes / 1073741824.0;
  return number(g < 1024 ? "%.1f GiB" : "%.1f TiB", g < 1024 ? g : g / 1024);
}

// A blow-up the backend detects (FISH_UNSTABLE).
struct Unstable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Solver {
  virtual ~Solver() = default;
  virtual void solve(double t, double dt, const fish_body_motion* motion, fish_wrench* loads) = 0;
  virtual void accept() = 0;
  virtual void write_fields(const char* dir, std::int64_t frame) = 0;
  virtual void save(const char* path) const = 0;
  virtual void load(const char* path) = 0;
  virtual void added_mass(int body, double out[36]) const = 0;
  virtual double max_dt() const = 0;
  // Each body's power into the fluid and its deformation's part at the accepted step.
  virtual const std::vector<std::array<double, 2>>& power() const = 0;
  // What the instance warned of since the last call, a line each (valid until the next call).
  const std::string& take_warnings() {
    given_ = std::move(warnings_);
    warnings_.clear();
    return given_;
  }
  // What it chose and runs with (the settings entry): a JSON object's text.
  const std::string& settings() const { return settings_; }

 protected:
  std::string warnings_;  // a line each, not yet taken
  std::string given_;     // the last taken
  std::string settings_ = "{}";
};

// What a deforming surface warrants a warning of on a grid of cells h with the smoothing half
// width eps (empty: nothing). Its faces take the vertices' velocity only within eps + h / 2 of the
// surface (body.cpp): deeper inside a closed body they take the frame's rigid motion. And elements
// much smaller than a cell (mean edge under h / 8) make each cell's nearest-element search look at
// many of them (man fishkit-ib: the flexible pufferfish's fins, 0.085 h, cost 6 times the
// distances of the same fins held flat), for little change in the immersion.
std::string deforming_surface_warnings(const std::string& name, const Shape& s, double h, double eps) {
  std::string out;
  if (s.closed && 0.5 * s.thickness > eps + 0.5 * h)
    out += "body " + name + " deforms and is " + number("%.1f", s.thickness / h) + " cells thick: its faces more than " +
           number("%.1f", (eps + 0.5 * h) / h) + " cells inside take its frame's rigid velocity, not its vertices' (man fishkit-ib)\n";
  double length = 0;
  std::size_t edges = 0;
  const std::size_t corners = s.dimension == 2 ? 2 : 3, sides = s.dimension == 2 ? 1 : 3;  // a segment's one edge, a triangle's three
  for (const auto& e : s.elements)
    for (std::size_t i = 0; i < sides; ++i) {
      const Vec &a = s.vertices[static_cast<std::size_t>(e[i])], &b = s.vertices[static_cast<std::size_t>(e[(i + 1) % corners])];
      length += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
      ++edges;
    }
  if (edges > 0 && length / static_cast<double>(edges) < h / 8)
    out += "body " + name + " deforms and its surface's edges average " + number("%.3g", length / static_cast<double>(edges) / h) +
           " cells: a mesh this much finer than the grid slows the immersion for little change in it; a lower shape.resolution "
           "would run faster (man fishkit-ib)\n";
  return out;
}

// A body whose surface spans fewer than 10 cells along its longest axis (the longest side of its
// box in the body frame) is barely resolved: a cell_size a decade too coarse runs without
// complaint otherwise. Ten is where the validation's sphere (Re 100, 10 cells per diameter)
// already drags 6 % above Johnson and Patel's range (1.199 against 1.05-1.13); at 20 it is inside
// (man fishkit-ib). A thin body's thickness is not asked for: the immersion makes it two cells.
std::string resolution_warning(const std::string& name, const Shape& s, double h) {
  if (s.vertices.empty()) return "";
  double longest = 0;
  for (int d = 0; d < s.dimension; ++d) {
    const auto [lo, hi] = std::minmax_element(s.vertices.begin(), s.vertices.end(),
                                              [d](const Vec& a, const Vec& b) { return a[d] < b[d]; });
    longest = std::max(longest, (*hi)[d] - (*lo)[d]);
  }
  if (longest >= 10 * h) return "";
  return "body " + name + " spans " + number("%.3g", longest / h) + " cells along its longest axis (" + number("%.3g", longest) +
         " m on cells of " + number("%.3g", h) + " m): the grid barely resolves it, so its loads are rough (at 10 cells per diameter "
         "the validation's sphere drags 6 % above its reference range; man fishkit-ib); a smaller cell_size resolves it\n";
}

// A grid whose pressure multigrid stops coarsening early (an odd cell count) leaves a coarsest
// level whose serial conjugate gradients take about its cells times its longest side in work
// each V-cycle; beyond 4 times the finest level's cells that solve takes most of the run (the
// sphere validation case at 140 x 70 x 70, coarsest 70 x 35 x 35, ran 5 times slower than at
// 144 x 72 x 72: man fishkit-ib). Warned of with counts near the case's that halve further: each
// rounded to a multiple of 16 (8 under 32 cells, 4 under 16).
template <int D>
std::string coarsening_warning(const Cell<D>& n) {
  const auto work = [](const Cell<D>& m) {
    double cells = 1, longest = 0;
    for (int d = 0; d < D; ++d) cells *= m[d], longest = std::max(longest, static_cast<double>(m[d]));
    return std::pair{cells, cells * longest};
  };
  const auto counts = [](const Cell<D>& m, const char* between) {
    std::string s;
    for (int d = 0; d < D; ++d) s += (d ? between : "") + std::to_string(m[d]);
    return s;
  };
  const Cell<D> coarsest = coarsest_cells<D>(n);
  if (work(coarsest).second <= 4 * work(n).first) return "";
  Cell<D> better;
  for (int d = 0; d < D; ++d) {
    const int step = n[d] >= 32 ? 16 : n[d] >= 16 ? 8 : 4;
    better[d] = std::max(step, (n[d] + step / 2) / step * step);
  }
  return "cells " + counts(n, " x ") + ": the pressure multigrid coarsens only to " + counts(coarsest, " x ") +
         " (it halves every axis while all are even and at least 4), and its serial solve there will take most of the run; cells that "
         "halve further, e.g. [" + counts(better, ", ") + "], coarsen to " + counts(coarsest_cells<D>(better), " x ") +
         "; or, with projection: plain, pressure_solver: auto or fft (the transforms), which take any counts (man fishkit-ib)\n";
}

// The checkpoint's format (its first line's number): 2 since the flow's state holds each
// projection's potential two steps back and the steps' dt (the first guesses' extrapolation); 3
// since it also holds what the run has warned of (the counts of steps whose pressure solve missed
// its tolerance and whose outlets refused a strong inflow, and per body whether a wall's cut was
// told), so that a resumed run goes on counting instead of warning afresh. Format 2 is still read
// (those counts then start from zero).
constexpr int checkpoint_format = 3, oldest_checkpoint_format = 2;

Side side_of(const std::string& s) {
  if (s == "periodic") return Side::periodic;
  if (s == "wall") return Side::wall;
  if (s == "slip") return Side::slip;
  if (s == "inlet") return Side::inlet;
  if (s == "pressure") return Side::pressure;
  return Side::outlet;
}

std::array<double, 9> rotation_of(const double q[4]) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  const double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

// The added mass of the body's equivalent ellipse (ellipsoid) from its mass and central moments,
// about the body origin (the shift of the centre's diagonal matrices by r = centre of mass).
std::array<double, 36> equivalent_added_mass(int dimension, const fish_body_desc& b, double rho) {
  std::array<double, 36> m{};
  std::array<double, 3> axes;
  if (!fish::potential_flow::equivalent_semi_axes(dimension, b.mass, b.inertia[0], b.inertia[4], b.inertia[8], axes)) return m;
  const auto am = dimension == 2 ? fish::potential_flow::ellipse(rho, axes[0], axes[1]) : fish::potential_flow::ellipsoid(rho, axes[0], axes[1], axes[2]);
  const double* r = b.center_of_mass;
  // [r]x
  const double rx[3][3] = {{0, -r[2], r[1]}, {r[2], 0, -r[0]}, {-r[1], r[0], 0}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double T = i == j ? am.translation[i] : 0;
      m[6 * i + j] = T;
      m[6 * i + 3 + j] = -am.translation[i] * rx[i][j];           // -T [r]x
      m[6 * (3 + i) + j] = rx[i][j] * am.translation[j];          // [r]x T
      double s = i == j ? am.rotation[i] : 0;                     // R - [r]x T [r]x
      for (int k = 0; k < 3; ++k) s -= rx[i][k] * am.translation[k] * rx[k][j];
      m[6 * (3 + i) + 3 + j] = s;
    }
  return m;
}

template <int D>
class Instance final : public Solver {
 public:
  Instance(const nlohmann::json& c, const fish_model_desc* model)
      : rho_(model->fluid_density), nu_(model->fluid_viscosity), cfl_(c.value("cfl", 0.5)), follow_(c.value("follow", false)),
        fields_(c.value("fields", std::vector<std::string>{"velocity", "pressure", "vorticity", "q_criterion", "mask"})) {
    const auto cells = c.at("cells").get<std::vector<int>>();
    if (static_cast<int>(cells.size()) != D)
      throw std::invalid_argument("cells: " + std::to_string(cells.size()) + " counts for a " + std::to_string(D) + "D case (one per axis)");
    Cell<D> n;
    std::array<double, D> origin;
    const auto o = c.value("origin", std::vector<double>{0, 0, 0});
    for (int d = 0; d < D; ++d) n[d] = cells[static_cast<std::size_t>(d)], origin[d] = o[static_cast<std::size_t>(d)];
    const double h = c.at("cell_size").get<double>();
    const auto current = c.value("current", std::vector<double>{0, 0, 0});
    const auto inlet = c.contains("inlet_velocity") ? c["inlet_velocity"].get<std::vector<double>>() : current;
    std::array<Boundary<D>, D> bounds;
    const char* axes[3] = {"x", "y", "z"};
    const auto b = c.value("boundaries", nlohmann::json::object());
    const bool parabolic = c.value("inlet_profile", std::string("uniform")) == "parabolic";
    for (int d = 0; d < D; ++d) {
      const std::vector<std::string> ends = b.contains(axes[d]) ? b[axes[d]].get<std::vector<std::string>>()
                                            : d == 0 ? std::vector<std::string>{"inlet", "outlet"} : std::vector<std::string>{"slip", "slip"};
      bounds[d] = Boundary<D>::of(side_of(ends[0]), side_of(ends[1]));
      for (int e = 0; e < D; ++e) bounds[d].low.velocity[e] = bounds[d].high.velocity[e] = 0;
      for (End<D>* end : {&bounds[d].low, &bounds[d].high}) {
        if (end->type != Side::inlet) continue;
        for (int e = 0; e < D; ++e) end->velocity[e] = inlet[static_cast<std::size_t>(e)];
        if (parabolic) {
          const std::array<double, D> peak = end->velocity;
          end->profile = [=](const std::array<double, D>& x) {
            double shape = 1;
            for (int e = 0; e < D; ++e) {
              if (e == d) continue;
              const double s = (x[e] - origin[e]) / (n[e] * h);
              shape *= std::max(0.0, 4 * s * (1 - s));
            }
            std::array<double, D> v = peak;
            for (double& c : v) c *= shape;
            return v;
          };
        }
      }
      if ((bounds[d].low.type == Side::periodic) != (bounds[d].high.type == Side::periodic))
        throw std::invalid_argument(std::string("boundaries.") + axes[d] + ": periodic at one end only (both ends or neither)");
    }
    const std::string projection = c.value("projection", std::string("plain"));
    if (projection != "plain" && projection != "weighted") throw std::invalid_argument("projection: plain or weighted, not " + projection);
    weighted_ = projection == "weighted";
    // auto: the transforms where they apply (the plain projection: exact, and on the benchmarks
    // 1.5 to 1.9 times faster than the multigrid in 2D, 1.2 to 1.4 in 3D, on any cell counts), the
    // multigrid for the weighted projection's variable coefficients (man fishkit-ib).
    const std::string solver = c.value("pressure_solver", std::string("auto"));
    if (solver != "auto" && solver != "multigrid" && solver != "fft")
      throw std::invalid_argument("pressure_solver: auto, multigrid or fft, not " + solver);
    const bool fft = solver == "fft" || (solver == "auto" && !weighted_);
    if (fft && weighted_)
      throw std::invalid_argument("pressure_solver: fft solves the plain projection's equation (constant coefficients); projection: weighted needs pressure_solver: multigrid (or auto, which chooses it)");
    // A grid that cannot fit is refused before it is allocated (the kernel would otherwise let
    // the allocations through and stop the run once it touched more memory than there is).
    double samples = 1;
    for (int d = 0; d < D; ++d) samples *= n[d] + 2.0 * Grid<D>::ghosts;
    if (const double per = bytes_per_cell(weighted_, fft), need = samples * per, have = usable_memory(); need > have) {
      std::string counts;
      for (int d = 0; d < D; ++d) counts += (d ? " x " : "") + std::to_string(n[d]);
      throw std::invalid_argument("cells: " + counts + " cells need at least " + gib(need) + " of memory (about " +
                                  std::to_string(static_cast<int>(per)) + " bytes a cell), more than the " + gib(have) +
                                  " this machine allows; use fewer or larger cells");
    }
    if (!fft) warnings_ += coarsening_warning<D>(n);
    settings_ = nlohmann::json{{"pressure_solver", fft ? "fft" : "multigrid"}, {"threads", omp_get_max_threads()}}.dump();
    const Grid<D> g(n, h, origin);
    flow_ = std::make_unique<Flow<D>>(g, model->fluid_viscosity, bounds, c.value("pressure_tolerance", 1e-6),
                                      fft ? PressureSolver::fft : PressureSolver::multigrid);
    for (int d = 0; d < D; ++d) std::fill(flow_->velocity().u[d].begin(), flow_->velocity().u[d].end(), current[static_cast<std::size_t>(d)]);
    std::vector<Shape> shapes;
    for (int k = 0; k < model->body_count; ++k) {
      const fish_body_desc& body = model->bodies[k];
      const fish_mesh& mesh = body.mesh;
      if (mesh.vertex_count > 0 && mesh.dimension != D)
        throw std::invalid_argument("body " + std::string(body.name) + ": its surface is " + std::to_string(mesh.dimension) + "D");
      std::vector<Vec> vertices;
      for (std::int64_t i = 0; i < mesh.vertex_count; ++i) vertices.push_back({mesh.vertices[3 * i], mesh.vertices[3 * i + 1], mesh.vertices[3 * i + 2]});
      std::vector<std::array<std::int64_t, 3>> elements;
      for (std::int64_t e = 0; e < mesh.element_count; ++e) {
        std::array<std::int64_t, 3> el{0, 0, 0};
        for (int i = 0; i < mesh.dimension; ++i) el[static_cast<std::size_t>(i)] = mesh.elements[mesh.dimension * e + i];
        elements.push_back(el);
      }
      shapes.push_back(Shape::of(D, std::move(vertices), std::move(elements)));
      added_.push_back(equivalent_added_mass(D, body, rho_));
      names_.emplace_back(body.name);
      surfaced_.push_back(mesh.vertex_count > 0);
      cut_.push_back(0);
      deforming_.push_back(body.deforming != 0);
      if (body.parent < 0) reference_ = static_cast<std::size_t>(k);
    }
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      if (!surfaced_[k])  // a body the case gives mass and inertia but no shape
        warnings_ += "body " + names_[k] + " has no surface (the case gives it no shape): the fluid does not see it, and its "
                     "load is zero\n";
      warnings_ += resolution_warning(names_[k], shapes[k], h);
      if (deforming_[k]) warnings_ += deforming_surface_warnings(names_[k], shapes[k], h, c.value("smoothing", 1.0) * h);
    }
    bodies_ = std::make_unique<Bodies<D>>(g, std::move(shapes), c.value("thickness", 0.0), c.value("bdim_order", 0), c.value("smoothing", 1.0), c.value("thicken", true));
    previous_.resize(bodies_->size());
  }

  void solve(double t, double dt, const fish_body_motion* motion, fish_wrench* loads) override {
    std::vector<Placement> at(bodies_->size());
    for (std::size_t k = 0; k < at.size(); ++k) {
      const fish_body_motion& m = motion[k];
      Placement& p = at[k];
      for (int i = 0; i < 3; ++i) p.position[i] = m.position[i], p.velocity[i] = m.linear_velocity[i], p.angular_velocity[i] = m.angular_velocity[i];
      p.rotation = rotation_of(m.orientation);
      if (deforming_[k]) p.vertices = m.vertex_positions, p.vertex_velocities = m.vertex_velocities;
      loads[k] = fish_wrench{};
    }
    reference_velocity_ = at.empty() ? 0 : at[reference_].velocity[0];
    if (dt == 0) {  // the initial motion: nothing advances
      power_.assign(at.size(), {0, 0});
      bodies_->place(offset_, at);
      trial_offset_ = offset_;
      // The fluid's own momentum there, not the bodies': a body started in fluid at rest sets that
      // fluid moving during the first step, and its load carries that impulse (m v0 = (m + m_a) v1).
      previous_ = bodies_->held(flow_->velocity());
      check_on_grid(at, t);
      return;
    }
    if (trial_) flow_->rewind(), trial_ = false;
    trial_offset_ = offset_ + flow_->frame_velocity() * dt;
    trial_time_ = t + dt;
    bodies_->place(trial_offset_, at);
    check_on_grid(at, t + dt);
    trial_ = true;  // from here the flow moves on: a repeat of this trial rewinds it first
    if (weighted_) {
      // The multigrid's coefficients from the fractions, again only when a body moved.
      if (bodies_->moved() || !solid_set_) flow_->set_solid(&bodies_->fractions());
      solid_set_ = true;
      flow_->step(dt, [&](Staggered<D>& u, double w) { bodies_->apply(u, w); },
                  [&](const Scalar<D>& phi, double w) { bodies_->absorb(phi.v, w); });
    } else {
      flow_->step(dt, [&](Staggered<D>& u, double w) { bodies_->apply(u, w); });
    }
    if (debug_)
      std::fprintf(stderr, "ib: %d V-cycles, max div %.3e, %zu outlet faces held (inflow up to %.3g refused, fastest %.3g)\n", flow_->last_cycles(),
                   flow_->max_divergence(), flow_->last_held_outlet_faces(), flow_->last_refused_inflow().speed, flow_->max_speed());
    // The momentum exchange and the occupied fluid's momentum change (body.hpp).
    power_.assign(at.size(), {0, 0});
    for (std::size_t k = 0; k < at.size(); ++k) {
      const Exchange& x = bodies_->exchange()[k];
      // Each body's power into the fluid, the exchange's work over the step (and its deformation's
      // part). The occupied fluid's share (the kinetic energy of the fluid the body holds, which
      // a periodic motion gives back each cycle) is not taken out: instant values carry it,
      // cycle means do not.
      power_[k] = {rho_ * x.work / dt, rho_ * x.deformation_work / dt};
      const Occupied &now = bodies_->occupied()[k], &before = previous_[k];
      const Vec& P = at[k].position;
      const auto about = [&](const Occupied& o) {  // the occupied fluid's angular momentum about P
        Vec h = o.moment;
        h[0] -= P[1] * o.momentum[2] - P[2] * o.momentum[1];
        h[1] -= P[2] * o.momentum[0] - P[0] * o.momentum[2];
        h[2] -= P[0] * o.momentum[1] - P[1] * o.momentum[0];
        return h;
      };
      const Vec h1 = about(now), h0 = about(before);
      for (int i = 0; i < 3; ++i) {
        loads[k].force[i] = rho_ * (-x.linear[i] + now.momentum[i] - before.momentum[i]) / dt;
        loads[k].moment[i] = rho_ * (-x.angular[i] + h1[i] - h0[i]) / dt;
      }
      if (!std::isfinite(loads[k].force[0] + loads[k].force[1] + loads[k].force[2] + loads[k].moment[0] + loads[k].moment[1] + loads[k].moment[2]))
        throw Unstable("the flow blew up (non-finite load on body " + std::to_string(k) + "); a smaller time.dt or cfl may help");
    }
  }

  void accept() override {
    if (trial_) check_pressure_solve(), check_outlets();
    offset_ = trial_offset_;
    accepted_power_ = power_;
    if (trial_) previous_ = bodies_->occupied();  // after the initial call: the fluid's own (solve)
    if (follow_) flow_->set_frame_velocity(reference_velocity_);
    trial_ = false;
  }

  // Output and checkpoints are of the accepted state: the loop calls them after accept (the flow
  // holds a pending trial's state until then).
  void accepted_only(const char* what) const {
    if (trial_) throw std::logic_error(std::string(what) + " between solve and accept: the flow holds the pending trial's state, not the accepted one");
  }

  double max_dt() const override { return flow_->stable_dt(cfl_, bodies_->max_speed()); }

  void write_fields(const char* dir, std::int64_t frame) override {
    accepted_only("write_fields");
    const Grid<D>& g = flow_->grid();
    const Staggered<D>& u = flow_->velocity();
    // Cell-centre velocities on the interior and one layer around (faces up to n + 1 exist).
    Cell<D> big;
    for (int d = 0; d < D; ++d) big[d] = g.n[d];
    std::size_t count = g.cells();
    std::array<Field, D> uc;
    for (auto& x : uc) x.assign(g.size, 0.0);
    for_each_sample(g, [&](const Cell<D>& c, std::size_t k) {
      for (int d = 0; d < D; ++d)
        if (c[d] < -1 || c[d] > g.n[d]) return;
      for (int d = 0; d < D; ++d) uc[d][k] = 0.5 * (u.u[d][k] + u.u[d][k + g.stride[d]]);
    });
    const Field mask = bodies_->mask();
    std::vector<VtiArray> arrays;
    const auto wants = [&](const char* name) { return std::find(fields_.begin(), fields_.end(), name) != fields_.end(); };
    VtiArray vel{"velocity", 3, {}}, pressure{"pressure", 1, {}}, vort{"vorticity", D == 2 ? 1 : 3, {}}, q{"q_criterion", 1, {}}, m{"mask", 1, {}};
    for (VtiArray* a : {&vel, &pressure, &vort, &q, &m}) a->values.reserve(count * static_cast<std::size_t>(a->components));
    const double inv = 0.5 / g.h;
    for_each_cell(g, [&](const Cell<D>&, std::size_t k) {
      double grad[3][3] = {};  // grad[i][j] = du_i / dx_j
      for (int i = 0; i < D; ++i)
        for (int j = 0; j < D; ++j) grad[i][j] = (uc[i][k + g.stride[j]] - uc[i][k - g.stride[j]]) * inv;
      for (int d = 0; d < 3; ++d) vel.values.push_back(static_cast<float>(d < D ? uc[d][k] : 0.0));
      pressure.values.push_back(static_cast<float>(rho_ * flow_->pressure()[k]));
      const double wx = grad[2][1] - grad[1][2], wy = grad[0][2] - grad[2][0], wz = grad[1][0] - grad[0][1];
      if (D == 2) vort.values.push_back(static_cast<float>(wz));
      else vort.values.insert(vort.values.end(), {static_cast<float>(wx), static_cast<float>(wy), static_cast<float>(wz)});
      // Q = (|Omega|^2 - |S|^2) / 2.
      double qq = 0;
      for (int i = 0; i < D; ++i)
        for (int j = 0; j < D; ++j) {
          const double s = 0.5 * (grad[i][j] + grad[j][i]), w = 0.5 * (grad[i][j] - grad[j][i]);
          qq += 0.5 * (w * w - s * s);
        }
      q.values.push_back(static_cast<float>(qq));
      m.values.push_back(static_cast<float>(mask[k]));
    });
    if (wants("velocity")) arrays.push_back(std::move(vel));
    if (wants("pressure")) arrays.push_back(std::move(pressure));
    if (wants("vorticity")) arrays.push_back(std::move(vort));
    if (D == 3 && wants("q_criterion")) arrays.push_back(std::move(q));
    if (wants("mask")) arrays.push_back(std::move(m));
    std::array<int, 3> points{1, 1, 1};
    std::array<double, 3> origin{0, 0, 0};
    for (int d = 0; d < D; ++d) points[d] = g.n[d], origin[d] = g.origin[d] + 0.5 * g.h;
    origin[0] += offset_;
    std::string error;
    if (!write_vti(fish::plugin::frame_file(dir, "ib", frame, "vti"), points, origin, g.h, arrays, &error)) throw std::runtime_error(error);
    write_power(dir, frame);
  }

  const std::vector<std::array<double, 2>>& power() const override { return accepted_power_; }

  // ib_NNNNNN.csv beside each field frame: each body's power into the fluid and the part through
  // its deformation at the accepted step (W; 2D: W/m), the per-body power files (the header hydro's
  // files have) fishpost's summary takes a deforming body's consumed power from where the series
  // has no B.deformation_power (a run folder from before the power entry, 2026-12-24).
  void write_power(const char* dir, std::int64_t frame) const {
    const std::string path = fish::plugin::frame_file(dir, "ib", frame, "csv");
    if (!fish::plugin::write_power_csv(path, names_, accepted_power_)) throw std::runtime_error(fish::plugin::cannot_write(path));
  }

  // Checkpoint: a text line naming the format and the grid, then the accepted state's doubles raw.
  void save(const char* path) const override {
    accepted_only("save");
    const auto failed = [path] { return std::runtime_error(fish::plugin::cannot_write(path)); };
    errno = 0;
    std::FILE* f = std::fopen(path, "wb");
    if (!f) throw failed();
    const Grid<D>& g = flow_->grid();
    std::fprintf(f, "fishkit-ib %d %d", checkpoint_format, D);
    for (int d = 0; d < D; ++d) std::fprintf(f, " %d", g.n[d]);
    std::fprintf(f, " %zu %zu\n", flow_->state_size(), previous_.size());
    std::vector<double> extra{offset_, trial_offset_, reference_velocity_};
    for (const Occupied& o : previous_) {
      extra.insert(extra.end(), o.momentum.begin(), o.momentum.end());
      extra.insert(extra.end(), o.moment.begin(), o.moment.end());
    }
    extra.push_back(static_cast<double>(missed_steps_)), extra.push_back(static_cast<double>(refusing_steps_));
    for (const char cut : cut_) extra.push_back(cut ? 1 : 0);
    bool ok = true;
    flow_->write_state([&](const double* part, std::size_t n) { ok = ok && std::fwrite(part, sizeof(double), n, f) == n; });
    ok = ok && std::fwrite(extra.data(), sizeof(double), extra.size(), f) == extra.size();
    if (!fish::plugin::close_written(f) || !ok) throw failed();
  }

  void load(const char* path) override {
    std::FILE* f = std::fopen(path, "rb");
    if (!f) throw std::runtime_error(std::string("cannot read ") + path);
    std::string head;
    for (int ch; (ch = std::fgetc(f)) != EOF;) {
      head.push_back(static_cast<char>(ch));
      if (ch == '\n' || head.size() > 200) break;
    }
    int format = 0;
    if (head.rfind("fishkit-ib ", 0) == 0) format = std::atoi(head.c_str() + 11);
    if (format != 0 && (format < oldest_checkpoint_format || format > checkpoint_format)) {
      std::fclose(f);
      throw std::runtime_error("an ib checkpoint of another format (" + head.substr(0, head.find(' ', 11)) + "; this fishkit reads formats " +
                               std::to_string(oldest_checkpoint_format) + " to " + std::to_string(checkpoint_format) +
                               ", whose state also holds the potentials two steps back): " + path);
    }
    const Grid<D>& g = flow_->grid();
    char expected[160];
    int len = std::snprintf(expected, sizeof expected, "fishkit-ib %d %d", format, D);
    for (int d = 0; d < D; ++d) len += std::snprintf(expected + len, sizeof expected - static_cast<std::size_t>(len), " %d", g.n[d]);
    std::snprintf(expected + len, sizeof expected - static_cast<std::size_t>(len), " %zu %zu\n", flow_->state_size(), previous_.size());
    const std::size_t warned = format >= 3 ? 2 + cut_.size() : 0;  // what the run warned of (format 3)
    std::vector<double> state(flow_->state_size()), extra(3 + 6 * previous_.size() + warned);
    const bool ok = format != 0 && head == expected && std::fread(state.data(), sizeof(double), state.size(), f) == state.size() &&
                    std::fread(extra.data(), sizeof(double), extra.size(), f) == extra.size();
    std::fclose(f);
    if (!ok) throw std::runtime_error(std::string("not an ib checkpoint of this grid and model (or truncated): ") + path);
    flow_->set_state(state);
    offset_ = extra[0], trial_offset_ = extra[1], reference_velocity_ = extra[2];
    for (std::size_t k = 0; k < previous_.size(); ++k) {
      const double* x = extra.data() + 3 + 6 * k;
      previous_[k].momentum = {x[0], x[1], x[2]};
      previous_[k].moment = {x[3], x[4], x[5]};
    }
    missed_steps_ = refusing_steps_ = 0;
    std::fill(cut_.begin(), cut_.end(), 0);
    if (warned) {
      const double* w = extra.data() + 3 + 6 * previous_.size();
      missed_steps_ = static_cast<long>(w[0]), refusing_steps_ = static_cast<long>(w[1]);
      for (std::size_t k = 0; k < cut_.size(); ++k) cut_[k] = w[2 + k] != 0;
    }
    trial_ = false;
  }

  void added_mass(int body, double out[36]) const override {
    std::copy(added_[static_cast<std::size_t>(body)].begin(), added_[static_cast<std::size_t>(body)].end(), out);
  }

 private:
  // A body wholly off the grid feels no fluid: refused rather than given zero loads. So is one
  // whose immersion (its surface and the band beyond it) reaches past an inlet, an outlet or a
  // periodic end: the inlet's velocity and the outlet's convective flux would be imposed through
  // the body (measured: a cylinder 0.8 cells past an outlet blows up within 20 steps, one across
  // an inlet feels 60 times its drag), and the immersion does not wrap round periodic ends (a
  // cylinder across one blows up). A wall may cut a body (the wall's face condition holds).
  void check_on_grid(const std::vector<Placement>& at, double t) {
    const auto num = [](double x) { return number("%g", x); };
    const Grid<D>& g = flow_->grid();
    for (std::size_t k = 0; k < at.size(); ++k) {
      if (!surfaced_[k] || !bodies_->touches_grid(k)) continue;
      const std::vector<Vec>& x = bodies_->surface(k).vertices;
      const double band = bodies_->band(k);
      for (int d = 0; d < D; ++d) {
        // The surface's extent along d, and with the immersion's band (subtracting a constant
        // keeps the order, so these are the extremes of q - band and q + band exactly).
        double surface_lo = HUGE_VAL, surface_hi = -HUGE_VAL;
        for (const Vec& q : x) surface_lo = std::min(surface_lo, q[d]), surface_hi = std::max(surface_hi, q[d]);
        const double lo = surface_lo - band, hi = surface_hi + band;
        const double shift = d == 0 ? trial_offset_ : 0;  // grid to earth coordinates
        const Boundary<D>& bound = flow_->boundaries()[d];
        for (const bool high : {false, true}) {
          const Side side = high ? bound.high.type : bound.low.type;
          const double end = g.origin[d] + (high ? g.n[d] * g.h : 0);
          if (side == Side::wall || side == Side::slip) {
            // A wall may cut a body; its surface itself past the wall is warned of, once a body.
            if (cut_[k]) continue;
            if (high ? surface_hi <= end : surface_lo >= end) continue;
            cut_[k] = 1;
            warnings_ += "body " + names_[k] + " reaches past the " + (side == Side::wall ? "wall" : "slip wall") + " at " + "xyz"[d] + " = " +
                         num(end + shift) + " at t = " + num(t) + ": the wall cuts it, and its loads are of the part inside\n";
            continue;
          }
          if (high ? hi <= end : lo >= end) continue;
          const char* names[] = {"periodic end", "wall", "slip wall", "inlet", "outlet", "ambient-pressure end"};
          throw std::invalid_argument("body " + names_[k] + " reaches past the " + names[static_cast<int>(side)] + " at " + "xyz"[d] +
                                      " = " + num(end + shift) + " at t = " + num(t) + " (with the immersion's band of " + num(band) +
                                      " m it spans " + "xyz"[d] + " " + num(lo + shift) + " to " + num(hi + shift) +
                                      "): keep bodies inside inlets, outlets, ambient-pressure and periodic ends (a wall may cut one)");
        }
      }
    }
    for (std::size_t k = 0; k < at.size(); ++k) {
      if (!surfaced_[k] || bodies_->touches_grid(k)) continue;
      std::string where, extent;
      for (int d = 0; d < D; ++d) {
        const double lo = g.origin[d] + (d == 0 ? trial_offset_ : 0);
        where += (d ? ", " : "") + num(at[k].position[d]);
        extent += std::string(d ? ", " : "") + "xyz"[d] + " " + num(lo) + " to " + num(lo + g.n[d] * g.h);
      }
      throw std::invalid_argument("body " + names_[k] + " (at " + where + ") lies wholly outside the grid (" + extent + ") at t = " + num(t));
    }
  }

  double rho_, nu_, cfl_;
  bool follow_;
  bool debug_ = std::getenv("FISHKIT_IB_DEBUG") != nullptr;  // V-cycles and divergence per step on stderr
  bool weighted_ = false;  // projection: weighted (div((1 - chi) grad phi) = div u*)
  bool solid_set_ = false;  // the multigrid holds the fractions' coefficients
  std::vector<std::string> fields_;
  std::unique_ptr<Flow<D>> flow_;
  std::unique_ptr<Bodies<D>> bodies_;
  std::vector<std::array<double, 36>> added_;
  std::vector<bool> deforming_, surfaced_;  // per body: deforming, has a surface
  std::vector<std::string> names_;
  std::vector<Occupied> previous_;  // the occupied fluid at the accepted step
  std::vector<std::array<double, 2>> power_, accepted_power_;  // per body: power, deformation part
  std::size_t reference_ = 0;  // the reference body (the tree's root), which a following grid tracks
  double offset_ = 0, trial_offset_ = 0, reference_velocity_ = 0, trial_time_ = 0;
  bool trial_ = false;
  long missed_steps_ = 0;   // accepted steps whose pressure solve missed its tolerance
  long refusing_steps_ = 0;  // accepted steps whose outlets refused a strong inflow
  std::vector<char> cut_;  // per body: warned of reaching past a wall

  // A step whose projections stopped above the tolerance (at the V-cycle cap, or stalled) has a
  // velocity that is divergence-free only to the residual left: warned of at the first such step,
  // then at the 10th, 100th, ... (a run that keeps missing says so without a line a step).
  void check_pressure_solve() {
    if (flow_->last_unconverged() == 0) return;
    ++missed_steps_;
    if (missed_steps_ == 1) {
      warnings_ += "the pressure solve at t = " + number("%.6g", trial_time_) + " s left its residual at " +
                   number("%.3g", flow_->last_worst_residual()) + " of max|div u*|, above pressure_tolerance = " +
                   number("%.3g", flow_->pressure_tolerance()) + " (it stops after " + std::to_string(Flow<D>::max_cycles) +
                   " V-cycles, or sooner if it stalls): that step's velocity is divergence-free only to that (man fishkit-ib)\n";
    } else if (a_power_of_ten(missed_steps_)) {
      warnings_ += "the pressure solve has now missed pressure_tolerance in " + std::to_string(missed_steps_) +
                   " steps (the last at t = " + number("%.6g", trial_time_) + " s, residual " + number("%.3g", flow_->last_worst_residual()) +
                   "); told again at " + std::to_string(10 * missed_steps_) + "\n";
    }
  }

  // An outlet refuses inflow (flow.cpp: it holds such faces at no flux), which is harmless where
  // the flow there is all but still (a swimmer's start: the eel's ramp refuses inflows of at most
  // 1e-6 of its fastest speed) and a sign where it is not: the flow turns back at the outlet, and
  // near it is the boundary condition's (the cupping fin's wake reaching its outlet refuses up to
  // 10 % at h = 1.6 mm, 23 % at 2 mm; the flexible pufferfish, whose fins pump the flow back with
  // nothing flowing through, from its 4th step). Warned of where the fastest inflow refused is at least
  // refused_fraction of the flow's fastest speed (both relative to the grid), at the first such
  // step and then at the 10th, 100th, ...
  static constexpr double refused_fraction = 0.01;
  void check_outlets() {
    const typename Flow<D>::Refused r = flow_->last_refused_inflow();
    if (r.speed == 0) return;
    const double fastest = flow_->max_speed();
    if (r.speed < refused_fraction * fastest) return;
    ++refusing_steps_;
    if (!a_power_of_ten(refusing_steps_)) return;
    const std::string end = std::string("the ") + (r.side == 0 ? "low " : "high ") + "xyz"[r.axis] + " outlet";
    const std::string what = number("%.3g", r.speed) + " m/s, " + number("%.0f", 100 * r.speed / fastest) + " % of the flow's fastest speed (" +
                             number("%.3g", fastest) + " m/s)";
    if (refusing_steps_ == 1)
      warnings_ += end + " refused inflow at t = " + number("%.6g", trial_time_) + " s: " + std::to_string(flow_->last_held_outlet_faces()) +
                   " outlet faces held at no flux, the fastest inflowing at " + what +
                   ": the flow turns back there (a wake's vortex reaching the outlet, or a corner with a wall), and near the outlet it is "
                   "the boundary condition's; a domain longer downstream moves the outlet away, and an ambient-pressure end (pressure) lets "
                   "the flow through (man fishkit-ib)\n";
    else
      warnings_ += "the outlets have now refused inflow of at least " + number("%.0f", 100 * refused_fraction) + " % of the flow's fastest speed in " +
                   std::to_string(refusing_steps_) + " steps (the last at t = " + number("%.6g", trial_time_) + " s, " + end + ", " + what +
                   "); told again at " + std::to_string(10 * refusing_steps_) + "\n";
  }

  // 1, 10, 100, ...: the counts at which a warning that keeps recurring is told again.
  static bool a_power_of_ten(long n) {
    long power = 1;
    while (power < n) power *= 10;
    return power == n;
  }
};

}  // namespace

struct fish_backend {
  std::unique_ptr<Solver> solver;
  std::string error;
};

namespace {

template <class F>
int guarded(fish_backend* self, F&& f) {
  try {
    f();
    return FISH_OK;
  } catch (const Unstable& e) {
    self->error = e.what();
    return FISH_UNSTABLE;
  } catch (const std::exception& e) {
    self->error = e.what();
    return FISH_ERROR;
  }
}

fish_backend* create(const char* config_json, const fish_model_desc* model, char* error, size_t error_size) {
#ifdef FISHKIT_IB_AVX2
  if (!__builtin_cpu_supports("avx2")) {
    std::snprintf(error, error_size, "%s",
                  "this build of the ib backend uses AVX2, which this processor lacks: rebuild fishkit with cmake -DFISHKIT_SIMD=none");
    return nullptr;
  }
#endif
  try {
    const auto config = nlohmann::json::parse(config_json);
    if (const int threads = config.value("threads", 0); threads > 0) omp_set_num_threads(threads);
    auto self = std::make_unique<fish_backend>();
    if (model->dimension == 2) self->solver = std::make_unique<Instance<2>>(config, model);
    else self->solver = std::make_unique<Instance<3>>(config, model);
    return self.release();
  } catch (const std::exception& e) {
    std::snprintf(error, error_size, "%s", e.what());
    return nullptr;
  }
}

int solve(fish_backend* self, double t, double dt, const fish_body_motion* motion, fish_wrench* loads) {
  return guarded(self, [&] { self->solver->solve(t, dt, motion, loads); });
}
int accept(fish_backend* self) {
  return guarded(self, [&] { self->solver->accept(); });
}
int write_fields(fish_backend* self, const char* dir, int64_t frame) {
  return guarded(self, [&] { self->solver->write_fields(dir, frame); });
}
int save(fish_backend* self, const char* path) {
  return guarded(self, [&] { self->solver->save(path); });
}
int load(fish_backend* self, const char* path) {
  return guarded(self, [&] { self->solver->load(path); });
}
int added_mass(fish_backend* self, int32_t body, double out[36]) {
  return guarded(self, [&] { self->solver->added_mass(body, out); });
}
int max_dt(fish_backend* self, double* dt) {
  return guarded(self, [&] { *dt = self->solver->max_dt(); });
}
const char* warnings(fish_backend* self) { return self->solver->take_warnings().c_str(); }
const char* settings(fish_backend* self) { return self->solver->settings().c_str(); }
int power(fish_backend* self, double* out) {
  return guarded(self, [&] {
    for (const auto& p : self->solver->power()) *out++ = p[0], *out++ = p[1];
  });
}

const fish_backend_api api = {
    FISH_BACKEND_ABI_VERSION, sizeof(fish_backend_api), "ib", "0.1.0",
    "Cartesian immersed-boundary incompressible Navier-Stokes (2D and 3D, staggered grid, multigrid or FFT pressure, BDIM bodies)",
    fishkit_plugin_config_schema, create, solve, accept, write_fields, save, load, added_mass, max_dt,
    fish::plugin::last_error<fish_backend>, fish::plugin::destroy<fish_backend>, warnings, settings, power,
};

}  // namespace

FISH_BACKEND_EXPORT(api)
