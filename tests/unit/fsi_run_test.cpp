// The coupled time loop (libs/fsi/src/run.cpp, coupling.cpp) on the analytic test backend: a light
// cylinder (density ratio 0.5) coasting against linear drag. Its ideal-fluid added mass is
// m_a = rho_f pi r^2 = 2 m, so the exact solution is v = v0 exp(-c1 t / (m + m_a)).
// Explicit coupling sees the added mass one step late: the velocity differences grow by m_a/m = 2
// per step and the run blows up. Implicit coupling converges, each step, to the implicit-Euler
// update (m + m_a)(v1 - v0)/dt = -c1 v1 of the backend's finite-difference acceleration, whose
// global error against the exponential is about lambda^2 dt t / 2 (lambda = c1 / (m + m_a)).
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <fstream>
#include <numbers>
#include <sstream>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "file_bytes.hpp"
#include "fishrun_lib.hpp"
#include "fsi_fixture.hpp"
#include "last_series_row.hpp"
#include "temp_path.hpp"

namespace {

namespace fs = std::filesystem;

struct RunResult {
  int code;
  std::string err;
  std::vector<std::vector<double>> rows;
  std::vector<std::string> columns;
  std::string meta;  // meta.json's text
  double column(std::size_t row, const std::string& name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    return rows.at(row).at(static_cast<std::size_t>(it - columns.begin()));
  }
};

RunResult run_text(const std::string& text, const std::string& name, const std::function<void(const fs::path&)>& inspect = {}) {
  const fs::path dir = fs::temp_directory_path() / ("fsi_run_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "case.yaml") << text;
  std::ostringstream out, err;
  RunResult r;
  r.code = fish::apps::fishrun_main({(dir / "case.yaml").string(), "-q", "-o", (dir / "run").string()}, out, err);
  r.err = err.str();
  std::ifstream series(dir / "run" / "series.csv");
  std::string line;
  if (std::getline(series, line)) {
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) r.columns.push_back(c);
    std::getline(series, line);  // units
    while (std::getline(series, line)) {
      std::stringstream v(line);
      std::vector<double> row;
      for (std::string c; std::getline(v, c, ',');) row.push_back(std::stod(c));
      r.rows.push_back(row);
    }
  }
  r.meta = fish::test::file_bytes(dir / "run" / "meta.json");
  if (inspect) inspect(dir / "run");
  fs::remove_all(dir);
  return r;
}

RunResult run_case(const std::string& coupling, double dt, const std::string& name) {
  std::ostringstream text;
  text << "name: light\ndimension: 2\nfluid: {density: 1000}\n"
       << "time: {dt: " << dt << ", end: 0.5}\n"
       << "bodies:\n  - {name: B, density: 500, shape: {ellipse: {length: 0.1, width: 0.1}}}\n"
       << "reference: {body: B, initial: {velocity: [0.1, 0, 0]}}\n"
       << "backend: analytic\nbackends: {analytic: {linear_drag: 2.0}}\n"
       << "coupling: " << coupling << "\n";
  return run_text(text.str(), name);
}

// The resume tests' folder, with the light cylinder coasting against linear drag as case.yaml
// (time.end `end`; `more`: further top-level lines).
fs::path resume_folder(const std::string& name, double end, const std::string& more = "") {
  const fs::path dir = fish::fsi::test::fresh_dir("fsi_run_test", name);
  std::ofstream(dir / "case.yaml") << "name: " << name << "\ndimension: 2\nfluid: {density: 1000}\ntime: {dt: 0.01, end: " << end
                                   << "}\nbodies:\n  - {name: B, density: 500, shape: {ellipse: {length: 0.1, width: 0.1}}}\n"
                                      "reference: {body: B, initial: {velocity: [0.1, 0, 0]}}\n"
                                      "backend: analytic\nbackends: {analytic: {linear_drag: 2.0}}\n"
                                   << more;
  return dir;
}

// fishrun with args, expected to succeed; its standard error.
std::string fishrun_ok(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  EXPECT_EQ(fish::apps::fishrun_main(args, out, err), 0) << err.str();
  return err.str();
}

// m and m_a per metre of depth of the 256-gon the ellipse shape is meshed as; the analytic backend
// takes its equivalent ellipse from the mass properties, so both see the same polygon.
double decay_rate() {
  const double r = 0.05, n = 256;
  const double area = 0.5 * n * r * r * std::sin(2 * std::numbers::pi / n);
  return 2.0 / (500 * area + 1000 * std::numbers::pi * r * r * (area / (std::numbers::pi * r * r)));
}

// ... and the loop says why before the numbers overflow: the load swings from step to step and
// grows (libs/fsi/src/jitter.cpp), a warning kept in meta.json, and the failure names it. The
// stable runs below warn of nothing of the kind.
TEST(FsiRun, ExplicitCouplingOfALightBodyDiverges) {
  const RunResult r = run_case("{scheme: explicit, added_mass: none}", 1e-3, "explicit");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("not finite"), std::string::npos) << r.err;
  EXPECT_NE(r.meta.find(": the load on body 'B' swings over a few steps and grows"), std::string::npos) << r.meta;
  EXPECT_NE(r.meta.find("coupling.scheme: implicit holds it"), std::string::npos) << r.meta;
  const std::size_t named = r.err.find("; the coupling instability warned of at step ");
  EXPECT_NE(named, std::string::npos) << r.err;
  EXPECT_LT(r.err.find("not finite"), named) << r.err;
}

