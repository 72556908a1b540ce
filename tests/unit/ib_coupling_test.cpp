// Coupling the multibody core to the `ib` Navier-Stokes backend (libs/fsi coupling + plugins/ib
// added-mass estimate): a free cylinder (D = 0.1 m, R/h = 8) started at v0 = 0.05 m/s in still
// water in a closed 0.4 m box, density ratios rho_s/rho_f from 0.5 to 10.
//
// The physics checked: an impulsively started body in an ideal fluid at rest keeps the momentum
// of body + fluid, m v0 = (m + m_a) v(0+), so one step after the start its speed has dropped to
// m / (m + C_a rho pi R^2) of v0 whatever the coupling, with C_a the cylinder's added-mass
// coefficient (potential flow 1; the zeroth-order immersion at R/h = 8 reads 1.21, see
// ib_ib_test AnAcceleratedCylinderFeelsItsAddedMass). Plain explicit coupling sees that added
// mass one step late and diverges once m_a > m (the classic added-mass instability, here at
// ratio 0.25; at 0.5 its oscillation still decays); with the backend's added-mass estimate on the multibody side
// (coupling.added_mass: backend, the default `auto` for explicit coupling) or with implicit
// sub-iterations the same case holds at every ratio from 0.25 (measured figures: the tests print
// them).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>

#include "fish/post/image_data.hpp"
#include "fish/post/series.hpp"
#include "fishrun_lib.hpp"

