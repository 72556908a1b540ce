// The hydro backend: reduced-order hydrodynamics, one model per body (hydro.hpp, ellipsoid.cpp,
// slender.cpp, blade.cpp), chosen in the case or from the body's shape.
#include "hydro.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <omp.h>

#include "fishkit_plugin_schema.h"
#include "plugin_api.hpp"
#include "point_vtp.hpp"
#include "fish/geometry/potential_flow.hpp"

using namespace fish::hydro;

struct fish_backend {
  Vec3 current = Vec3::Zero();
  bool panel_forces = false;
  bool panel_vtp = true;  // with panel_forces: the .vtp of the panels' forces too
  std::vector<std::string> names;
  std::vector<std::unique_ptr<Model>> models;  // null: no load
  std::vector<PointForce> points;              // of the last trial, when panel_forces
  std::vector<PointForce> accepted_points;
  std::vector<std::array<double, 2>> power, accepted_power;  // per body: into the fluid, by deformation
  std::string settings;  // the settings entry: each body's model, "auto" resolved; the threads
  std::string error;
};

namespace fish::hydro {

Motion motion_of(const fish_body_motion& b, const Vec3& current) {
  Motion m;
  const Eigen::Quaterniond q(b.orientation[0], b.orientation[1], b.orientation[2], b.orientation[3]);
  m.R = q.normalized().toRotationMatrix();
  m.origin = Vec3(b.position);
  m.current = current;
  m.velocity = Vec3(b.linear_velocity) - current;
  m.omega = Vec3(b.angular_velocity);
  m.vertices = b.vertex_positions;
  m.vertex_velocities = b.vertex_velocities;
  return m;
}

std::string automatic_model(const BodyGeometry& g) {
  if (g.dimension == 2) return "ellipsoid";
  std::array<double, 3> axes;
  if (!potential_flow::equivalent_semi_axes(3, g.mass, g.inertia(0, 0), g.inertia(1, 1), g.inertia(2, 2), axes))
    return g.elements.empty() ? "none" : "blade";
  std::sort(axes.begin(), axes.end(), std::greater<>());
  if (axes[2] < 0.1 * axes[1]) return g.elements.empty() ? "ellipsoid" : "blade";
  if (axes[0] >= 3 * axes[1] && !g.elements.empty()) return "slender";
  return "ellipsoid";
}

}  // namespace fish::hydro