// A multibody step whose state comes out not finite stops the run there, named as the loop's own
// failure with its step, before the backend is handed it: a passive joint of stiffness 1e9 N m on
// links of 0.1 m (its mode about 1e5 rad/s, far past RK4's limit at dt = 0.01 s) overflows in a few
// steps, and the probe backend (tests/plugins/probe.cpp), which refuses a pose that is not finite,
// must never see it (before 2026-12-24 the run ended "backend 'probe' solve: a pose is not finite",
// and ib's "body B0 (at nan, nan) lies wholly outside the grid").
TEST(FsiRun, AMultibodyStateThatIsNotFiniteStopsTheRunBeforeTheBackendSeesIt) {
  const fs::path dir = fish::test::temp_folder("fsi_run_not_finite");
  std::ofstream(dir / "case.yaml")
      << "name: stiff\ndimension: 2\ntime: {dt: 0.01, end: 1}\nbodies:\n"
         "  - {name: B0, density: 1000, shape: {ellipse: {length: 0.1, width: 0.02}}}\n"
         "  - {name: B1, density: 1000, shape: {ellipse: {length: 0.1, width: 0.02}}}\n"
         "  - {name: B2, density: 1000, shape: {ellipse: {length: 0.1, width: 0.02}}}\n"
         "joints:\n"
         "  - {name: J1, parent: B0, child: B1, origin: [-0.06, 0, 0], child_origin: [0.06, 0, 0], actuated: {angle: \"0.3*sin(2*pi*t)\"}}\n"
         "  - {name: J2, parent: B1, child: B2, origin: [-0.06, 0, 0], child_origin: [0.06, 0, 0], passive: {stiffness: 1e9}}\n"
         "reference: {body: B0}\nbackend: probe\n";
  std::ostringstream out, err;
  const int code = fish::apps::fishrun_main(
      {(dir / "case.yaml").string(), "-q", "--plugin-path", FISHKIT_TEST_PLUGIN_DIR, "-o", (dir / "run").string()}, out, err);
  EXPECT_EQ(code, 1);
  EXPECT_EQ(err.str().rfind("fishrun: error: step ", 0), 0u) << err.str();
  EXPECT_NE(err.str().find(" s: the reference body's state is not finite; the run stops here"), std::string::npos) << err.str();
  EXPECT_EQ(err.str().find("probe"), std::string::npos) << err.str();
  const nlohmann::json meta = nlohmann::json::parse(fish::test::file_bytes(dir / "run" / "meta.json"));
  EXPECT_EQ(meta["status"], "failed");
  EXPECT_NE(meta["failure"].get<std::string>().find("is not finite"), std::string::npos) << meta["failure"];
}

