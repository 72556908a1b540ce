// Validation (make validate): the observed order of the ib core's velocity error over three grids
// on exact solutions of the incompressible Navier-Stokes equations in periodic boxes (issue 7:
// at least 1.8 over three grids; the scheme is second order in space and time, flow.hpp):
//
//   2D Taylor-Green vortex (Taylor & Green, Proc. R. Soc. A 158 (1937) 499), on [0, 2 pi]^2:
//     u = U0 + sin(x - U0 t) cos y e^(-2 nu t),  v = -cos(x - U0 t) sin y e^(-2 nu t),
//     with U0 = 0 (at rest), U0 = 1 (carried through the box by a uniform stream), and U0 = 1
//     in a grid that follows the stream (the translating frame's convection, flow.hpp);
//   3D Arnold-Beltrami-Childress flow (Dombre et al., J. Fluid Mech. 167 (1986) 353), on
//     [0, 2 pi]^3: u = (A sin z + C cos y, B sin x + A cos z, C sin y + B cos x) e^(-nu t), a
//     Beltrami field (curl u = u, so (u . grad) u = grad |u|^2 / 2 is taken up by the pressure)
//     of unit wavenumbers (lap u = -u): exact, with every component varying along every axis.
//
// Each case runs to t = 1 with nu = 0.01 (Re = 100 on the unit length, the vortices' speed 1) and
// dt = 0.2 h / max|u| at t = 0 (so the time step's error falls with h^2 as the grid's does), with
// each pressure solver (fft: transforms; multigrid, to 1e-10 of max |div u*|). The error is the
// largest over every face of every component. Prints one line a grid and a check (value,
// interval, pass/fail) and writes the checks as JSON entries to the file given
// (scripts/validation-report gathers them into report.json). Argument: that file (optional).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "exact_flow.hpp"
#include "flow.hpp"

using namespace fish::ib;

namespace {

constexpr double nu = 0.01, end = 1.0, cfl = 0.2;
constexpr double A = 1, B = 1, C = 1;  // the ABC flow's amplitudes

// The largest face error at `end` on n cells a side, the grid following at frame_velocity.
template <int D>
double error_after(int n, const exact::Field<D>& field, double speed, double frame_velocity, PressureSolver solver) {
  Cell<D> cells;
  cells.fill(n);
  Flow<D> f(Grid<D>(cells, 2 * M_PI / n), nu, {}, 1e-10, solver);
  f.set_frame_velocity(frame_velocity);
  return exact::largest_error_after<D>(f, field, end, speed, cfl);
}

struct Check {
  std::string name;
  std::function<double(int n, PressureSolver solver)> error;
  std::array<int, 3> grids;
};

}  // namespace

int main(int argc, char** argv) {
  const char* report = argc > 1 ? argv[1] : nullptr;
  const auto taylor_green = [](double u0) { return exact::taylor_green<2>(nu, u0); };
  const exact::Field<3> abc = [](int d, const std::array<double, 3>& x, double t) {
    const double decay = std::exp(-nu * t);
    if (d == 0) return (A * std::sin(x[2]) + C * std::cos(x[1])) * decay;
    if (d == 1) return (B * std::sin(x[0]) + A * std::cos(x[2])) * decay;
    return (C * std::sin(x[1]) + B * std::cos(x[0])) * decay;
  };
  // max|u| at t = 0, for the time step: 1 for the vortex at rest, 2 carried (U0 + 1), A + C = 2
  // for the ABC flow (each component the sum of two unit waves).
  const std::vector<Check> checks = {
      {"2D Taylor-Green vortex", [&](int n, PressureSolver s) { return error_after<2>(n, taylor_green(0), 1, 0, s); }, {32, 64, 128}},
      {"2D Taylor-Green vortex in a uniform stream", [&](int n, PressureSolver s) { return error_after<2>(n, taylor_green(1), 2, 0, s); }, {32, 64, 128}},
      {"2D Taylor-Green vortex in a uniform stream, the grid following it",
       [&](int n, PressureSolver s) { return error_after<2>(n, taylor_green(1), 2, 1, s); }, {32, 64, 128}},
      {"3D ABC flow", [&](int n, PressureSolver s) { return error_after<3>(n, abc, 2, 0, s); }, {16, 32, 64}},
  };
  const double low = 1.8, high = 1e9;  // issue 7's bound; no upper one
  const std::string source = "exact solutions (Taylor & Green 1937; ABC flow, Dombre et al. 1986); bound: issue 7, order >= 1.8 over three grids";
  nlohmann::json entries = nlohmann::json::array();
  int failed = 0;
  for (const Check& c : checks)
    for (const PressureSolver solver : {PressureSolver::fft, PressureSolver::multigrid}) {
      const std::string name = c.name + (solver == PressureSolver::fft ? ", fft" : ", multigrid");
      std::array<double, 3> e;
      for (int i = 0; i < 3; ++i) {
        e[static_cast<std::size_t>(i)] = c.error(c.grids[static_cast<std::size_t>(i)], solver);
        std::printf("%s, %d cells a side: largest velocity error at t = %g: %.4e\n", name.c_str(), c.grids[static_cast<std::size_t>(i)], end, e[static_cast<std::size_t>(i)]);
      }
      for (int i = 1; i < 3; ++i) {
        const int coarse = c.grids[static_cast<std::size_t>(i - 1)], fine = c.grids[static_cast<std::size_t>(i)];
        const double order = std::log(e[static_cast<std::size_t>(i - 1)] / e[static_cast<std::size_t>(i)]) / std::log(static_cast<double>(fine) / coarse);
        const bool pass = order >= low && order <= high;
        failed += !pass;
        const std::string quantity = "order_" + std::to_string(coarse) + "_" + std::to_string(fine);
        std::printf("  %s, %s: %.4f, interval [%.1f, inf): %s\n", name.c_str(), quantity.c_str(), order, low, pass ? "pass" : "FAIL");
        entries.push_back({{"case", name}, {"quantity", quantity}, {"value", order}, {"low", low}, {"high", high}, {"source", source}, {"pass", pass}});
      }
    }
  if (report) {
    std::filesystem::create_directories(std::filesystem::path(report).parent_path());
    std::ofstream out(report);
    out << entries.dump(1) << "\n";
  }
  return failed ? 1 : 0;
}
