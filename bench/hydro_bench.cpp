// The hydro backend end to end (fishrun in-process, series written): the target is the
// pufferfish Case 2 (flexible fins), 30 cycles at dt = T/500 = 15,000 steps, in 0.5 s on one core.
// Arg: the fins' mesh resolution (0: the case's default, 192 points around a section; the fin
// meshes then have some 9,000 vertices each and both the fin-ray deformation and the blade
// panels scale with it); the threads of the blade panels (hydro's `threads`: a fin's panels in
// blocks of 2,048, so only the default resolution has more than one block). Wall time.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>
#include <sstream>

#include "fishrun_lib.hpp"

namespace {

std::vector<std::string> case2(const std::string& out, long resolution, long steps, long threads) {
  std::vector<std::string> args = {std::string(FISHKIT_SOURCE_DIR) + "/examples/pufferfish-flexible/case.yaml", "-q", "--force",
                                   "--backend", "hydro", "-o", out, "--steps", std::to_string(steps),
                                   "-s", "output.checkpoint_every=0", "-s", "backends.hydro.threads=" + std::to_string(threads)};
  if (resolution > 0)
    for (const char* fin : {"dorsal", "anal", "caudal"}) args.insert(args.end(), {"-s", std::string("bodies.") + fin + ".shape.resolution=" + std::to_string(resolution)});
  return args;
}

void BM_PufferfishCase2(benchmark::State& state) {
  const auto dir = std::filesystem::temp_directory_path() / ("hydro_bench_" + std::to_string(::getpid()));
  const long steps = state.range(1);
  for (auto _ : state) {
    std::ostringstream out, err;
    if (fish::apps::fishrun_main(case2(dir.string(), state.range(0), steps, state.range(2)), out, err) != 0) state.SkipWithError(err.str().c_str());
  }
  state.counters["steps_per_second"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate);
  std::filesystem::remove_all(dir);
}
// 30 cycles at the coarse resolutions; a shorter run at the default one (extrapolate per step).
BENCHMARK(BM_PufferfishCase2)->Args({8, 15000, 1})->Args({16, 15000, 1})->Args({0, 1000, 1})->Args({0, 1000, 2})
    ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