// A backend's load is its mean over the step in the earth frame: a body spinning at 3 rad/s
// under the optimum test backend's constant earth-frame force (tests/plugins/optimum.cpp, one
// body: F = (0.83, 0, 0) N/m, no moment) gains the impulse F t, with either coupling, to RK4's
// own error in the turning frame (fourth order: measured 1.1e-8 of F t at dt = 0.01, 6.6e-10 at
// 0.005, 4.1e-11 at 0.0025; bound 1e-7). Until 2026-12-25 the loads were held over a step in the
// body frames of its start, so the force turned with the body within each RK4 step (by
// omega dt / 2 on average): the momentum after 1 s then missed F t by 1.5 % of it along y and
// 0.015 % along x at dt = 0.01, at first order in dt (0.75 % and 0.004 % at 0.005; measured with
// that code).
TEST(FsiRun, ABodyTurningUnderAConstantEarthFrameLoadGainsExactlyItsImpulse) {
  for (const char* scheme : {"explicit", "implicit"}) {
    const fs::path dir = fish::test::temp_folder(std::string("fsi_run_turning_") + scheme);
    std::ofstream(dir / "case.yaml") << "name: turning\ndimension: 2\ntime: {dt: 0.01, end: 1}\n"
                                        "bodies:\n  - {name: B, mass: 2, inertia: [1, 1, 0.5, 0, 0, 0]}\n"
                                        "reference: {body: B, initial: {angular_velocity: [0, 0, 3]}}\n"
                                        "backend: optimum\ncoupling: {scheme: "
                                     << scheme << ", added_mass: none}\n";
    std::ostringstream out, err;
    const int code = fish::apps::fishrun_main(
        {(dir / "case.yaml").string(), "-q", "--plugin-path", FISHKIT_TEST_PLUGIN_DIR, "-o", (dir / "run").string()}, out, err);
    ASSERT_EQ(code, 0) << err.str();
    const std::map<std::string, double> last = fish::test::last_series_row(dir / "run" / "series.csv");
    const auto at = [&](const std::string& name) { return last.at(name); };
    const double force = 1 - 0.3 * 0.3 - 2 * 0.2 * 0.2, t = at("t");
    EXPECT_NEAR(t, 1.0, 1e-12);
    EXPECT_NEAR(at("sys.px"), force * t, 1e-7 * force) << scheme;
    EXPECT_NEAR(at("sys.py"), 0.0, 1e-7 * force) << scheme;
    EXPECT_NEAR(at("ref.wz"), 3.0, 1e-7 * 3) << scheme;  // no moment (and v along F): the spin is kept
  }
}

// Explicit coupling books: the swimmer gains what the backend measured, the lag of one step
// aside. An ellipse (0.2 x 0.1 m, density 500, in water) against the analytic backend's linear
// drag and lagged added-mass force, with added-mass stabilisation and the backend's step limit
// (cfl), so that the step changes every step (1.79 to 2.19 ms). Row n's load F_n is the backend's
// mean over step n (dt_n; F_0 at t = 0, held over step 1 as it is), held over step n + 1, so at
// row N the momentum P_N - P_0 is F_0 dt_1 + sum_{n=1}^{N-1} F_n dt_n less what the inertia's M_a
// took over step N and gives back over the next: M_a (eta_N - eta_{N-1}) in the body frame, in the
// earth frame at the step's middle angle. Bound 2e-5 of |P_0|: that estimate of the last step's
// share (second order in omega dt, 4e-7 of it) and the exact ellipse's M_a standing in for the
// 256-gon's (1e-4 of it, 2e-6); measured 2.0e-8 still and 2.1e-6 spinning at 3 rad/s. Until
// 2026-12-25 the loads were held as forces over the next step and M_a a as a body-frame wrench:
// 7.2e-5 still (F (dt_{n+1} - dt_n) a step) and 0.063 spinning (the held M_a a turned with the
// body), growing with t.
TEST(FsiRun, ExplicitCouplingGivesTheSwimmerWhatTheBackendMeasured) {
  for (const double spin : {0.0, 3.0}) {
    std::ostringstream text;
    text << "name: books\ndimension: 2\nfluid: {density: 1000}\ntime: {dt: 2.5e-3, end: 2}\n"
         << "bodies:\n  - {name: B, density: 500, shape: {ellipse: {length: 0.2, width: 0.1}}}\n"
         << "reference: {body: B, initial: {velocity: [0.1, 0.05, 0], angular_velocity: [0, 0, " << spin << "]}}\n"
         << "backend: analytic\nbackends: {analytic: {linear_drag: 2.0, cfl: 0.004}}\n"
         << "coupling: {scheme: explicit, added_mass: backend, implicit_start: 0}\n";  // explicit from step 1
    const RunResult r = run_text(text.str(), "books_" + std::to_string(static_cast<int>(spin)));
    ASSERT_EQ(r.code, 0) << r.err;
    const double pi = std::numbers::pi, ma[2] = {1000 * pi * 0.05 * 0.05, 1000 * pi * 0.1 * 0.1};
    const auto angle = [&](std::size_t n) { return 2 * std::atan2(r.column(n, "ref.qz"), r.column(n, "ref.qw")); };
    const auto body_velocity = [&](std::size_t n) {
      const double a = angle(n), vx = r.column(n, "ref.vx"), vy = r.column(n, "ref.vy");
      return std::array<double, 2>{std::cos(a) * vx + std::sin(a) * vy, -std::sin(a) * vx + std::cos(a) * vy};
    };
    const double p0 = std::hypot(r.column(0, "sys.px"), r.column(0, "sys.py"));
    const auto dt = [&](std::size_t n) { return r.column(n, "t") - r.column(n - 1, "t"); };
    double ix = r.column(0, "B.Fx") * dt(1), iy = r.column(0, "B.Fy") * dt(1), worst = 0, shortest = 1, longest = 0;
    for (std::size_t n = 2; n < r.rows.size(); ++n) {
      ix += r.column(n - 1, "B.Fx") * dt(n - 1), iy += r.column(n - 1, "B.Fy") * dt(n - 1);
      shortest = std::min(shortest, dt(n)), longest = std::max(longest, dt(n));
      const auto before = body_velocity(n - 1), now = body_velocity(n);
      const double mid = (angle(n - 1) + angle(n)) / 2;
      const double dx = ma[0] * (now[0] - before[0]), dy = ma[1] * (now[1] - before[1]);
      const double ex = r.column(n, "sys.px") - r.column(0, "sys.px") - ix + std::cos(mid) * dx - std::sin(mid) * dy;
      const double ey = r.column(n, "sys.py") - r.column(0, "sys.py") - iy + std::sin(mid) * dx + std::cos(mid) * dy;
      worst = std::max({worst, std::abs(ex), std::abs(ey)});
    }
    std::printf("spin %g rad/s: steps %.4g to %.4g s, largest miss %.3e of |P_0|\n", spin, shortest, longest, worst / p0);
    EXPECT_GT(longest - shortest, 0.1 * shortest) << spin;  // the step does change
    EXPECT_LE(worst, 2e-5 * p0) << spin;
  }
}

