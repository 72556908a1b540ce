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

static void BM_TimeFunctionExpressionValue(benchmark::State& state) {
  ParamTable p;
  p.add("omega", 21.4);
  const auto f = TimeFunction::expression("0.94*sin(omega*t + 0.3)", p);
  double t = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.value(t));
    t += 1e-4;
  }
}
BENCHMARK(BM_TimeFunctionExpressionValue);

static void BM_TimeFunctionExpressionAcceleration(benchmark::State& state) {
  ParamTable p;
  p.add("omega", 21.4);
  const auto f = TimeFunction::expression("0.94*sin(omega*t + 0.3)", p);
  double t = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.acceleration(t));
    t += 1e-4;
  }
}
BENCHMARK(BM_TimeFunctionExpressionAcceleration);

static void BM_TimeFunctionSineLaw(benchmark::State& state) {
  const auto f = TimeFunction::sine(0.94, 21.4, 0.3, 0);
  double t = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.acceleration(t));
    t += 1e-4;
  }
}
BENCHMARK(BM_TimeFunctionSineLaw);

BENCHMARK_MAIN();