namespace {

namespace fs = std::filesystem;

struct Coast {
  int code = -1;
  std::string err;
  fish::post::Series series;
  double at(std::size_t row, const std::string& name) const { return series.column(name).at(row); }
  std::size_t rows() const { return series.rows(); }
};

// fishrun on CASE with ARGS into a fresh folder; its exit code, stderr and series (if any).
Coast run_fishrun(const std::string& name, std::vector<std::string> args, const std::function<void(const fs::path&)>& inspect = {}) {
  const fs::path dir = fs::temp_directory_path() / ("ib_coupling_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  args.insert(args.end(), {"-q", "-o", (dir / "run").string()});
  std::ostringstream out, err;
  Coast s;
  s.code = fish::apps::fishrun_main(args, out, err);
  s.err = err.str();
  if (fs::exists(dir / "run" / "series.csv")) s.series = fish::post::read_series(dir / "run" / "series.csv");
  if (inspect) inspect(dir / "run");
  fs::remove_all(dir);
  return s;
}

const std::string three_link = std::string(FISHKIT_SOURCE_DIR) + "/examples/three-link/case.yaml";

// ib_settings: more keys of the ib backend's mapping (", key: value").
Coast coast(double ratio, const std::string& coupling, const std::string& name, double end = 0.2, const std::string& ib_settings = "") {
  const fs::path file = fs::temp_directory_path() / ("ib_coupling_test_" + std::to_string(::getpid()) + "_" + name + ".yaml");
  std::ofstream(file)
      << "name: coast\ndimension: 2\nfluid: {density: 1000, viscosity: 1.0e-4}\n"
      << "time: {dt: 0.01, end: " << end << "}\n"
      << "bodies:\n  - {name: B, density: " << 1000 * ratio
      << ", shape: {ellipse: {length: 0.1, width: 0.1}, resolution: 128}}\n"
      << "reference: {body: B, initial: {position: [0.2, 0.2, 0], velocity: [0.05, 0, 0]}, dofs: {yaw: locked}}\n"
      << "backend: ib\nbackends: {ib: {cells: [64, 64], cell_size: 0.00625, threads: 1,"
      << " boundaries: {x: [wall, wall], y: [wall, wall]}" << ib_settings << "}}\n"
      << "coupling: " << coupling << "\n";
  const Coast s = run_fishrun(name, {file.string()});
  fs::remove(file);
  return s;
}

// C_a from the momentum balance m v0 = (m + C_a rho pi R^2) v at the given row. The cylinder is a
// 128-gon; its mass uses the polygon's area, the added mass the circle's (0.04 % apart).
double added_mass_coefficient(const Coast& s, double ratio, std::size_t row) {
  const double r = 0.05, n = 128, area = 0.5 * n * r * r * std::sin(2 * std::numbers::pi / n);
  const double m = 1000 * ratio * area, ma_unit = 1000 * std::numbers::pi * r * r;
  return m / ma_unit * (0.05 / s.at(row, "ref.vx") - 1);
}

double mean_iterations(const Coast& s) {
  double sum = 0;
  for (std::size_t i = 1; i < s.rows(); ++i) sum += s.at(i, "coupling.iterations");
  return sum / static_cast<double>(s.rows() - 1);
}

// At density ratio 0.25 (m_a / m about 5.6) plain explicit coupling blows up within 0.15 s (the
// speed grows until the CFL step falls below time.min_dt, or the loads stop being finite); the
// stabilised explicit run of the same case holds and ends where the implicit one does.
TEST(IbCoupling, PlainExplicitCouplingDivergesWhereTheStabilisedOneHolds) {
  const Coast plain = coast(0.25, "{scheme: explicit, added_mass: none}", "plain", 0.5);
  EXPECT_EQ(plain.code, 1) << plain.err;
  EXPECT_TRUE(plain.err.find("not finite") != std::string::npos || plain.err.find("below time.min_dt") != std::string::npos)
      << plain.err;
  const Coast stabilised = coast(0.25, "{scheme: explicit, added_mass: backend}", "stabilised", 0.5);
  ASSERT_EQ(stabilised.code, 0) << stabilised.err;
  const Coast implicit = coast(0.25, "{scheme: implicit, tolerance: 1.0e-8}", "implicit", 0.5);
  ASSERT_EQ(implicit.code, 0) << implicit.err;
  ASSERT_EQ(stabilised.rows(), implicit.rows());
  const std::size_t last = implicit.rows() - 1;
  std::printf("ratio 0.25: v(0.5 s) / v0 stabilised %.4f, implicit %.4f (%.2f sub-iterations per step)\n",
              stabilised.at(last, "ref.vx") / 0.05, implicit.at(last, "ref.vx") / 0.05, mean_iterations(implicit));
  for (std::size_t i = 0; i <= last; ++i) EXPECT_LE(std::abs(stabilised.at(i, "ref.vx")), 0.05 * (1 + 1e-9)) << i;
  EXPECT_NEAR(stabilised.at(last, "ref.vx"), implicit.at(last, "ref.vx"), 0.01 * 0.05);
}

// Density ratios 0.5 to 10 (the range): the stabilised explicit run completes, never
// speeds the body up, and once the start's oscillation has decayed (t >= 0.4 s) follows the
// implicit run to 1 % of v0. The implicit run's momentum balance at t = 0.04 s gives the added mass: expected
// C_a = 1.21 (the immersion at R/h 8, unconfined) x 1.13 (the box: (b^2 + R^2) / (b^2 - R^2) of
// a cylinder in a concentric circle of the box's inscribed radius b = 4 R) = 1.37, within 10 %
// (the box is a square, not that circle).
TEST(IbCoupling, StabilisedExplicitCouplingHoldsFromHalfToTenTimesTheFluidsDensity) {
  for (double ratio : {0.5, 1.0, 2.0, 10.0}) {
    const std::string tag = std::to_string(ratio);
    const Coast s = coast(ratio, "{scheme: explicit, added_mass: backend}", "stabilised" + tag, 0.5);
    ASSERT_EQ(s.code, 0) << "ratio " << ratio << ": " << s.err;
    const Coast implicit = coast(ratio, "{scheme: implicit, tolerance: 1.0e-8}", "implicit" + tag, 0.5);
    ASSERT_EQ(implicit.code, 0) << "ratio " << ratio << ": " << implicit.err;
    ASSERT_EQ(s.rows(), 51u);
    ASSERT_EQ(implicit.rows(), 51u);
    const double ca = added_mass_coefficient(implicit, ratio, 4);
    double worst = 0;
    for (std::size_t i = 0; i < s.rows(); ++i) {
      EXPECT_LE(std::abs(s.at(i, "ref.vx")), 0.05 * (1 + 1e-9)) << "ratio " << ratio << " step " << i;
      EXPECT_LT(std::abs(s.at(i, "ref.vy")), 1e-3 * 0.05) << "ratio " << ratio << " step " << i;
      if (s.at(i, "t") >= 0.4 - 1e-9) worst = std::max(worst, std::abs(s.at(i, "ref.vx") - implicit.at(i, "ref.vx")));
    }
    std::printf("density ratio %4.1f: C_a %.3f (implicit, %.2f sub-iterations per step); v(0.5 s)/v0 %.4f, "
                "stabilised - implicit after 0.4 s: %.2e v0\n",
                ratio, ca, mean_iterations(implicit), s.at(50, "ref.vx") / 0.05, worst / 0.05);
    EXPECT_LT(worst, 0.01 * 0.05) << ratio;
    EXPECT_GT(ca, 1.37 * 0.9) << ratio;
    EXPECT_LT(ca, 1.37 * 1.1) << ratio;
  }
}

// A body far lighter than the fluid it displaces (density ratio 0.03, m_a / m about 45) needs
// implicit coupling with the weighted projection. The plain projection gives the pressure's
// impulse on a moving body a step late (man fishkit-ib), so implicit sub-iterations cannot see
// that part of the added mass, and the converged steps are explicit in it: measured, the speed
// alternates in sign and grows 1.37 times a step until the CFL step falls below time.min_dt. With
// the weighted projection the impulse comes within the step and the run holds: the speed after
// the start follows the momentum balance (C_a within 10 % of 1.37 at t = 0.04 s, as above;
// measured 1.41, the viscous drag having taken a little of the small momentum by then) and then
// only decays, never changing sign (measured 11.5 sub-iterations a step).
TEST(IbCoupling, AVeryLightBodyHoldsWithImplicitCouplingAndTheWeightedProjection) {
  const double ratio = 0.03;
  const Coast plain = coast(ratio, "{scheme: implicit, tolerance: 1.0e-6}", "light-plain", 0.2);
  bool diverged = plain.code == 1;
  for (std::size_t i = 0; i < plain.rows(); ++i) diverged = diverged || std::abs(plain.at(i, "ref.vx")) > 0.05;
  EXPECT_TRUE(diverged) << plain.err;
  const Coast weighted = coast(ratio, "{scheme: implicit, tolerance: 1.0e-6}", "light-weighted", 0.2, ", projection: weighted");
  ASSERT_EQ(weighted.code, 0) << weighted.err;
  ASSERT_EQ(weighted.rows(), 21u);
  const double ca = added_mass_coefficient(weighted, ratio, 4);
  std::printf("density ratio %.2f, weighted projection: C_a %.3f (%.2f sub-iterations per step), v(0.2 s)/v0 %.4f\n", ratio, ca,
              mean_iterations(weighted), weighted.at(20, "ref.vx") / 0.05);
  EXPECT_GT(ca, 1.37 * 0.9);
  EXPECT_LT(ca, 1.37 * 1.1);
  for (std::size_t i = 2; i < weighted.rows(); ++i) {
    EXPECT_GT(weighted.at(i, "ref.vx"), 0) << i;
    EXPECT_LE(weighted.at(i, "ref.vx"), weighted.at(i - 1, "ref.vx")) << i;
  }
}

// The articulated swimmer: examples/three-link (h = a/20) at link densities 0.5 to 10 times the
// fluid's, 50 steps (a tenth of a period), explicit from the first step (implicit_start: 0).
// Plain explicit coupling blows up at 0.5 (measured: the speed reaches 45 a per unit time by step
// 29 and the CFL step falls below time.min_dt); with the backend's added-mass estimate every ratio
// runs and the reference body's speed stays of the swimming's order (measured 0.26 to 0.39; bound
// 1 a per unit time, the links' tips move at 1.6).
TEST(IbCoupling, AnArticulatedSwimmerHoldsFromHalfToTenTimesTheFluidsDensity) {
  const auto run = [](double ratio, const std::string& added_mass, const std::string& name) {
    return run_fishrun(name, {three_link, "--steps", "50", "-s", "backends.ib.cell_size=0.05", "-s", "backends.ib.cells=[200, 160]", "-s",
                              "backends.ib.threads=1", "-s", "params.rho_b=" + std::to_string(ratio), "-s",
                              "coupling.added_mass=" + added_mass, "-s", "coupling.implicit_start=0"});
  };
  const Coast plain = run(0.5, "none", "links-plain");
  EXPECT_EQ(plain.code, 1) << plain.err;
  EXPECT_TRUE(plain.err.find("not finite") != std::string::npos || plain.err.find("below time.min_dt") != std::string::npos)
      << plain.err;
  for (double ratio : {0.5, 1.0, 2.0, 10.0}) {
    const Coast r = run(ratio, "backend", "links" + std::to_string(ratio));
    ASSERT_EQ(r.code, 0) << "ratio " << ratio << ": " << r.err;
    ASSERT_EQ(r.rows(), 51u);
    double fastest = 0;
    for (std::size_t i = 0; i < r.rows(); ++i) fastest = std::max(fastest, std::hypot(r.at(i, "ref.vx"), r.at(i, "ref.vy")));
    std::printf("links at %4.1f x the fluid's density: fastest reference speed %.3f a per unit time\n", ratio, fastest);
    EXPECT_LT(fastest, 1.0) << ratio;
    EXPECT_GT(fastest, 0.01) << ratio;
  }
}

// The three-link swimmer starts impulsively (its front hinge turning at 1 rad per unit time at
// t = 0): the fluid's reaction comes in the first step or two, which explicit coupling takes a
// step late, and the stabilisation's links' estimates (not the articulated swimmer's added mass)
// ring it on for tens of steps. examples/three-link at h = a/20, 40 steps; the reference body's
// lateral speed on the explicit steps after the start (rows 11 to 40) against implicit coupling's
// (tolerance 1e-6), largest difference over the implicit answer's largest speed: explicit from the
// first step (implicit_start: 0) off by a large part of it, the default start of 10 sub-iterated
// steps within a few per cent (measured 2026-12-25: 0.63 and 0.016; the bounds 0.2 and 0.03, ours).
TEST(IbCoupling, AnImpulsiveStartSubIteratedLeavesTheExplicitStepsOnTheImplicitAnswer) {
  const auto run = [](const std::string& coupling, const std::string& name) {
    return run_fishrun(name, {three_link, "--steps", "40", "-s", "backends.ib.cell_size=0.05", "-s", "backends.ib.cells=[200, 160]", "-s",
                              "backends.ib.threads=1", "-s", "coupling=" + coupling});
  };
  const Coast implicit = run("{scheme: implicit, tolerance: 1.0e-6}", "start-implicit");
  const Coast from_first = run("{implicit_start: 0}", "start-explicit");
  const Coast started = run("{}", "start-default");
  for (const Coast* r : {&implicit, &from_first, &started}) {
    ASSERT_EQ(r->code, 0) << r->err;
    ASSERT_EQ(r->rows(), 41u);
  }
  double largest = 0, off_first = 0, off_started = 0;
  for (std::size_t i = 11; i < implicit.rows(); ++i) {
    const double v = implicit.at(i, "ref.vy");
    largest = std::max(largest, std::abs(v));
    off_first = std::max(off_first, std::abs(from_first.at(i, "ref.vy") - v));
    off_started = std::max(off_started, std::abs(started.at(i, "ref.vy") - v));
  }
  for (std::size_t i = 1; i <= 10; ++i) EXPECT_GT(started.at(i, "coupling.iterations"), 1) << i;  // sub-iterated
  EXPECT_EQ(started.at(11, "coupling.iterations"), 1);                                            // then explicit
  std::printf("three-link's lateral speed, rows 11-40, off the implicit answer by %.3f (explicit from step 1) and %.4f "
              "(the first 10 steps sub-iterated) of its largest, %.3f\n",
              off_first / largest, off_started / largest, largest);
  EXPECT_GT(off_first, 0.2 * largest);
  EXPECT_LT(off_started, 0.03 * largest);
}

// The weighted projection gives the fluid's reaction within the step, and the eel's links
// together carry a lateral added mass about 8 times the sum of the links' own estimates (one plate
// of the body's length against eight of a link's): explicit coupling stabilised with the links'
// estimates (added_mass: backend) diverges at the shipped grid (h = l/107; measured: the head's
// speed 20 m/s by step 30, then the CFL step below time.min_dt), while the whole tree's estimate
// on the reference body (added_mass: tree, libs/fsi/src/tree_added_mass.cpp) runs, its head moving
// sideways at the ramp's pace (measured fastest over 150 steps 0.0114 m/s; bound the wave speed
// l/T = 0.0667 m/s).
TEST(IbCoupling, TheTreesAddedMassHoldsTheEelWithTheWeightedProjection) {
  const std::string eel = std::string(FISHKIT_SOURCE_DIR) + "/examples/carling-eel/case.yaml";
  const auto run = [&](const std::string& added_mass, long steps) {
    return run_fishrun("eel-" + added_mass, {eel, "--steps", std::to_string(steps), "-s", "backends.ib.projection=weighted", "-s",
                                             "backends.ib.threads=1", "-s", "coupling.added_mass=" + added_mass});
  };
  const Coast links = run("backend", 40);
  EXPECT_EQ(links.code, 1) << links.err;
  EXPECT_TRUE(links.err.find("not finite") != std::string::npos || links.err.find("below time.min_dt") != std::string::npos)
      << links.err;
  const Coast tree = run("tree", 60);
  ASSERT_EQ(tree.code, 0) << tree.err;
  double fastest = 0;
  for (std::size_t i = 0; i < tree.rows(); ++i) fastest = std::max(fastest, std::hypot(tree.at(i, "ref.vx"), tree.at(i, "ref.vy")));
  std::printf("weighted eel, tree added mass: fastest head speed over 60 steps %.4g m/s\n", fastest);
  EXPECT_LT(fastest, 0.08 / 1.2);
  EXPECT_GT(fastest, 1e-5);
}

// Conservation: the three-link swimmer (neutrally buoyant, examples/three-link at h = a/20) in a
// 6.4a x 6.4a box periodic on both axes, implicit coupling, 100 steps. Nothing outside acts, so
// swimmer + fluid keep the momentum they start with: the fluid starts at rest, the swimmer with its hinges already turning
// (theta1' = 1 at t = 0), P_s(0) = (0, -0.047). The grid's velocity covers the fluid and, inside
// the bodies, fluid moving with them, which for a neutrally buoyant swimmer is the swimmer's own
// momentum; so the grid's total rho sum u h^2 (read from the fields, Float32) must stay P_s(0)
// while the swimmer's own momentum swings. Bound: 3 % of |P_s(0)| (measured 1.1 %: the ellipses are
// 2 cells thick here, so rho sum chi h^2 is not quite their mass; 2.0 % until 2026-12-25, when the
// loads were held over a step in the body frames of its start and the exchange with the fluid
// was first order in dt, a drift that over two periods reached 9 % at h = a/40, make validate's
// conservation-implicit). The stabilised explicit coupling exchanges the same momentum a step
// late, so one step's impulse is in flight at any frame: at h = a/40 over two periods the largest
// departure is 8.7 % (over the impulsive start), 4.6 % after t = 1 (make validate's
// conservation-explicit; until 2026-12-25, when it held the added-mass term in the body frame and
// the last load over the next step whatever its length, the total settled 35 % short).
TEST(IbCoupling, ASwimmerInAPeriodicBoxKeepsTheTotalMomentum) {
  std::vector<std::array<double, 2>> grid;  // rho sum u h^2 per frame (fluid density 1)
  const Coast r = run_fishrun(
      "periodic",
      {three_link, "--steps", "100", "-s", "backends.ib.cell_size=0.05", "-s", "backends.ib.cells=[128, 128]", "-s",
       "backends.ib.origin=[-3.2, -3.2, 0]", "-s", "backends.ib.threads=1", "-s",
       "backends.ib.boundaries={x: [periodic, periodic], y: [periodic, periodic]}", "-s", "output.fields_every=20", "-s",
       "coupling={scheme: implicit, tolerance: 1.0e-6}"},
      [&](const fs::path& run) {
        for (int frame = 0; frame <= 5; ++frame) {
          char name[32];
          std::snprintf(name, sizeof name, "ib_%06d.vti", frame);
          if (!fs::exists(run / "fields" / name)) return;
          const auto fields = fish::post::read_vti(run / "fields" / name);
          const fish::post::Field& u = fields.at("velocity");
          double px = 0, py = 0;
          for (std::size_t k = 0; k < u.samples(); ++k) px += u.values[k * u.components], py += u.values[k * u.components + 1];
          grid.push_back({px * u.spacing[0] * u.spacing[1], py * u.spacing[0] * u.spacing[1]});
        }
      });
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(r.rows(), 101u);
  ASSERT_EQ(grid.size(), 6u);
  const std::array<double, 2> start{r.at(0, "sys.px"), r.at(0, "sys.py")};
  double largest_drift = 0;
  for (std::size_t frame = 0; frame < grid.size(); ++frame) {
    const std::size_t row = 20 * frame;
    if (frame > 0) largest_drift = std::max(largest_drift, std::hypot(grid[frame][0] - start[0], grid[frame][1] - start[1]));
    std::printf("step %3zu: swimmer (%+.4e, %+.4e), grid's total (%+.4e, %+.4e)\n", row, r.at(row, "sys.px"), r.at(row, "sys.py"),
                grid[frame][0], grid[frame][1]);
  }
  std::printf("largest |grid's total - P_s(0)| / |P_s(0)| = %.3f\n", largest_drift / std::hypot(start[0], start[1]));
  EXPECT_GT(std::hypot(start[0], start[1]), 0.04);
  EXPECT_LT(largest_drift, 0.03 * std::hypot(start[0], start[1]));
}

}  // namespace