TEST(FsiRun, ImplicitCouplingConvergesToTheAnalyticSolution) {
  for (const char* method : {"iqn-ils", "aitken"}) {
    double errors[2];
    int k = 0;
    for (double dt : {2e-3, 1e-3}) {
      const RunResult r = run_case(std::string("{scheme: implicit, method: ") + method + ", tolerance: 1e-10}", dt,
                             std::string(method) + std::to_string(k));
      ASSERT_EQ(r.code, 0) << r.err;
      const double lambda = decay_rate();
      double worst = 0, iterations = 0;
      for (std::size_t i = 0; i < r.rows.size(); ++i) {
        const double t = r.column(i, "t"), v = r.column(i, "ref.vx");
        worst = std::max(worst, std::abs(v / (0.1 * std::exp(-lambda * t)) - 1));
        if (i > 0) iterations += r.column(i, "coupling.iterations");
      }
      // The implicit-Euler bound lambda^2 dt t_end / 2, with a factor 1.5 for its next term.
      EXPECT_LE(worst, 1.5 * lambda * lambda * dt * 0.5 / 2) << method << " dt " << dt;
      std::printf("%s, dt = %g: worst relative error %.3e, %.2f sub-iterations per step\n", method, dt, worst,
                  iterations / static_cast<double>(r.rows.size() - 1));
      errors[k++] = worst;
    }
    EXPECT_NEAR(errors[0] / errors[1], 2.0, 0.1) << method;  // first order in dt
  }
}

// Added-mass stabilisation (coupling.added_mass: backend) keeps the explicitly coupled light body
// stable: the backend's lagged added-mass force -m_a (v_n - v_{n-1})/dt is met by m_a times the
// same acceleration on the multibody side, leaving explicit Euler on the drag with mass m + m_a,
// whose global error is lambda^2 dt t / 2; the test allows twice that.
TEST(FsiRun, AddedMassStabilisesExplicitCoupling) {
  double errors[2];
  int k = 0;
  for (double dt : {2e-3, 1e-3}) {
    const RunResult r = run_case("{scheme: explicit, added_mass: backend}", dt, "stabilised" + std::to_string(k));
    ASSERT_EQ(r.code, 0) << r.err;
    const double lambda = decay_rate();
    double worst = 0;
    for (std::size_t i = 0; i < r.rows.size(); ++i)
      worst = std::max(worst, std::abs(r.column(i, "ref.vx") / (0.1 * std::exp(-lambda * r.column(i, "t"))) - 1));
    std::printf("explicit with added mass, dt = %g: worst relative error %.3e\n", dt, worst);
    EXPECT_EQ(r.meta.find("swings over a few steps"), std::string::npos) << r.meta;  // stable: no such warning
    EXPECT_LE(worst, lambda * lambda * dt * 0.5) << dt;
    errors[k++] = worst;
  }
  EXPECT_NEAR(errors[0] / errors[1], 2.0, 0.1);
}

