// The ib backend end to end (fishrun in-process: the multibody loop, the moving body's immersion,
// the flow step, the series): issue 7's benchmarks, a 2D case of 512 x 256 cells and a 3D case of
// 128 x 64 x 64, each with a body moving across a stream. Args: dimension, OpenMP threads, steps.
// Reports ns per cell per step (the target: <= 150 per core) and steps per second. And a swimmer
// whose fins deform (examples/pufferfish-flexible, the grid its README runs: 96 x 48 x 48, the
// fins' 9,300-vertex surfaces immersed anew each step) beside the same fish with rigid fins
// (examples/pufferfish): what immersing deforming surfaces costs. Args: deforming, threads, steps.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>
#include <sstream>

#include "fishrun_lib.hpp"

namespace {

// fishrun with args into dir, timed; the counters per cell-step and per step.
void time_fishrun(benchmark::State& state, const std::vector<std::string>& args, const std::filesystem::path& dir, double cells, long steps) {
  for (auto _ : state) {
    std::ostringstream out, err;
    if (fish::apps::fishrun_main(args, out, err) != 0) state.SkipWithError(err.str().c_str());
  }
  state.counters["ns_per_cell_step"] =
      benchmark::Counter(cells * static_cast<double>(steps) * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["steps_per_second"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate);
  std::filesystem::remove_all(dir);
}

// Arguments: dimension, threads, steps, and the pressure solver (0 multigrid, 1 fft).
void BM_IbEndToEnd(benchmark::State& state) {
  const long dimension = state.range(0), threads = state.range(1), steps = state.range(2), fft = state.range(3);
  const double cells = dimension == 2 ? 512.0 * 256 : 128.0 * 64 * 64;
  const auto dir = std::filesystem::temp_directory_path() / ("ib_bench_" + std::to_string(::getpid()));
  const std::vector<std::string> args = {std::string(FISHKIT_SOURCE_DIR) + "/bench/cases/ib-" + std::to_string(dimension) + "d.yaml",
                                         "-q", "--force", "-o", dir.string(), "--steps", std::to_string(steps),
                                         "-s", "backends.ib.threads=" + std::to_string(threads), "-s", "time.dt=0.001",
                                         "-s", std::string("backends.ib.pressure_solver=") + (fft ? "fft" : "multigrid")};
  time_fishrun(state, args, dir, cells, steps);
}
void BM_IbPufferfishFins(benchmark::State& state) {
  const long deforming = state.range(0), threads = state.range(1), steps = state.range(2);
  const double cells = 96.0 * 48 * 48;
  const auto dir = std::filesystem::temp_directory_path() / ("ib_bench_fins_" + std::to_string(::getpid()));
  const std::string example = deforming ? "pufferfish-flexible" : "pufferfish";
  const std::vector<std::string> args = {std::string(FISHKIT_SOURCE_DIR) + "/examples/" + example + "/case.yaml",
                                         "-q", "--force", "--backend", "ib", "-o", dir.string(), "--steps", std::to_string(steps),
                                         "-s", "backends.ib.threads=" + std::to_string(threads),
                                         "-s", "backends.ib.cells=[96, 48, 48]", "-s", "backends.ib.cell_size=0.004",
                                         "-s", "backends.ib.origin=[-0.2, -0.096, -0.096]", "-s", "backends.ib.follow=true",
                                         "-s", "backends.ib.boundaries={x: [outlet, inlet], y: [slip, slip], z: [slip, slip]}",
                                         "-s", "output.fields_every=0", "-s", "output.checkpoint_every=0"};
  time_fishrun(state, args, dir, cells, steps);
}
BENCHMARK(BM_IbPufferfishFins)->Args({0, 1, 50})->Args({1, 1, 50})->Args({0, 2, 50})->Args({1, 2, 50})->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

BENCHMARK(BM_IbEndToEnd)
    ->Args({2, 1, 100, 0})->Args({2, 2, 100, 0})->Args({3, 1, 20, 0})->Args({3, 2, 20, 0})
    ->Args({2, 1, 100, 1})->Args({2, 2, 100, 1})->Args({3, 1, 20, 1})->Args({3, 2, 20, 1})
    ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
