// Multibody core benchmarks (make bench): one hybrid_dynamics evaluation and one RK4 step (four
// evaluations) for random trees of 2 to 40 bodies; the target is <= 2 us per RK4 step at
// 20 bodies.
#include <benchmark/benchmark.h>

#include "../tests/unit/mbd_random_model.hpp"
#include "fish/mbd/integrator.hpp"

namespace {

using namespace fish::mbd;

Model tree(int bodies) {
  testing::RandomTree o;
  o.bodies = bodies;
  o.seed = 7;
  return build_model(testing::random_tree(o));
}

void BM_HybridDynamics(benchmark::State& st) {
  const Model model = tree(static_cast<int>(st.range(0)));
  Data data(model);
  const State state = initial_state(model);
  for (auto _ : st) {
    hybrid_dynamics(model, data, state, 0.1);
    benchmark::DoNotOptimize(data.acceleration[0]);
  }
  st.counters["bodies"] = static_cast<double>(st.range(0));
}
BENCHMARK(BM_HybridDynamics)->Arg(2)->Arg(5)->Arg(10)->Arg(20)->Arg(40);

void BM_RK4Step(benchmark::State& st) {
  const Model model = tree(static_cast<int>(st.range(0)));
  Data data(model);
  State state = initial_state(model);
  double t = 0;
  for (auto _ : st) {
    rk4_step(model, data, state, t, 1e-4);
    t += 1e-4;
    benchmark::DoNotOptimize(state.twist);
  }
  st.counters["bodies"] = static_cast<double>(st.range(0));
}
BENCHMARK(BM_RK4Step)->Arg(2)->Arg(5)->Arg(10)->Arg(20)->Arg(40);

}  // namespace

BENCHMARK_MAIN();
