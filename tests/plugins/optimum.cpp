// A test backend whose loads are a known function of two numbers in its case section: the
// reference body (case order 0) gets Fx = f(x, y) - x and every other body shares Fx = x, so that
// the total force is F_T = f(x, y) = 1 - (x - 0.3)^2 - 2 (y + 0.2)^2 (largest, 1, at x = 0.3,
// y = -0.2) and the propulsive force F_P = x. With x above fail_above the run fails
// (FISH_UNSTABLE), as a blown-up evaluation of an optimisation would. Its settings entry says how
// many OpenMP threads its run may use (fishopt's share per start). fishopt's tests use it.
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>
#include <omp.h>

#include "fish/backend.h"
#include "fishkit_plugin_schema.h"
#include "stateless_plugin.hpp"

struct fish_backend {
  int bodies = 0;
  double x = 0, y = 0, fail_above = 0.9;
  std::string error, settings;
};

namespace {

fish_backend* create(const char* config_json, const fish_model_desc* model, char*, size_t) {
  const auto config = nlohmann::json::parse(config_json);
  auto* self = new fish_backend;
  self->bodies = model->body_count;
  self->x = config.value("x", 0.0);
  self->y = config.value("y", 0.0);
  self->fail_above = config.value("fail_above", 0.9);
  self->settings = nlohmann::json{{"threads", omp_get_max_threads()}}.dump();
  return self;
}

int solve(fish_backend* self, double, double, const fish_body_motion*, fish_wrench* loads) {
  for (int i = 0; i < self->bodies; ++i) loads[i] = fish_wrench{};
  if (self->x > self->fail_above) {
    char message[128];
    std::snprintf(message, sizeof message, "x = %g is above fail_above = %g: the test flow diverged", self->x, self->fail_above);
    self->error = message;
    return FISH_UNSTABLE;
  }
  const double f = 1 - (self->x - 0.3) * (self->x - 0.3) - 2 * (self->y + 0.2) * (self->y + 0.2);
  const double propulsive = self->bodies > 1 ? self->x : 0;
  loads[0].force[0] = f - propulsive;
  for (int i = 1; i < self->bodies; ++i) loads[i].force[0] = propulsive / (self->bodies - 1);
  return FISH_OK;
}

int accept(fish_backend*) { return FISH_OK; }

const char* settings(fish_backend* self) { return self->settings.c_str(); }

const fish_backend_api api = [] {
  fish_backend_api a = fish::test_plugin::table(
      "optimum", "test: loads that are a known function of x and y (fishopt's tests)", fishkit_plugin_config_schema,
      create, solve, accept);
  a.settings = settings;
  return a;
}();

}  // namespace

FISH_BACKEND_EXPORT(api)