// With implicit coupling the stabilisation changes the path, not the answer: at the fixed point
// its M_a a on the load side meets M_a a on the multibody side (run.cpp, coupled_step), so the
// converged steps with and without it agree to the coupling tolerance (1e-10 relative).
TEST(FsiRun, StabilisationLeavesTheImplicitAnswerUnchanged) {
  for (const char* method : {"iqn-ils", "aitken"}) {
    const std::string m = std::string(", method: ") + method + ", tolerance: 1e-10}";
    const RunResult plain = run_case("{scheme: implicit, added_mass: none" + m, 1e-3, std::string("plain_") + method);
    const RunResult with = run_case("{scheme: implicit, added_mass: backend" + m, 1e-3, std::string("with_") + method);
    ASSERT_EQ(plain.code, 0) << plain.err;
    ASSERT_EQ(with.code, 0) << with.err;
    for (std::size_t i = 0; i < plain.rows.size(); i += 50)
      EXPECT_NEAR(with.column(i, "ref.vx"), plain.column(i, "ref.vx"), 1e-9 * 0.1) << method << " row " << i;
  }
}

// The backend numbers bodies in case order, the multibody model parents first: listing the bodies
// in another order changes nothing (the analytic backend's drag depends on each body's own
// velocity, so a mix-up would show). Same results to round-off (1e-12 relative).
TEST(FsiRun, BodyOrderInTheCaseDoesNotMatter) {
  auto text = [](const std::string& bodies) {
    return "name: order\ndimension: 2\nfluid: {density: 1}\ntime: {dt: 0.01, end: 1}\nbodies:\n" + bodies +
           "joints:\n"
           "  - {name: J1, parent: B0, child: B1, origin: [0.6, 0, 0], child_origin: [-0.6, 0, 0], actuated: {angle: 'sin(t)'}}\n"
           "  - {name: J2, parent: B1, child: B2, origin: [0.6, 0, 0], child_origin: [-0.6, 0, 0], actuated: {angle: '0.5*sin(2*t)'}}\n"
           "reference: {body: B0}\nbackend: analytic\nbackends: {analytic: {linear_drag: 0.3, added_mass: false}}\n";
  };
  const std::string b0 = "  - {name: B0, density: 1, shape: {ellipse: {length: 1, width: 0.1}}}\n";
  const std::string b1 = "  - {name: B1, density: 2, shape: {ellipse: {length: 1, width: 0.2}}}\n";
  const std::string b2 = "  - {name: B2, density: 3, shape: {ellipse: {length: 1, width: 0.3}}}\n";
  const RunResult a = run_text(text(b0 + b1 + b2), "order_a"), b = run_text(text(b2 + b1 + b0), "order_b");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  for (const char* column : {"ref.x", "ref.y", "ref.wz", "B1.Fx", "B2.Fy", "J2.torque", "sys.KE"}) {
    const double x = a.column(a.rows.size() - 1, column), y = b.column(b.rows.size() - 1, column);
    EXPECT_NEAR(x, y, 1e-12 * (1 + std::abs(x))) << column;
  }
  EXPECT_GT(std::abs(a.column(a.rows.size() - 1, "B2.Fy")), 1e-6);  // the drag is there
}

