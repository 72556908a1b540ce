// The vacuum backend: no fluid, every hydrodynamic load is zero.
// It still honours the whole contract (trial/accept, fields, checkpoints) so that the pipeline
// and restart logic can be tested without a fluid solver.
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "fish/backend.h"
#include "fishkit_plugin_schema.h"
#include "plugin_api.hpp"
#include "point_vtp.hpp"

struct fish_backend {
  int body_count = 0;
  long accepted_steps = 0;
  std::string error;
};

namespace {

fish_backend* create(const char* /*config_json*/, const fish_model_desc* model, char* error,
                     size_t error_size) {
  if (!model || model->body_count < 1) {
    std::snprintf(error, error_size, "the model has no bodies");
    return nullptr;
  }
  auto* self = new fish_backend;
  self->body_count = model->body_count;
  return self;
}

int solve(fish_backend* self, double, double, const fish_body_motion*, fish_wrench* loads) {
  for (int i = 0; i < self->body_count; ++i) loads[i] = fish_wrench{};
  return FISH_OK;
}

int accept(fish_backend* self) {
  ++self->accepted_steps;
  return FISH_OK;
}

int write_fields(fish_backend*, const char*, int64_t) { return FISH_OK; }  // no fields

int save(fish_backend* self, const char* path) {
  errno = 0;
  std::ofstream out(path, std::ios::binary);
  out << "vacuum 1 " << self->body_count << ' ' << self->accepted_steps << '\n';
  out.close();
  if (!out) {
    self->error = fish::plugin::cannot_write(path);
    return FISH_ERROR;
  }
  return FISH_OK;
}

int load(fish_backend* self, const char* path) {
  std::ifstream in(path, std::ios::binary);
  std::string tag;
  int version = 0, bodies = 0;
  long steps = 0;
  if (!(in >> tag >> version >> bodies >> steps) || tag != "vacuum" || version != 1) {
    self->error = std::string("not a vacuum checkpoint: ") + path;
    return FISH_ERROR;
  }
  if (bodies != self->body_count) {
    self->error = "checkpoint has " + std::to_string(bodies) + " bodies, the model " +
                  std::to_string(self->body_count);
    return FISH_ERROR;
  }
  self->accepted_steps = steps;
  return FISH_OK;
}

int added_mass(fish_backend*, int32_t, double out[36]) {
  std::memset(out, 0, 36 * sizeof(double));
  return FISH_OK;
}

const fish_backend_api api = {
    FISH_BACKEND_ABI_VERSION,
    sizeof(fish_backend_api),
    "vacuum",
    "1.0.0",
    "no fluid: every hydrodynamic load is zero",
    fishkit_plugin_config_schema,
    create,
    solve,
    accept,
    write_fields,
    save,
    load,
    added_mass,
    nullptr,
    fish::plugin::last_error<fish_backend>,
    fish::plugin::destroy<fish_backend>,
    nullptr,
    nullptr,
    nullptr,
};

}  // namespace

FISH_BACKEND_EXPORT(api)
