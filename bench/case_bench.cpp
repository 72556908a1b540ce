// Benchmarks of the case language: how long reading a case takes, and how fast time functions
// evaluate (they are called per joint per step, and per fin ray per step).
#include <benchmark/benchmark.h>

#include <cmath>

#include "fish/backend/loader.hpp"
#include "fish/case/case.hpp"

using namespace fish::cases;

static void BM_LoadThreeLinkCase(benchmark::State& state) {
  LoadOptions o;
  o.backend_schemas = fish::backend::Registry::discover(fish::backend::plugin_search_path({})).config_schemas();
  const std::string file = std::string(FISHKIT_SOURCE_DIR) + "/examples/three-link/case.yaml";
  for (auto _ : state) benchmark::DoNotOptimize(load_case(file, o));
}
BENCHMARK(BM_LoadThreeLinkCase)->Unit(benchmark::kMillisecond);

namespace {
TimeFunction expression_law() {
  ParamTable p;
  p.add("omega", 21.4);
  return TimeFunction::expression("0.94*sin(omega*t + 0.3)", p);
}

// Evaluates what(f, t) at advancing t.
template <typename What>
void evaluate_along_t(benchmark::State& state, const TimeFunction& f, What what) {
  double t = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(what(f, t));
    t += 1e-4;
  }
}
}  // namespace

static void BM_TimeFunctionExpressionValue(benchmark::State& state) {
  evaluate_along_t(state, expression_law(), [](const TimeFunction& f, double t) { return f.value(t); });
}
BENCHMARK(BM_TimeFunctionExpressionValue);

static void BM_TimeFunctionExpressionAcceleration(benchmark::State& state) {
  evaluate_along_t(state, expression_law(), [](const TimeFunction& f, double t) { return f.acceleration(t); });
}
BENCHMARK(BM_TimeFunctionExpressionAcceleration);

static void BM_TimeFunctionSineLawAcceleration(benchmark::State& state) {
  evaluate_along_t(state, TimeFunction::sine(0.94, 21.4, 0.3, 0),
                   [](const TimeFunction& f, double t) { return f.acceleration(t); });
}
BENCHMARK(BM_TimeFunctionSineLawAcceleration);

BENCHMARK_MAIN();