// Adaptive steps: with `cfl` the analytic backend asks for dt <= cfl r / |v| at its accepted state
// (r: the cylinder's radius). The light cylinder starts at 0.1 m/s, so with cfl = 0.004 the first
// steps are 2e-3 s, shorter than time.dt = 2.5e-3 s, and they lengthen as it slows until time.dt
// takes over (|v| < 0.08 m/s, t > 1.3 s). Every step is checked against the limit at the row before
// it, shortened to land the run on time.end (what remains over the whole number of steps of the
// limit it needs, rounded up: within 1/m of the limit with m steps left); the velocity still
// follows the exponential within the implicit-Euler bound for the longest step (as in
// ImplicitCouplingConvergesToTheAnalyticSolution).
TEST(FsiRun, TheBackendsStepLimitIsObeyed) {
  const double dt = 2.5e-3, cfl = 0.004;
  std::ostringstream text;
  text << "name: adaptive\ndimension: 2\nfluid: {density: 1000}\ntime: {dt: " << dt << ", end: 2}\n"
       << "bodies:\n  - {name: B, density: 500, shape: {ellipse: {length: 0.1, width: 0.1}}}\n"
       << "reference: {body: B, initial: {velocity: [0.1, 0, 0]}}\n"
       << "backend: analytic\nbackends: {analytic: {linear_drag: 2.0, cfl: " << cfl << "}}\n"
       << "coupling: {scheme: implicit, tolerance: 1e-10}\n";
  const RunResult r = run_text(text.str(), "adaptive");
  ASSERT_EQ(r.code, 0) << r.err;
  // The backend's r = sqrt(4 Ixx / m) of the regular 256-gon of circumradius R, whose second moment
  // per area is Ixx / A = R^2 (2 + cos(2 pi / n)) / 12.
  const double n = 256, R = 0.05, c = std::cos(2 * std::numbers::pi / n);
  const double radius = R * std::sqrt((2 + c) / 3);
  long limited = 0, full = 0;
  double worst = 0;
  const double lambda = decay_rate();
  for (std::size_t i = 1; i < r.rows.size(); ++i) {
    const double h = r.column(i, "t") - r.column(i - 1, "t");
    const double limit = std::min(dt, cfl * radius / std::abs(r.column(i - 1, "ref.vx")));
    const double left = 2.0 - r.column(i - 1, "t");
    const double landing = left / std::ceil(left / limit - 1e-8);
    EXPECT_NEAR(h, landing, 1e-12) << "row " << i;
    EXPECT_GE(h, limit * (1 - limit / left) - 1e-12) << "row " << i;  // within 1/m of the limit
    (limit < dt ? limited : full)++;
    worst = std::max(worst, std::abs(r.column(i, "ref.vx") / (0.1 * std::exp(-lambda * r.column(i, "t"))) - 1));
  }
  EXPECT_GT(limited, 100);
  EXPECT_GT(full, 100);
  EXPECT_EQ(r.column(r.rows.size() - 1, "t"), 2.0);
  EXPECT_LE(worst, 1.5 * lambda * lambda * dt * 2 / 2);
  std::printf("adaptive: %ld limited steps, %ld of time.dt, worst relative error %.3e\n", limited, full, worst);
}

// A time.end that is not a whole number of steps: every step is time.end over the number of
// steps of dt it needs, rounded up, so the last row is at time.end (the case language refuses a
// dt longer than the run).
TEST(FsiRun, TheLastStepsLandOnTimeEnd) {
  auto text = [](const std::string& end) {
    return "name: landing\ndimension: 2\nfluid: {density: 1000}\ntime: {dt: 0.01, end: " + end +
           "}\nbodies:\n  - {name: B, density: 500, shape: {ellipse: {length: 0.1, width: 0.1}}}\n"
           "reference: {body: B, initial: {velocity: [0.1, 0, 0]}}\n"
           "backend: analytic\nbackends: {analytic: {linear_drag: 2.0}}\ncoupling: {scheme: implicit}\n";
  };
  // 2.5 dt: 3 steps of 0.025 / 3; 3.5 dt: 4 of 0.00875.
  const std::vector<std::pair<std::string, std::vector<double>>> expected = {{"0.025", {0, 0.025 / 3, 0.05 / 3, 0.025}},
                                                                             {"0.035", {0, 0.00875, 0.0175, 0.02625, 0.035}}};
  for (const auto& [end, times] : expected) {
    const RunResult r = run_text(text(end), "landing");
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_EQ(r.rows.size(), times.size()) << end;
    for (std::size_t i = 0; i < times.size(); ++i) EXPECT_NEAR(r.column(i, "t"), times[i], 1e-15) << end << " row " << i;
    EXPECT_EQ(r.column(times.size() - 1, "t"), times.back()) << end;  // exactly time.end
  }
}

// --until stops at the step nearest its time (a pause, not a landing), so a run stopped there and
// taken on to time.end (--resume with --until, as a finished run is) lands as an uninterrupted
// run does: series.csv byte for byte.
TEST(FsiRun, ARunStoppedWithUntilAndResumedLandsAsAnUninterruptedOne) {
  const fs::path dir = resume_folder("until", 0.105, "coupling: {scheme: implicit}\n");
  const auto run = fishrun_ok;
  const auto slurp = fish::test::file_bytes;
  const std::string c = (dir / "case.yaml").string();
  run({c, "-q", "-o", (dir / "whole").string()});
  run({c, "-q", "-o", (dir / "paused").string(), "--until", "0.092"});
  const std::string paused = slurp(dir / "paused" / "series.csv");
  run({"-q", "--resume", (dir / "paused").string(), "--until", "0.105"});
  const std::string whole = slurp(dir / "whole" / "series.csv");
  const auto last_time = [](const std::string& series) {
    const std::size_t row = series.rfind('\n', series.size() - 2) + 1;
    return std::stod(series.substr(row, series.find(',', row) - row));
  };
  // 11 steps of 0.105 / 11 = 0.0095: the pause at the step nearest 0.092 (the 10th), the end on 0.105.
  EXPECT_DOUBLE_EQ(last_time(paused), 10 * 0.105 / 11);
  EXPECT_EQ(last_time(whole), 0.105);
  EXPECT_EQ(slurp(dir / "paused" / "series.csv"), whole);
  fs::remove_all(dir);
}

