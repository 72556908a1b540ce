// The analytic backend: a test fluid with known answers. Each body feels the ideal-fluid added
// mass of its equivalent ellipsoid, F = -M_a a (translation only, at the body-frame origin), and
// drag F = -c1 (v - u) - c2 |v - u| (v - u) against a uniform current u. The acceleration is the
// change of the body-origin velocity over the step, (v(t + dt) - v(t)) / dt, so an explicitly
// coupled light body sees its added mass one step late (and goes unstable when M_a > m), while an
// implicitly coupled one converges to the added-mass dynamics.
//
// Equivalent ellipsoid: the one with the body's mass and principal moments (body axes taken as
// principal); its translational added mass from Lamb's integrals (fish/geometry/potential_flow.hpp).
// 2D: the ellipse with the body's Ixx = m b^2/4 and Iyy = m a^2/4 per metre of depth,
// M_a = rho pi diag(b^2, a^2).
//
// With `cfl`, max_dt reports cfl r / |v - u| (r: the smallest semi-axis), a stand-in for a flow
// solver's CFL limit. write_fields writes analytic_<frame>.vtp: one point per body at its origin
// with its velocity, drag and added-mass force (the state of the last accepted step).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fish/backend.h"
#include "fishkit_plugin_schema.h"
#include "plugin_api.hpp"
#include "point_vtp.hpp"
#include "fish/geometry/potential_flow.hpp"

struct fish_backend {
  int dimension = 3;
  double rho = 1000, c1 = 0, c2 = 0;
  bool added_mass = true;
  std::array<double, 3> current{0, 0, 0};
  double cfl = 0;                               // 0: no dt limit
  std::vector<std::array<double, 3>> added;     // diagonal of M_a, body frame
  std::vector<double> radius;                   // smallest semi-axis
  std::vector<std::array<double, 3>> velocity;  // accepted body-origin velocity, earth frame
  std::vector<std::array<double, 3>> trial;
  // What the trial and the accepted step give the fields: origin, drag and added-mass force.
  struct Point {
    std::array<double, 3> position{0, 0, 0}, velocity{0, 0, 0}, drag{0, 0, 0}, inertial{0, 0, 0};
  };
  std::vector<Point> trial_points, points;
  std::string error;
};

