// Geometry benchmarks (make bench): signed-distance queries on a 20,000-triangle closed mesh
// (the target: >= 1e6 queries per second on one core), from points in the box around it,
// and from points near the surface (the immersed-boundary band, where queries are hardest).
#include <benchmark/benchmark.h>

#include <random>

#include "fish/geometry/distance.hpp"
#include "fish/geometry/mass.hpp"
#include "fish/geometry/shapes.hpp"

namespace {

using namespace fish::geometry;

// 142 around and 70 rings: 19,880 triangles.
const Mesh& body() {
  static const Mesh m = ellipsoid(0.11, 0.04, 0.03, 142);
  return m;
}

std::vector<Point> points(bool near_surface) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Point> p;
  for (int i = 0; i < 4096; ++i) {
    Point q(0.08 * u(rng), 0.03 * u(rng), 0.025 * u(rng));
    if (near_surface) {
      // On the ellipsoid's surface, moved by up to 1 mm along the radius.
      Point s(q.x() / 0.055, q.y() / 0.02, q.z() / 0.015);
      s.normalize();
      q = Point(0.055 * s.x(), 0.02 * s.y(), 0.015 * s.z()) * (1 + 0.02 * u(rng));
    }
    p.push_back(q);
  }
  return p;
}

void BM_SignedDistance(benchmark::State& st) {
  const DistanceField field(body());
  const auto pts = points(st.range(0) == 1);
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(field.signed_distance(pts[i++ & 4095]));
  }
  st.SetItemsProcessed(static_cast<int64_t>(st.iterations()));
  st.counters["triangles"] = static_cast<double>(body().triangles.size());
}
BENCHMARK(BM_SignedDistance)->Arg(0)->Arg(1)->ArgName("near_surface");

// A sweep over the cells of a 1 mm grid in a band around the surface, in memory order: what an
// immersed-boundary backend does each step.
void BM_SignedDistanceGridSweep(benchmark::State& st) {
  const DistanceField field(body());
  std::vector<Point> band;
  for (double x = -0.06; x <= 0.06; x += 0.001)
    for (double y = -0.025; y <= 0.025; y += 0.001)
      for (double z = -0.02; z <= 0.02; z += 0.001) {
        const double r = std::sqrt(x * x / (0.055 * 0.055) + y * y / (0.02 * 0.02) + z * z / (0.015 * 0.015));
        if (std::abs(r - 1) < 0.15) band.emplace_back(x, y, z);
      }
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(field.closest(band[i]).signed_distance);
    if (++i == band.size()) i = 0;
  }
  st.SetItemsProcessed(static_cast<int64_t>(st.iterations()));
  st.counters["band_points"] = static_cast<double>(band.size());
}
BENCHMARK(BM_SignedDistanceGridSweep);

void BM_BuildTree(benchmark::State& st) {
  for (auto _ : st) {
    DistanceField field(body());
    benchmark::DoNotOptimize(field.closed());
  }
}
BENCHMARK(BM_BuildTree)->Unit(benchmark::kMillisecond);

void BM_MassProperties(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(solid_properties(body(), 1000).inertia);
  st.SetItemsProcessed(static_cast<int64_t>(st.iterations() * body().triangles.size()));
}
BENCHMARK(BM_MassProperties);

}  // namespace

BENCHMARK_MAIN();