// A run paused by --steps and resumed with --until goes to that time (the new end replaces both
// limits; before 2026-12-24 the old step count held and it ran nothing); resumed with neither, a
// run goes on to the end it was given.
TEST(FsiRun, ANewEndOnResumeReplacesTheOldOne) {
  const fs::path dir = resume_folder("new_end", 0.2), run = dir / "run";
  const auto fishrun = fishrun_ok;
  const auto steps = [&] {
    nlohmann::json meta;
    std::ifstream(run / "meta.json") >> meta;
    return meta["steps"].get<long>();
  };
  fishrun({(dir / "case.yaml").string(), "-q", "-o", run.string(), "--steps", "3"});
  EXPECT_EQ(steps(), 3);
  fishrun({"-q", "--resume", run.string()});  // the end it was given: step 3 again
  EXPECT_EQ(steps(), 3);
  fishrun({"-q", "--resume", run.string(), "--until", "0.1"});
  EXPECT_EQ(steps(), 10);
  fishrun({"-q", "--resume", run.string(), "--steps", "15"});
  EXPECT_EQ(steps(), 15);
  fishrun({"-q", "--resume", run.string(), "--until", "1"});  // held to time.end
  EXPECT_EQ(steps(), 20);
  fs::remove_all(dir);
}

// A run paused by --until or --steps off the outputs' schedule writes its last row and frames
// there (its outputs end where it stopped); resumed, it drops them and ends with the files an
// uninterrupted run writes, byte for byte (before 2026-12-24 it kept an extra row and frame at
// each pause).
TEST(FsiRun, APausedRunGoesOnToTheFilesOfAnUninterruptedOne) {
  const fs::path dir = resume_folder("paused", 0.2, "output: {series_every: 3, fields_every: 4, surfaces_every: 6}\n");
  const auto fishrun = fishrun_ok;
  const auto files = [](const fs::path& run) {  // every output but meta.json, the lock and checkpoints
    std::map<std::string, std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(run)) {
      const std::string rel = fs::relative(e.path(), run).string();
      if (!e.is_regular_file() || rel.rfind("checkpoint", 0) == 0 || rel == "meta.json" || rel == ".fishrun.lock") continue;
      out[rel] = fish::test::file_bytes(e.path());
    }
    return out;
  };
  const std::string c = (dir / "case.yaml").string();
  fishrun({c, "-q", "-o", (dir / "whole").string()});
  const fs::path run = dir / "run";
  fishrun({c, "-q", "-o", run.string(), "--until", "0.05"});  // step 5: off every schedule
  const auto paused = files(run);
  EXPECT_EQ(paused.count("surfaces/surfaces_000001.vtp"), 1u);  // the pause's own frame ...
  fishrun({"-q", "--resume", run.string()});                   // ... kept: nothing more to run
  EXPECT_EQ(files(run), paused);
  fishrun({"-q", "--resume", run.string(), "--steps", "13"});
  fishrun({"-q", "--resume", run.string(), "--until", "0.15"});
  fishrun({"-q", "--resume", run.string(), "--until", "0.2"});
  const auto whole = files(dir / "whole");
  EXPECT_EQ(files(run), whole);
  EXPECT_GT(whole.size(), 6u);
  fs::remove_all(dir);
}

// A resumed run whose meta.json was deleted or damaged says so (a warning, kept in the new
// meta.json) and describes itself again (case, backend, dt), the resumption recorded.
TEST(FsiRun, AResumedRunWhoseMetaJsonIsLostSaysSoAndDescribesItselfAgain) {
  const fs::path dir = resume_folder("lost", 0.1, "coupling: {scheme: implicit}\n");
  for (const auto& [damage, says] : std::vector<std::pair<std::string, std::string>>{
           {"", "meta.json is missing"}, {"[1, 2", "meta.json is not a JSON object"}}) {
    const fs::path run = dir / (damage.empty() ? "deleted" : "damaged");
    fishrun_ok({(dir / "case.yaml").string(), "-q", "-o", run.string(), "--until", "0.05"});
    fs::remove(run / "meta.json");
    if (!damage.empty()) std::ofstream(run / "meta.json") << damage;
    const std::string err = fishrun_ok({"--resume", run.string()});
    EXPECT_NE(err.find("warning: " + says + ": a new one is written"), std::string::npos) << err;
    nlohmann::json meta;
    std::ifstream(run / "meta.json") >> meta;
    EXPECT_EQ(meta["case"], "lost");
    EXPECT_EQ(meta["backend"]["name"], "analytic");
    EXPECT_EQ(meta["dt"], 0.01);
    EXPECT_EQ(meta["status"], "finished");
    ASSERT_EQ(meta["resumed"].size(), 1u);
    EXPECT_EQ(meta["resumed"][0]["from_step"], 5);
    ASSERT_GE(meta["warnings"].size(), 1u);
    EXPECT_NE(meta["warnings"].dump().find(says), std::string::npos) << meta["warnings"].dump();
  }
  fs::remove_all(dir);
}