namespace {

fish_backend* create(const char* config_json, const fish_model_desc* model, char* error, size_t error_size) {
  try {
    const auto config = nlohmann::json::parse(config_json);
    auto* self = new fish_backend;
    self->dimension = model->dimension;
    self->rho = model->fluid_density;
    self->added_mass = config.value("added_mass", true);
    self->c1 = config.value("linear_drag", 0.0);
    self->c2 = config.value("quadratic_drag", 0.0);
    self->cfl = config.value("cfl", 0.0);
    if (config.contains("current"))
      for (int i = 0; i < 3; ++i) self->current[i] = config["current"][i].get<double>();
    for (int k = 0; k < model->body_count; ++k) {
      const fish_body_desc& b = model->bodies[k];
      std::array<double, 3> axes;
      if (!fish::potential_flow::equivalent_semi_axes(model->dimension, b.mass, b.inertia[0], b.inertia[4], b.inertia[8], axes)) {
        std::snprintf(error, error_size, "body %s has no equivalent ellipsoid (its inertia is not that of a solid)", b.name);
        delete self;
        return nullptr;
      }
      const auto added = model->dimension == 2 ? fish::potential_flow::ellipse(self->rho, axes[0], axes[1])
                                               : fish::potential_flow::ellipsoid(self->rho, axes[0], axes[1], axes[2]);
      const std::array<double, 3> ma = added.translation;
      self->radius.push_back(model->dimension == 2 ? std::min(axes[0], axes[1]) : std::min({axes[0], axes[1], axes[2]}));
      self->added.push_back(ma);
    }
    self->velocity.assign(model->body_count, {0, 0, 0});
    self->trial = self->velocity;
    self->points.assign(model->body_count, {});
    self->trial_points = self->points;
    return self;
  } catch (const std::exception& e) {
    std::snprintf(error, error_size, "%s", e.what());
    return nullptr;
  }
}

// R (body to earth) from the unit quaternion (w, x, y, z).
std::array<double, 9> rotation(const double q[4]) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

int solve(fish_backend* self, double, double dt, const fish_body_motion* motion, fish_wrench* loads) {
  for (std::size_t k = 0; k < self->added.size(); ++k) {
    const fish_body_motion& m = motion[k];
    fish_wrench w{};
    double rel[3], speed = 0;
    for (int i = 0; i < 3; ++i) rel[i] = m.linear_velocity[i] - self->current[i], speed += rel[i] * rel[i];
    speed = std::sqrt(speed);
    for (int i = 0; i < 3; ++i) w.force[i] = -self->c1 * rel[i] - self->c2 * speed * rel[i];
    fish_backend::Point& point = self->trial_points[k];
    for (int i = 0; i < 3; ++i)
      point.position[i] = m.position[i], point.velocity[i] = m.linear_velocity[i], point.drag[i] = w.force[i];
    if (self->added_mass) {
      // a (earth) -> body frame, times M_a, back to earth: F = -R M_a R^T a.
      const auto R = rotation(m.orientation);
      double a[3], ab[3];
      for (int i = 0; i < 3; ++i) a[i] = dt > 0 ? (m.linear_velocity[i] - self->velocity[k][i]) / dt : 0.0;  // dt = 0: the initial state
      for (int i = 0; i < 3; ++i) ab[i] = R[i] * a[0] + R[3 + i] * a[1] + R[6 + i] * a[2];
      for (int i = 0; i < 3; ++i) ab[i] *= self->added[k][i];
      for (int i = 0; i < 3; ++i) point.inertial[i] = -(R[3 * i] * ab[0] + R[3 * i + 1] * ab[1] + R[3 * i + 2] * ab[2]);
      for (int i = 0; i < 3; ++i) w.force[i] += point.inertial[i];
    }
    loads[k] = w;
    for (int i = 0; i < 3; ++i) self->trial[k][i] = m.linear_velocity[i];
  }
  return FISH_OK;
}

int accept(fish_backend* self) {
  self->velocity = self->trial;
  self->points = self->trial_points;
  return FISH_OK;
}

int max_dt(fish_backend* self, double* dt) {
  *dt = HUGE_VAL;
  if (self->cfl <= 0) return FISH_OK;
  for (std::size_t k = 0; k < self->velocity.size(); ++k) {
    double s = 0;
    for (int i = 0; i < 3; ++i) s += (self->velocity[k][i] - self->current[i]) * (self->velocity[k][i] - self->current[i]);
    if (s > 0) *dt = std::min(*dt, self->cfl * self->radius[k] / std::sqrt(s));
  }
  return FISH_OK;
}

// One VTK PolyData file per frame: a point per body at its origin with its forces.
int write_fields(fish_backend* self, const char* dir, int64_t frame) {
  const std::string path = fish::plugin::frame_file(dir, "analytic", frame, "vtp");
  std::vector<fish::plugin::Triple> at, velocity, drag, inertial;
  for (const auto& p : self->points)
    at.push_back(p.position), velocity.push_back(p.velocity), drag.push_back(p.drag), inertial.push_back(p.inertial);
  if (!fish::plugin::write_point_vtp(path, at, {{"velocity", velocity}, {"drag", drag}, {"added_mass_force", inertial}}))
    return self->error = fish::plugin::cannot_write(path), FISH_ERROR;
  return FISH_OK;
}

int save(fish_backend* self, const char* path) {
  errno = 0;
  std::FILE* f = std::fopen(path, "w");
  if (!f) return self->error = fish::plugin::cannot_write(path), FISH_ERROR;
  std::fprintf(f, "analytic 2 %zu\n", self->velocity.size());
  for (const auto& v : self->velocity) std::fprintf(f, "%a %a %a\n", v[0], v[1], v[2]);  // exact
  for (const auto& p : self->points)
    for (const auto* v : {&p.position, &p.velocity, &p.drag, &p.inertial}) std::fprintf(f, "%a %a %a\n", (*v)[0], (*v)[1], (*v)[2]);
  return fish::plugin::close_written(f) ? FISH_OK : (self->error = fish::plugin::cannot_write(path), FISH_ERROR);
}

int load(fish_backend* self, const char* path) {
  std::FILE* f = std::fopen(path, "r");
  std::size_t n = 0;
  int version = 0;
  if (!f || std::fscanf(f, "analytic %d %zu", &version, &n) != 2 || version != 2 || n != self->velocity.size()) {
    if (f) std::fclose(f);
    return self->error = std::string("not an analytic checkpoint for this model: ") + path, FISH_ERROR;
  }
  for (auto& v : self->velocity)
    if (std::fscanf(f, "%la %la %la", &v[0], &v[1], &v[2]) != 3) {
      std::fclose(f);
      return self->error = std::string("truncated checkpoint: ") + path, FISH_ERROR;
    }
  for (auto& p : self->points)
    for (auto* v : {&p.position, &p.velocity, &p.drag, &p.inertial})
      if (std::fscanf(f, "%la %la %la", &(*v)[0], &(*v)[1], &(*v)[2]) != 3) {
        std::fclose(f);
        return self->error = std::string("truncated checkpoint: ") + path, FISH_ERROR;
      }
  std::fclose(f);
  self->trial_points = self->points;
  self->trial = self->velocity;
  return FISH_OK;
}

// The added-mass estimate the coupling may place on the MBD side: diag(M_a) on the linear block.
int added_mass(fish_backend* self, int32_t body, double out[36]) {
  for (int i = 0; i < 36; ++i) out[i] = 0;
  if (!self->added_mass) return FISH_OK;
  for (int i = 0; i < 3; ++i) out[6 * i + i] = self->added[body][i];
  return FISH_OK;
}

const fish_backend_api api = {
    FISH_BACKEND_ABI_VERSION, sizeof(fish_backend_api), "analytic", "1.0.0",
    "test fluid with known answers: equivalent-ellipsoid added mass and drag", fishkit_plugin_config_schema,
    create, solve, accept, write_fields, save, load, added_mass, max_dt, fish::plugin::last_error<fish_backend>, fish::plugin::destroy<fish_backend>, nullptr, nullptr, nullptr,
};

}  // namespace

FISH_BACKEND_EXPORT(api)