namespace {

Coefficients coefficients(const nlohmann::json& j, Coefficients c) {
  if (j.contains("drag_coefficient")) c.drag = j["drag_coefficient"].get<double>();
  c.friction = j.value("friction_coefficient", c.friction);
  c.angular_drag = j.value("angular_drag_coefficient", c.angular_drag);
  c.blade_scale = j.value("blade_scale", c.blade_scale);
  c.added_mass = j.value("added_mass", c.added_mass);
  if (j.contains("rotational_lift")) {
    c.rotational_chord = j["rotational_lift"].at("chord").get<double>();
    c.pitch_axis = j["rotational_lift"].value("pitch_axis", 0.25);
  }
  return c;
}

BodyGeometry geometry(const fish_model_desc* model, int k) {
  const fish_body_desc& b = model->bodies[k];
  BodyGeometry g;
  g.name = b.name;
  g.dimension = model->dimension;
  g.mass = b.mass;
  g.center_of_mass = Vec3(b.center_of_mass);
  for (int i = 0; i < 9; ++i) g.inertia(i / 3, i % 3) = b.inertia[i];
  for (int64_t i = 0; i < b.mesh.vertex_count; ++i) g.vertices.emplace_back(b.mesh.vertices + 3 * i);
  const int per = b.mesh.dimension == 2 ? 2 : 3;
  for (int64_t e = 0; e < b.mesh.element_count; ++e)
    g.elements.emplace_back(b.mesh.elements + per * e, b.mesh.elements + per * (e + 1));
  g.deforming = b.deforming != 0;
  g.tail = true;
  for (int j = 0; j < model->body_count; ++j)
    if (model->bodies[j].parent == k) g.tail = false;
  return g;
}

fish_backend* create(const char* config_json, const fish_model_desc* model, char* error, size_t error_size) {
  try {
    const auto config = nlohmann::json::parse(config_json);
    if (const int threads = config.value("threads", 0); threads > 0) omp_set_num_threads(threads);
    auto self = std::make_unique<fish_backend>();
    if (config.contains("current"))
      for (int i = 0; i < 3; ++i) self->current[i] = config["current"][i].get<double>();
    self->panel_forces = config.value("panel_forces", false);
    self->panel_vtp = config.value("panel_vtp", true);
    const Coefficients defaults = coefficients(config, Coefficients{});
    const int stations = config.value("stations", 24);
    const auto bodies = config.value("bodies", nlohmann::json::object());
    for (auto it = bodies.begin(); it != bodies.end(); ++it) {
      bool found = false;
      for (int k = 0; k < model->body_count; ++k) found = found || it.key() == model->bodies[k].name;
      if (!found) throw std::invalid_argument("bodies." + it.key() + ": the model has no body of that name");
    }
    nlohmann::json chosen = nlohmann::json::object();
    for (int k = 0; k < model->body_count; ++k) {
      const BodyGeometry g = geometry(model, k);
      const nlohmann::json own = bodies.value(g.name, nlohmann::json::object());
      const Coefficients c = coefficients(own, defaults);
      std::string kind = own.value("model", "auto");
      if (kind == "auto") kind = automatic_model(g);
      if (kind == "slender" && g.dimension == 2)
        throw std::invalid_argument("bodies." + g.name + ".model: the slender model is 3D (a 2D body uses the ellipse)");
      self->names.push_back(g.name);
      chosen[g.name] = kind;
      if (kind == "ellipsoid") self->models.push_back(make_ellipsoid(g, model->fluid_density, c));
      else if (kind == "slender") self->models.push_back(make_slender(g, model->fluid_density, c, stations));
      else if (kind == "blade") self->models.push_back(make_blade(g, model->fluid_density, c));
      else self->models.push_back(nullptr);
    }
    self->settings = nlohmann::json{{"models", chosen}, {"threads", omp_get_max_threads()}}.dump();
    return self.release();
  } catch (const std::exception& e) {
    std::snprintf(error, error_size, "%s", e.what());
    return nullptr;
  }
}

int solve(fish_backend* self, double, double dt, const fish_body_motion* motion, fish_wrench* loads) {
  try {
    self->points.clear();
    self->power.assign(self->models.size(), {0, 0});
    for (std::size_t k = 0; k < self->models.size(); ++k) {
      loads[k] = fish_wrench{};
      if (!self->models[k]) continue;
      // The panels' forces only where a file shows them (panel_vtp), not into every checkpoint.
      const Load l = self->models[k]->solve(motion_of(motion[k], self->current), dt,
                                            self->panel_forces && self->panel_vtp ? &self->points : nullptr);
      self->power[k] = {l.power, l.deformation_power};
      for (int i = 0; i < 3; ++i) loads[k].force[i] = l.force[i], loads[k].moment[i] = l.moment[i];
    }
    return FISH_OK;
  } catch (const std::exception& e) {
    self->error = e.what();
    return FISH_ERROR;
  }
}

const char* settings(fish_backend* self) { return self->settings.c_str(); }

int accept(fish_backend* self) {
  for (auto& m : self->models)
    if (m) m->accept();
  self->accepted_points = self->points;
  self->accepted_power = self->power;
  return FISH_OK;
}

// With panel_forces: hydro_NNNNNN.vtp, a point per strip, panel or body with its force, and
// hydro_NNNNNN.csv, each body's power into the fluid and the part through its deformation (W;
// 2D: W/m), at the accepted step.
int write_power(fish_backend* self, const char* dir, int64_t frame) {
  const std::string path = fish::plugin::frame_file(dir, "hydro", frame, "csv");
  if (!fish::plugin::write_power_csv(path, self->names, self->accepted_power))
    return self->error = fish::plugin::cannot_write(path), FISH_ERROR;
  return FISH_OK;
}

int write_fields(fish_backend* self, const char* dir, int64_t frame) {
  if (!self->panel_forces) return FISH_OK;
  if (write_power(self, dir, frame) != FISH_OK) return FISH_ERROR;
  if (!self->panel_vtp) return FISH_OK;
  const std::string path = fish::plugin::frame_file(dir, "hydro", frame, "vtp");
  std::vector<fish::plugin::Triple> at, force;
  for (const auto& p : self->accepted_points)
    at.push_back({p.position.x(), p.position.y(), p.position.z()}), force.push_back({p.force.x(), p.force.y(), p.force.z()});
  // Binary: a panel-force frame is 55,867 points for the flexible pufferfish.
  if (!fish::plugin::write_point_vtp(path, at, {{"force", force}}, fish::plugin::VtpEncoding::binary))
    return self->error = fish::plugin::cannot_write(path), FISH_ERROR;
  return FISH_OK;
}

// Checkpoint: "hydro 1 <bodies>", then per body its state length and the numbers in %a (exact),
// then the accepted point forces (for panel_forces output after a resume).
int save(fish_backend* self, const char* path) {
  errno = 0;
  std::FILE* f = std::fopen(path, "w");
  if (!f) return self->error = fish::plugin::cannot_write(path), FISH_ERROR;
  std::fprintf(f, "hydro 1 %zu\n", self->models.size());
  for (const auto& m : self->models) {
    const std::vector<double> s = m ? m->state() : std::vector<double>{};
    std::fprintf(f, "%zu", s.size());
    for (double x : s) std::fprintf(f, " %a", x);
    std::fprintf(f, "\n");
  }
  std::fprintf(f, "%zu\n", self->accepted_power.size());
  for (const auto& p : self->accepted_power) std::fprintf(f, "%a %a\n", p[0], p[1]);
  std::fprintf(f, "%zu\n", self->accepted_points.size());
  for (const auto& p : self->accepted_points)
    std::fprintf(f, "%a %a %a %a %a %a\n", p.position.x(), p.position.y(), p.position.z(), p.force.x(), p.force.y(), p.force.z());
  return fish::plugin::close_written(f) ? FISH_OK : (self->error = fish::plugin::cannot_write(path), FISH_ERROR);
}

int load(fish_backend* self, const char* path) {
  std::FILE* f = std::fopen(path, "r");
  auto fail = [&](const std::string& why) {
    if (f) std::fclose(f);
    self->error = why + ": " + path;
    return FISH_ERROR;
  };
  std::size_t n = 0;
  int version = 0;
  if (!f || std::fscanf(f, "hydro %d %zu", &version, &n) != 2 || version != 1 || n != self->models.size())
    return fail("not a hydro checkpoint for this model");
  try {
    for (auto& m : self->models) {
      std::size_t len = 0;
      if (std::fscanf(f, "%zu", &len) != 1) return fail("truncated checkpoint");
      std::vector<double> s(len);
      for (double& x : s)
        if (std::fscanf(f, "%la", &x) != 1) return fail("truncated checkpoint");
      if (m) m->set_state(s);
    }
    std::size_t nw = 0;
    if (std::fscanf(f, "%zu", &nw) != 1) return fail("truncated checkpoint");
    self->accepted_power.assign(nw, {0, 0});
    for (auto& p : self->accepted_power)
      if (std::fscanf(f, "%la %la", &p[0], &p[1]) != 2) return fail("truncated checkpoint");
    std::size_t np = 0;
    if (std::fscanf(f, "%zu", &np) != 1) return fail("truncated checkpoint");
    self->accepted_points.assign(np, PointForce{Vec3::Zero(), Vec3::Zero()});
    for (auto& p : self->accepted_points)
      if (std::fscanf(f, "%la %la %la %la %la %la", &p.position.x(), &p.position.y(), &p.position.z(), &p.force.x(), &p.force.y(),
                      &p.force.z()) != 6)
        return fail("truncated checkpoint");
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  std::fclose(f);
  return FISH_OK;
}

int added_mass(fish_backend* self, int32_t body, double out[36]) {
  const Mat6 m = self->models[static_cast<std::size_t>(body)] ? self->models[static_cast<std::size_t>(body)]->added_mass() : Mat6::Zero();
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) out[6 * i + j] = m(i, j);
  return FISH_OK;
}

int power(fish_backend* self, double* out) {
  for (const auto& p : self->accepted_power) *out++ = p[0], *out++ = p[1];
  return FISH_OK;
}

const fish_backend_api api = {
    FISH_BACKEND_ABI_VERSION, sizeof(fish_backend_api), "hydro", "1.0.0",
    "reduced-order hydrodynamics: ellipsoid, slender-body (Lighthill) and blade-element models", fishkit_plugin_config_schema,
    create, solve, accept, write_fields, save, load, added_mass, nullptr, fish::plugin::last_error<fish_backend>, fish::plugin::destroy<fish_backend>, nullptr, settings, power,
};

}  // namespace

FISH_BACKEND_EXPORT(api)