// Frames every N steps and at the last one: 11 steps with surfaces every 4 give the frames of
// steps 0, 4, 8 and 11, the last at time.end (the final state; and a backend's per-body power files
// then cover the run to its end, as fishpost's deforming-body power needs).
TEST(FsiRun, TheLastStepWritesItsFrames) {
  const std::string text =
      "name: frames\ndimension: 2\nfluid: {density: 1000}\ntime: {dt: 0.01, end: 0.105}\n"
      "bodies:\n  - {name: B, density: 500, shape: {ellipse: {length: 0.1, width: 0.1}}}\n"
      "reference: {body: B, initial: {velocity: [0.1, 0, 0]}}\n"
      "backend: analytic\nbackends: {analytic: {linear_drag: 2.0}}\noutput: {surfaces_every: 4}\n";
  std::vector<double> times;
  const RunResult r = run_text(text, "frames", [&](const fs::path& run) {
    std::ifstream pvd(run / "surfaces.pvd");
    for (std::string line; std::getline(pvd, line);) {
      const std::size_t at = line.find("timestep=\"");
      if (at != std::string::npos) times.push_back(std::stod(line.substr(at + 10)));
    }
  });
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(times.size(), 4u);
  const double h = 0.105 / 11;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(times[k], 4 * k * h, 1e-12);
  EXPECT_NEAR(times[3], 0.105, 1e-12);
}

TEST(FsiRun, AStepBelowTheSmallestAllowedStopsTheRun) {
  const std::string text =
      "name: adaptive\ndimension: 2\nfluid: {density: 1000}\ntime: {dt: 2.5e-3, end: 2, min_dt: 2.2e-3}\n"
      "bodies:\n  - {name: B, density: 500, shape: {ellipse: {length: 0.1, width: 0.1}}}\n"
      "reference: {body: B, initial: {velocity: [0.1, 0, 0]}}\n"
      "backend: analytic\nbackends: {analytic: {linear_drag: 2.0, cfl: 0.004}}\ncoupling: {scheme: implicit}\n";
  const RunResult r = run_text(text, "min_dt");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("below time.min_dt = 0.0022 s"), std::string::npos) << r.err;
}

// A blow-up leaves the folder resumable from the last good checkpoint, and meta.json says why.
TEST(FsiRun, ABlowUpKeepsTheLastGoodCheckpoint) {
  std::string meta;
  bool checkpoint = false;
  const RunResult r = run_text(
      "name: light\ndimension: 2\nfluid: {density: 1000}\ntime: {dt: 1e-3, end: 0.5}\n"
      "bodies:\n  - {name: B, density: 500, shape: {ellipse: {length: 0.1, width: 0.1}}}\n"
      "reference: {body: B, initial: {velocity: [0.1, 0, 0]}}\n"
      "backend: analytic\nbackends: {analytic: {linear_drag: 2.0}}\ncoupling: {scheme: explicit, added_mass: none}\n"
      "output: {checkpoint_every: 10}\n",
      "blowup", [&](const fs::path& run) {
        meta = fish::test::file_bytes(run / "meta.json");
        for (const auto& e : fs::directory_iterator(run / "checkpoint"))
          checkpoint = checkpoint || e.path().extension() == ".json";
      });
  EXPECT_EQ(r.code, 1);
  // The light body's velocity differences grow by m_a/m = 2 per step until, some 60 steps in, the
  // state overflows: past several of the checkpoints written every 10 steps.
  EXPECT_NE(r.err.find("the last good checkpoint (step "), std::string::npos) << r.err;
  EXPECT_NE(meta.find("\"status\": \"failed\""), std::string::npos) << meta;
  EXPECT_NE(meta.find("not finite"), std::string::npos) << meta;
  EXPECT_TRUE(checkpoint);
}

}  // namespace
