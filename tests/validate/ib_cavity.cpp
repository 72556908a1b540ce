// Validation (make validate): the lid-driven square cavity on the ib core, centre-line velocity
// profiles against Ghia, Ghia & Shin, J. Comput. Phys. 48 (1982) 387-411, Tables I and II (their
// 129 x 129 stream-function/vorticity multigrid solution). Arguments: Re, cells per side, tolerance.
// Prints one line per checked point (value, reference interval, pass/fail) and writes them as JSON
// entries to the file given (scripts/validation-report gathers them into report.json). The
// interval is ours: +- tolerance x the lid speed around Ghia's value (their solution is itself a
// second-order 129^2 one; high-resolution studies differ from it by up to about 0.01).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "flow.hpp"

using namespace fish::ib;

namespace {

struct Reference {
  std::vector<double> y, u, x, v;
};

// Ghia et al. 1982, Table I (u on the vertical line through the centre) and Table II (v on the
// horizontal one).
Reference ghia(int re) {
  if (re == 100)
    return {{1.0000, 0.9766, 0.9688, 0.9609, 0.9531, 0.8516, 0.7344, 0.6172, 0.5000, 0.4531, 0.2813, 0.1719, 0.1016, 0.0703, 0.0625, 0.0547, 0.0000},
            {1.0, 0.84123, 0.78871, 0.73722, 0.68717, 0.23151, 0.00332, -0.13641, -0.20581, -0.21090, -0.15662, -0.10150, -0.06434, -0.04775, -0.04192, -0.03717, 0.0},
            {1.0000, 0.9688, 0.9609, 0.9531, 0.9453, 0.9063, 0.8594, 0.8047, 0.5000, 0.2344, 0.2266, 0.1563, 0.0938, 0.0781, 0.0703, 0.0625, 0.0000},
            {0.0, -0.05906, -0.07391, -0.08864, -0.10313, -0.16914, -0.22445, -0.24533, 0.05454, 0.17527, 0.17507, 0.16077, 0.12317, 0.10890, 0.10091, 0.09233, 0.0}};
  return {{1.0000, 0.9766, 0.9688, 0.9609, 0.9531, 0.8516, 0.7344, 0.6172, 0.5000, 0.4531, 0.2813, 0.1719, 0.1016, 0.0703, 0.0625, 0.0547, 0.0000},
          {1.0, 0.65928, 0.57492, 0.51117, 0.46604, 0.33304, 0.18719, 0.05702, -0.06080, -0.10648, -0.27805, -0.38289, -0.29730, -0.22220, -0.20196, -0.18109, 0.0},
          {1.0000, 0.9688, 0.9609, 0.9531, 0.9453, 0.9063, 0.8594, 0.8047, 0.5000, 0.2344, 0.2266, 0.1563, 0.0938, 0.0781, 0.0703, 0.0625, 0.0000},
          {0.0, -0.21388, -0.27669, -0.33714, -0.39188, -0.51550, -0.42665, -0.31966, 0.02526, 0.32235, 0.33075, 0.37095, 0.32627, 0.30353, 0.29012, 0.27485, 0.0}};
}

}  // namespace

int main(int argc, char** argv) {
  const int re = argc > 1 ? std::atoi(argv[1]) : 100;
  const int n = argc > 2 ? std::atoi(argv[2]) : 64;
  const double tolerance = argc > 3 ? std::atof(argv[3]) : 0.02;
  const char* report = argc > 4 ? argv[4] : nullptr;
  const double nu = 1.0 / re;  // lid speed 1, side 1
  Flow<2> f(Grid<2>({n, n}, 1.0 / n), nu, {Boundary<2>::wall(), Boundary<2>::wall({0, 0}, {1, 0})});
  const Grid<2>& g = f.grid();
  // March to the steady state: until the velocity changes by less than 1e-6 per unit time.
  double t = 0, change = 1;
  Field before;
  while (t < 200 && change > 1e-6) {
    before = f.velocity().u[0];
    const double dt = f.stable_dt(0.4);
    const int steps = std::max(1, static_cast<int>(0.5 / dt));
    for (int s = 0; s < steps; ++s) f.step(0.5 / steps);
    t += 0.5;
    change = 0;
    for_each_cell(g, [&](const Cell<2>&, std::size_t k) { change = std::max(change, std::abs(f.velocity().u[0][k] - before[k]) / 0.5); });
  }
  std::printf("cavity Re %d, %d x %d cells, steady by t = %.1f (change %.1e per unit time)\n", re, n, n, t, change);
  // u on x = 1/2 (faces at x = i h: i = n/2), v on y = 1/2 (faces j = n/2), linear between samples.
  const auto& u = f.velocity().u[0];
  const auto& v = f.velocity().u[1];
  const auto u_at = [&](double y) {
    const double s = y / g.h - 0.5;  // cell-centre coordinate
    const int j = std::clamp(static_cast<int>(std::floor(s)), -1, n - 1);
    const double w = s - j;
    return (1 - w) * u[g.at({n / 2, j})] + w * u[g.at({n / 2, j + 1})];
  };
  const auto v_at = [&](double x) {
    const double s = x / g.h - 0.5;
    const int i = std::clamp(static_cast<int>(std::floor(s)), -1, n - 1);
    const double w = s - i;
    return (1 - w) * v[g.at({i, n / 2})] + w * v[g.at({i + 1, n / 2})];
  };
  const Reference r = ghia(re);
  int failed = 0;
  double worst = 0;
  nlohmann::json entries = nlohmann::json::array();
  for (std::size_t i = 0; i < r.y.size(); ++i)
    for (int which = 0; which < 2; ++which) {
      const double at = which == 0 ? r.y[i] : r.x[i];
      const double ref = which == 0 ? r.u[i] : r.v[i];
      const double value = which == 0 ? u_at(at) : v_at(at);
      const bool pass = std::abs(value - ref) <= tolerance;
      failed += !pass;
      worst = std::max(worst, std::abs(value - ref));
      std::printf("  %s(%s = %.4f) = %+.5f, Ghia %+.5f, interval [%+.5f, %+.5f]: %s\n", which == 0 ? "u" : "v",
                  which == 0 ? "y" : "x", at, value, ref, ref - tolerance, ref + tolerance, pass ? "pass" : "FAIL");
      entries.push_back({{"case", "lid-driven cavity Re " + std::to_string(re) + ", " + std::to_string(n) + "^2"},
                         {"quantity", std::string(which == 0 ? "u(0.5, " : "v(") + std::to_string(at) + (which == 0 ? ")" : ", 0.5)")},
                         {"value", value}, {"low", ref - tolerance}, {"high", ref + tolerance},
                         {"source", "Ghia, Ghia & Shin 1982, Tables I-II; interval: ours, +-" + std::to_string(tolerance) + " of the lid speed"},
                         {"pass", pass}});
    }
  std::printf("largest deviation %.4f of the lid speed; %d of %zu outside +-%.3f\n", worst, failed, 2 * r.y.size(), tolerance);
  if (report) {
    std::filesystem::create_directories(std::filesystem::path(report).parent_path());
    std::ofstream out(report);
    out << entries.dump(1) << "\n";
  }
  return failed ? 1 : 0;
}
