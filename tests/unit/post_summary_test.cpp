// The summary's figures on synthetic series whose answers are known in closed form. Signals are
// sampled at dt = 1e-3 with cycle ends on samples: the trapezoidal rule integrates periodic
// signals over whole periods to round-off, so steady figures are checked to 1e-9 (relative);
// transients (exponentials) to the rule's O(dt^2) error, 1e-6.
#include "fish/post/summary.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fish/backend/loader.hpp"
#include "post_fixture.hpp"

namespace fish::post {
namespace {

const double w = 2 * M_PI;  // period 1 s

SummarySetup two_bodies() {
  SummarySetup s;
  s.name = "synthetic";
  s.period = 1, s.length = 0.1, s.viscosity = 1e-6;
  s.reference = "body";
  s.bodies = {"body", "fin"}, s.propulsors = {"fin"}, s.actuated_joints = {"J"};
  return s;
}

// U = U0 + a sin(wt), F_P = b + c sin(wt), F_T = m a w cos(wt) (zero mean), P_joint = p0 + p1 sin^2(wt):
// mean U = U0, fluctuation a / U0, P_out = mean(F_P U) = b U0 + c a / 2, P_c = p0 + p1 / 2.
TEST(Summary, SteadySinusoidsGiveTheClosedForms) {
  const double U0 = 0.2, a = 0.01, b = 0.03, c = 0.02, m = 0.5, p0 = 0.004, p1 = 0.002, A = 0.05;
  const Series s = test::make_series(10, 1e-3, {"body", "fin"}, {"J"},
                                     {{"ref.vx", [&](double t) { return U0 + a * std::sin(w * t); }},
                                      {"ref.x", [&](double t) { return U0 * t + a / w * (1 - std::cos(w * t)); }},
                                      {"fin.Fx", [&](double t) { return b + c * std::sin(w * t); }},
                                      {"body.Fx", [&](double t) { return m * a * w * std::cos(w * t) - b - c * std::sin(w * t); }},
                                      {"J.power", [&](double t) { return p0 + p1 * std::pow(std::sin(w * t), 2); }}});
  SummarySetup setup = two_bodies();
  setup.amplitude = A;
  const Summary r = summarise(setup, s);
  ASSERT_EQ(r.cycles.size(), 10u);
  EXPECT_TRUE(r.quasi_steady());
  ASSERT_TRUE(r.cycles_to_quasi_steady);
  EXPECT_EQ(*r.cycles_to_quasi_steady, 1);  // the first cycle has no previous one to compare with
  EXPECT_EQ(r.window_first, 1);
  EXPECT_EQ(r.window_last, 9);
  EXPECT_NEAR(r.speed, U0, 1e-9 * U0);
  EXPECT_NEAR(r.fluctuation_percent, 100 * a / U0, 1e-9);
  EXPECT_NEAR(r.total_force, 0, 1e-12);
  EXPECT_NEAR(r.propulsive_force, b, 1e-9 * b);
  EXPECT_NEAR(r.output_power, b * U0 + c * a / 2, 1e-9 * b * U0);
  EXPECT_NEAR(r.consumed_power, p0 + p1 / 2, 1e-9 * p0);
  ASSERT_TRUE(r.efficiency);
  EXPECT_NEAR(*r.efficiency, (b * U0 + c * a / 2) / (p0 + p1 / 2), 1e-9);
  EXPECT_NEAR(r.reynolds, U0 * 0.1 / 1e-6, 1e-9 * r.reynolds);
  ASSERT_TRUE(r.strouhal);
  EXPECT_NEAR(*r.strouhal, A / U0, 1e-9);
  EXPECT_FALSE(r.zero_crossing_time);
  EXPECT_NEAR(r.body_force_along[1], b, 1e-9 * b);
  EXPECT_NEAR(r.heading_change_deg, 0, 1e-12);
}

// A swimmer whose mean speed is under 1 % of its speed's swing (max - min over the averaged cycles)
// goes nowhere on average, and the summary says so: U = U0 + a sin(wt), swing 2a, warned at U0 =
// 0.019 a and at U0 = 0 (the vacuum pufferfish's case: a mean of recoil and round-off), not at
// 0.021 a, nor where the case prescribes the translation.
TEST(Summary, ASwimmerThatHardlyMovesOnAverageIsWarnedOf) {
  const double a = 0.01;
  const auto warnings = [&](double U0) {
    const Series s = test::make_series(4, 1e-3, {"body", "fin"}, {"J"},
                                       {{"ref.vx", [&](double t) { return U0 + a * std::sin(w * t); }},
                                        {"ref.x", [&](double t) { return U0 * t + a / w * (1 - std::cos(w * t)); }},
                                        {"J.power", [](double) { return 1e-3; }}});
    return summarise(two_bodies(), s).warnings;
  };
  const auto hardly_moves = [](const std::string& w) {
    return w.find("is under 1 % of its swing over the averaged cycles") != std::string::npos &&
           w.find("the swimmer hardly moves on average") != std::string::npos;
  };
  const std::vector<std::string> slow = warnings(0.019 * a);
  ASSERT_EQ(slow.size(), 1u);
  EXPECT_TRUE(hardly_moves(slow[0])) << slow[0];
  EXPECT_NE(slow[0].find("U = 0.00019 m/s"), std::string::npos) << slow[0];
  // At U0 = 0 the cycles' means differ by more than 1 % of a mean of round-off, so it is not
  // quasi-steady either, and says that first.
  const std::vector<std::string> still = warnings(0);
  ASSERT_EQ(still.size(), 2u);
  EXPECT_NE(still[0].find("not quasi-steady"), std::string::npos) << still[0];
  EXPECT_TRUE(hardly_moves(still[1])) << still[1];
  EXPECT_TRUE(warnings(0.021 * a).empty());
  // A prescribed translation (a driven wing's stroke) is the case's speed, not swum: not told.
  SummarySetup driven = two_bodies();
  driven.prescribed[0] = true;
  const Series stroke = test::make_series(4, 1e-3, {"body", "fin"}, {"J"},
                                          {{"ref.vx", [&](double t) { return 0.019 * a + a * std::sin(w * t); }},
                                           {"J.power", [](double) { return 1e-3; }}});
  for (const std::string& said : summarise(driven, stroke).warnings) EXPECT_FALSE(hardly_moves(said)) << said;
}

// A swimmer starting from rest, U = U0 (1 - exp(-t/tau)), F_T = m dU/dt: the cycle means are
// U_k = U0 (1 - tau (e^(-k/tau) - e^(-(k+1)/tau))) and F_T,k = m U0 (e^(-k/tau) - e^(-(k+1)/tau)),
// the RMS of F_P = b + c sin(wt) is sqrt(b^2 + c^2/2); the first quasi-steady cycle follows.
TEST(Summary, QuasiSteadyDetectionFindsTheKnownTransientsEnd) {
  const double U0 = 0.1, tau = 1.5, m = 1, b = 0.2, c = 0.1;
  const int cycles = 20;
  const Series s = test::make_series(cycles, 1e-3, {"body", "fin"}, {"J"},
                                     {{"ref.vx", [&](double t) { return U0 * (1 - std::exp(-t / tau)); }},
                                      {"fin.Fx", [&](double t) { return b + c * std::sin(w * t); }},
                                      {"body.Fx", [&](double t) {
                                         return m * U0 / tau * std::exp(-t / tau) - b - c * std::sin(w * t);
                                       }}});
  SummarySetup setup = two_bodies();
  for (double speed_tolerance : {0.01, 0.001}) {
    setup.speed_tolerance = speed_tolerance;
    const auto mean_u = [&](int k) { return U0 * (1 - tau * (std::exp(-k / tau) - std::exp(-(k + 1) / tau))); };
    const auto mean_f = [&](int k) { return m * U0 * (std::exp(-k / tau) - std::exp(-(k + 1) / tau)); };
    const double rms = std::sqrt(b * b + c * c / 2);
    int expected = cycles;
    for (int k = cycles - 1; k >= 1; --k) {
      const double speed_ratio = std::abs(mean_u(k) - mean_u(k - 1)) / (speed_tolerance * mean_u(k));
      const double force_ratio = std::abs(mean_f(k)) / (setup.force_tolerance * rms);
      // The test is meaningful only away from the thresholds (the rule's error is ~1e-7).
      ASSERT_GT(std::abs(speed_ratio - 1), 1e-3);
      ASSERT_GT(std::abs(force_ratio - 1), 1e-3);
      if (speed_ratio > 1 || force_ratio > 1) break;
      expected = k;
    }
    ASSERT_LT(expected, cycles - 2) << "the transient must end inside the run";
    const Summary r = summarise(setup, s);
    ASSERT_TRUE(r.cycles_to_quasi_steady) << speed_tolerance;
    EXPECT_EQ(*r.cycles_to_quasi_steady, expected) << speed_tolerance;
    for (int k = 0; k < cycles; ++k) {
      EXPECT_NEAR(r.cycles[k].speed, mean_u(k), 1e-6 * U0);
      EXPECT_NEAR(r.cycles[k].total_force, mean_f(k), 1e-6 * m * U0);
    }
    EXPECT_NEAR(r.speed, (U0 * (cycles - expected) - U0 * tau * (std::exp(-expected / tau) - std::exp(-cycles / tau))) /
                             (cycles - expected), 1e-6 * U0);
  }
  // A run that stops before the transient ends is not quasi-steady; it says so and averages the last cycle.
  const Summary early = summarise(two_bodies(), test::make_series(3, 1e-3, {"body", "fin"}, {"J"},
                                                                  {{"ref.vx", [&](double t) { return U0 * (1 - std::exp(-t / tau)); }}}));
  EXPECT_FALSE(early.quasi_steady());
  EXPECT_EQ(early.window_first, 2);
  ASSERT_EQ(early.warnings.size(), 1u);
  EXPECT_NE(early.warnings[0].find("not quasi-steady"), std::string::npos);
}

// Pushed back by a current: x = -t/2 + t^2/4, U = -1/2 + t/2: the speed crosses zero at t = 1 (the
// least displacement) and the swimmer is back at its start at t = 2 (thesis Ch. 6's two times).
TEST(Summary, CurrentTimesOfZeroSpeedAndReturn) {
  const Series s = test::make_series(4, 1e-3, {"body", "fin"}, {"J"},
                                     {{"ref.vx", [](double t) { return -0.5 + 0.5 * t; }},
                                      {"ref.x", [](double t) { return -0.5 * t + 0.25 * t * t; }}});
  const Summary r = summarise(two_bodies(), s);
  ASSERT_TRUE(r.zero_crossing_time);
  ASSERT_TRUE(r.back_at_start_time);
  EXPECT_NEAR(*r.zero_crossing_time, 1.0, 1e-9);
  EXPECT_NEAR(*r.back_at_start_time, 2.0, 1e-6);
  // A small recoil (less than 1 % of the length) is not a current.
  const Series recoil = test::make_series(4, 1e-3, {"body", "fin"}, {"J"},
                                          {{"ref.vx", [](double t) { return t < 0.1 ? -0.001 : 0.1; }},
                                           {"ref.x", [](double t) { return t < 0.1 ? -0.001 * t : -1e-4 + 0.1 * (t - 0.1); }}});
  EXPECT_FALSE(summarise(two_bodies(), recoil).zero_crossing_time);
  EXPECT_FALSE(summarise(two_bodies(), recoil).pushed_back);
}

// Pushed back for the whole run, its stroke making the speed blip above zero early on (U = 0.1 for
// 0.2 < t < 0.3, else -0.5): the displacement never turns round, so the speed has not crossed zero
// as the thesis means it (a 0.08 BL/s current's BC fish on hydro was reported crossing at 1.3 T,
// where a blip crossed, though it went back for all 30 cycles).
TEST(Summary, ASwimmerStillGoingBackAtTheEndHasNotCrossedZero) {
  const auto u = [](double t) { return t > 0.2 && t < 0.3 ? 0.1 : -0.5; };
  const auto x = [](double t) {
    return t <= 0.2 ? -0.5 * t : t < 0.3 ? -0.1 + 0.1 * (t - 0.2) : -0.09 - 0.5 * (t - 0.3);
  };
  const Series s = test::make_series(4, 1e-3, {"body", "fin"}, {"J"}, {{"ref.vx", u}, {"ref.x", x}});
  const Summary r = summarise(two_bodies(), s);
  EXPECT_TRUE(r.pushed_back);
  EXPECT_FALSE(r.zero_crossing_time);
  EXPECT_FALSE(r.back_at_start_time);
  EXPECT_EQ(to_json(r)["pushed_back"], true);
  EXPECT_TRUE(to_json(r)["speed_crosses_zero"]["time"].is_null());
  const std::string table = markdown({r});
  EXPECT_NE(table.find("| speed crosses zero | not by the end |"), std::string::npos) << table;
  EXPECT_NE(table.find("| back at start | not by the end |"), std::string::npos) << table;
  // Turned round before the end, the same run has its crossing where the displacement is least.
  const auto u2 = [&](double t) { return t < 3 ? u(t) : 0.5; };
  const auto x2 = [&](double t) { return t < 3 ? x(t) : x(3) + 0.5 * (t - 3); };
  const Summary turned = summarise(two_bodies(), test::make_series(4, 1e-3, {"body", "fin"}, {"J"},
                                                                   {{"ref.vx", u2}, {"ref.x", x2}}));
  ASSERT_TRUE(turned.zero_crossing_time);
  EXPECT_NEAR(*turned.zero_crossing_time, 3.0, 1e-3);
  EXPECT_FALSE(turned.back_at_start_time);  // x(4) = -1.44 + 0.5 < 0
  EXPECT_NE(markdown({turned}).find("| back at start | not by the end |"), std::string::npos);
  // A swimmer never pushed back has neither row.
  const Summary forward = summarise(two_bodies(), test::make_series(4, 1e-3, {"body", "fin"}, {"J"},
                                                                    {{"ref.vx", [](double) { return 0.1; }},
                                                                     {"ref.x", [](double t) { return 0.1 * t; }}}));
  EXPECT_FALSE(forward.pushed_back);
  EXPECT_EQ(markdown({forward}).find("speed crosses zero"), std::string::npos);
}

// The heading axis follows the reference body: a swimmer turned 90 deg swimming along +Y.
TEST(Summary, HeadingAxisFollowsTheReferenceBody) {
  const double h = std::sqrt(0.5);
  const Series s = test::make_series(2, 1e-3, {"body", "fin"}, {"J"},
                                     {{"ref.vy", [](double) { return 0.3; }},
                                      {"ref.qw", [&](double) { return h; }},
                                      {"ref.qz", [&](double) { return h; }},
                                      {"fin.Fy", [](double) { return 0.01; }}});
  SummarySetup setup = two_bodies();
  EXPECT_NEAR(summarise(setup, s).speed, 0, 1e-15);
  setup.axis = Axis::heading;
  const Summary r = summarise(setup, s);
  EXPECT_NEAR(r.speed, 0.3, 1e-12);
  EXPECT_NEAR(r.propulsive_force, 0.01, 1e-12);
}

// A swimmer turning round at a steady 0.1 m/s along its own heading (yaw pi t / 4: three
// quarters of a turn over the run) goes back along its first heading, but it is not pushed back:
// along the heading its path is the speed's integral. Along earth's x it is (its x falls to
// -u / w = -0.127 m at the end, against a length of 0.1 m), and still going back there.
TEST(Summary, ASwimmerTurningRoundIsNotPushedBackAlongItsHeading) {
  const double w = M_PI / 4, u = 0.1;
  const Series s = test::make_series(6, 1e-3, {"body", "fin"}, {"J"},
                                     {{"ref.qw", [&](double t) { return std::cos(w * t / 2); }},
                                      {"ref.qz", [&](double t) { return std::sin(w * t / 2); }},
                                      {"ref.vx", [&](double t) { return u * std::cos(w * t); }},
                                      {"ref.vy", [&](double t) { return u * std::sin(w * t); }},
                                      {"ref.x", [&](double t) { return u / w * std::sin(w * t); }},
                                      {"ref.y", [&](double t) { return u / w * (1 - std::cos(w * t)); }}});
  SummarySetup setup = two_bodies();
  setup.axis = Axis::heading;
  const Summary heading = summarise(setup, s);
  EXPECT_NEAR(heading.speed, u, 1e-9);
  EXPECT_FALSE(heading.pushed_back);
  EXPECT_EQ(markdown({heading}).find("speed crosses zero"), std::string::npos);
  setup.axis = Axis::earth_x;
  const Summary x = summarise(setup, s);
  EXPECT_TRUE(x.pushed_back);
  EXPECT_FALSE(x.zero_crossing_time);
}

// Deforming fins: P_c adds the power their deformation puts into the fluid, from the backend's
// per-body power frames; without them the summary says P_c leaves it out.
TEST(Summary, DeformingBodiesPowerComesFromTheBackendsFrames) {
  const Series s = test::make_series(3, 1e-3, {"body", "fin"}, {"J"},
                                     {{"ref.vx", [](double) { return 0.1; }}, {"J.power", [](double) { return 0.002; }}});
  SummarySetup setup = two_bodies();
  setup.deforming_bodies = {"fin"};
  std::vector<PowerFrame> frames;
  for (int k = 0; k <= 30; ++k) frames.push_back({k * 0.1, {"body", "fin"}, {0, 0.5}, {0, 0.001 + 0.0005 * (k % 2)}});
  const Summary with = summarise(setup, s, frames);
  // Window: cycles 2-3 (t in [1, 3]): 20 intervals, the deformation power alternates 0.001/0.0015.
  EXPECT_NEAR(with.deformation_power, 0.00125, 1e-12);
  EXPECT_NEAR(with.consumed_power, 0.00325, 1e-12);
  EXPECT_NE(with.consumed_power_source.find("backend"), std::string::npos);
  EXPECT_TRUE(with.warnings.empty());  // 10 frames a period
  std::vector<PowerFrame> sparse;
  for (int k = 0; k <= 12; ++k) sparse.push_back({k * 0.25, {"body", "fin"}, {0, 0.5}, {0, 0.001}});
  const Summary coarse = summarise(setup, s, sparse);
  EXPECT_NEAR(coarse.deformation_power, 0.001, 1e-12);
  ASSERT_EQ(coarse.warnings.size(), 1u);
  EXPECT_NE(coarse.warnings[0].find("sampled 4 times a period"), std::string::npos) << coarse.warnings[0];
  const Summary without = summarise(setup, s);
  EXPECT_NEAR(without.consumed_power, 0.002, 1e-12);
  EXPECT_FALSE(without.warnings.empty());
}

// A towed, heaving and pitching fin (the cupping-fin case): x, y and yaw prescribed, post.tow x.
// The drive's power per part, P_x = d0 + d1 sin(wt) (the tow), P_y = h0 + h1 sin^2(wt) (heave),
// P_rot = q0 + q1 cos(wt) (pitch): P_c = P_joint + h0 + h1 / 2 + q0 and the towing power d0. With
// no tow named every prescribed DOF's drive counts; a series without the columns (a run folder
// from before they were written) leaves the drive out and says so.
TEST(Summary, TheReferenceBodysDriveCountsInTheConsumedPowerButTheTow) {
  const double u = 0.1, d0 = 0.003, d1 = 0.002, h0 = 0.004, h1 = 0.006, q0 = 0.001, q1 = 0.0005, pj = 0.0002;
  const Series s = test::make_series(3, 1e-3, {"body", "fin"}, {"J"},
                                     {{"ref.vx", [&](double) { return u; }},
                                      {"ref.x", [&](double t) { return u * t; }},
                                      {"J.power", [&](double) { return pj; }},
                                      {"ref.power.x", [&](double t) { return d0 + d1 * std::sin(w * t); }},
                                      {"ref.power.y", [&](double t) { return h0 + h1 * std::pow(std::sin(w * t), 2); }},
                                      {"ref.power.z", [&](double) { return 0.0; }},
                                      {"ref.power.rotation", [&](double t) { return q0 + q1 * std::cos(w * t); }}});
  SummarySetup setup = two_bodies();
  setup.prescribed = {true, true, false, false, false, true};
  setup.tow = 0;
  const Summary towed = summarise(setup, s);
  EXPECT_NEAR(towed.reference_power, h0 + h1 / 2 + q0, 1e-9 * h0);
  ASSERT_TRUE(towed.towing_power);
  EXPECT_NEAR(*towed.towing_power, d0, 1e-9 * d0);
  EXPECT_NEAR(towed.consumed_power, pj + h0 + h1 / 2 + q0, 1e-9 * h0);
  EXPECT_NE(towed.consumed_power_source.find("not the tow along x"), std::string::npos) << towed.consumed_power_source;
  EXPECT_NEAR(towed.cycles[1].reference_power, h0 + h1 / 2 + q0, 1e-9 * h0);
  EXPECT_NEAR(towed.cycles[1].towing_power, d0, 1e-9 * d0);
  EXPECT_NE(markdown({towed}).find("towing power"), std::string::npos);

  setup.tow.reset();
  const Summary driven = summarise(setup, s);
  EXPECT_FALSE(driven.towing_power);
  EXPECT_NEAR(driven.consumed_power, pj + d0 + h0 + h1 / 2 + q0, 1e-9 * h0);
  EXPECT_EQ(markdown({driven}).find("towing power"), std::string::npos);

  const Series old = test::make_series(3, 1e-3, {"body", "fin"}, {"J"},
                                       {{"ref.vx", [&](double) { return u; }}, {"J.power", [&](double) { return pj; }}});
  const Summary before = summarise(setup, old);
  EXPECT_NEAR(before.consumed_power, pj, 1e-12);
  ASSERT_FALSE(before.warnings.empty());
  EXPECT_NE(before.warnings.back().find("no ref.power"), std::string::npos) << before.warnings.back();
}

// A foil held in a stream (post.current [-0.2, 0, 0]: the water comes at it from ahead): its speed
// through the water U is 0.2 though it does not move, P_out = F_P U = 0.2 b, Re = 0.2 L / nu. The
// pushed-back times stay over the ground: a held foil is not pushed back.
TEST(Summary, ABodyHeldInAStreamSwimsAtTheStreamsSpeed) {
  const double b = 0.03, c = 0.01, p0 = 0.02;
  const Series s = test::make_series(4, 1e-3, {"body", "fin"}, {"J"},
                                     {{"fin.Fx", [&](double t) { return b + c * std::sin(w * t); }},
                                      {"body.Fx", [&](double t) { return -b - c * std::sin(w * t); }},
                                      {"J.power", [&](double) { return p0; }}});
  SummarySetup setup = two_bodies();
  setup.current = {-0.2, 0, 0};
  const Summary r = summarise(setup, s);
  EXPECT_NEAR(r.speed, 0.2, 1e-12);
  EXPECT_NEAR(r.output_power, 0.2 * b, 1e-9 * b);
  ASSERT_TRUE(r.efficiency);
  EXPECT_NEAR(*r.efficiency, 0.2 * b / p0, 1e-9);
  EXPECT_NEAR(r.reynolds, 0.2 * 0.1 / 1e-6, 1e-6);
  EXPECT_FALSE(r.zero_crossing_time);
  EXPECT_EQ(to_json(r)["current"], nlohmann::json({-0.2, 0, 0}));
  setup.current = {0, 0, 0};
  EXPECT_NEAR(summarise(setup, s).speed, 0, 1e-15);  // over the ground, as the thesis has it
}

// Where the series carries the deforming bodies' power (the backend's power entry, every row), the
// summary takes it from there, not from the field frames: fin.deformation_power = d0 + d1 sin(wt).
TEST(Summary, DeformingBodiesPowerComesFromTheSeriesWhereItIsThere) {
  const double d0 = 0.0015, d1 = 0.001;
  const Series s = test::make_series(3, 1e-3, {"body", "fin"}, {"J"},
                                     {{"ref.vx", [](double) { return 0.1; }},
                                      {"J.power", [](double) { return 0.002; }},
                                      {"fin.deformation_power", [&](double t) { return d0 + d1 * std::sin(w * t); }}});
  SummarySetup setup = two_bodies();
  setup.deforming_bodies = {"fin"};
  std::vector<PowerFrame> sparse;  // would give 0.004 and a warning
  for (int k = 0; k <= 12; ++k) sparse.push_back({k * 0.25, {"body", "fin"}, {0, 0.5}, {0, 0.004}});
  const Summary r = summarise(setup, s, sparse);
  EXPECT_NEAR(r.deformation_power, d0, 1e-9 * d0);
  EXPECT_NEAR(r.consumed_power, 0.002 + d0, 1e-9 * d0);
  EXPECT_NE(r.consumed_power_source.find("series.csv"), std::string::npos) << r.consumed_power_source;
  EXPECT_TRUE(r.warnings.empty());
}

// A run shorter than its period, or a case without one: the whole run, said in a warning.
TEST(Summary, ShortRunsAndNoPeriodUseTheWholeRun) {
  const Series s = test::make_series(0.5, 1e-3, {"body", "fin"}, {"J"}, {{"ref.vx", [](double t) { return t; }}});
  const Summary r = summarise(two_bodies(), s);
  EXPECT_TRUE(r.partial);
  EXPECT_NEAR(r.speed, 0.25, 1e-12);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("less than one period"), std::string::npos);
  // The table names no cycle it did not average.
  const std::string table = markdown({r});
  EXPECT_NE(table.find("| cycles averaged | none: the whole run |"), std::string::npos) << table;
  SummarySetup none = two_bodies();
  none.period = 0;
  EXPECT_NE(summarise(none, s).warnings[0].find("no period"), std::string::npos);
}

// A series of one row (a run stopped at its start, --steps 0) covers no time: refused at the
// series' first row, instead of a table of "means" that are that row's values.
TEST(Summary, ARunOfOneRowIsRefused) {
  const Series s = test::make_series(0, 1e-3, {"body", "fin"}, {"J"}, {{"ref.vx", [](double) { return 0.1; }}});
  ASSERT_EQ(s.rows(), 1u);
  try {
    summarise(two_bodies(), s);
    ADD_FAILURE() << "summarised";
  } catch (const cases::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("synthetic/series.csv:3:1: one row (t = 0 s)"), std::string::npos) << e.what();
  }
}

// A period under two of the series' rows has no cycle to average: refused (before 2026-12-24,
// --period 1e-300 counted 1e301 cycles into an int, undefined, and gave U = 0); under 8 rows a
// period the means alias, said in a warning. Rows every 0.1 s over 4 s.
TEST(Summary, APeriodShorterThanTheSeriesSamplingIsRefused) {
  const Series s = test::make_series(4, 0.1, {"body", "fin"}, {"J"}, {{"ref.vx", [](double) { return 0.1; }}});
  SummarySetup setup = two_bodies();
  for (const double period : {1e-300, 1e-6, 0.19}) {
    setup.period = period;
    try {
      summarise(setup, s);
      ADD_FAILURE() << period;
    } catch (const cases::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("shorter than two rows of the series"), std::string::npos) << e.what();
    }
  }
  setup.period = 0.5;  // 5 rows a period
  const Summary coarse = summarise(setup, s);
  ASSERT_EQ(coarse.warnings.size(), 1u);
  EXPECT_NE(coarse.warnings[0].find("the series has 5 rows a period"), std::string::npos) << coarse.warnings[0];
  EXPECT_NEAR(coarse.speed, 0.1, 1e-12);
  setup.period = 1;  // 10
  EXPECT_TRUE(summarise(setup, s).warnings.empty());
  setup.last_cycles = 9;  // of 4
  const Summary all = summarise(setup, s);
  ASSERT_EQ(all.warnings.size(), 1u);
  EXPECT_EQ(all.warnings[0], "averaged over the 4 complete cycles the run has, not the last 9 asked for");
  EXPECT_EQ(all.window_first, 0);
}

// Over part of a period the ratio P_out / P_c is no efficiency (the motion's kinetic energy is in
// it): withheld, with a warning; over whole cycles it is given. St takes the motion's frequency,
// 1 / period, whatever the run's length: A / (T U) = 0.05 / (1 x 0.1) = 0.5.
TEST(Summary, AShortRunHasNoEfficiencyAndItsStrouhalNumberUsesThePeriod) {
  const auto series = [](double end) {
    return test::make_series(end, 1e-3, {"body", "fin"}, {"J"},
                             {{"ref.vx", [](double) { return 0.1; }}, {"fin.Fx", [](double) { return 0.02; }},
                              {"J.power", [](double) { return 0.004; }}});
  };
  SummarySetup setup = two_bodies();
  setup.amplitude = 0.05;
  const Summary short_run = summarise(setup, series(0.3));
  ASSERT_TRUE(short_run.partial);
  EXPECT_NEAR(short_run.consumed_power, 0.004, 1e-12);
  EXPECT_FALSE(short_run.efficiency);
  ASSERT_FALSE(short_run.warnings.empty());
  EXPECT_NE(short_run.warnings[0].find("no Froude efficiency"), std::string::npos) << short_run.warnings[0];
  ASSERT_TRUE(short_run.strouhal);
  EXPECT_NEAR(*short_run.strouhal, 0.5, 1e-12);
  const Summary whole = summarise(setup, series(2));
  ASSERT_FALSE(whole.partial);
  ASSERT_TRUE(whole.efficiency);
  EXPECT_NEAR(*whole.efficiency, 0.02 * 0.1 / 0.004, 1e-12);
  EXPECT_NEAR(*whole.strouhal, 0.5, 1e-12);
}

// fishrun --until stops a run at the step nearest its time (and fishrun before it landed on
// time.end stopped every run so), so a run of 3 periods at dt = 1.1 ms ends 0.3 ms (less than half a
// step) short of t = 3: three complete cycles, the last to the last row.
// 10 ms short (ten steps) the third cycle is not complete.
TEST(Summary, ACycleEndingWithinHalfAStepOfTheLastRowIsComplete) {
  const Series s = test::make_series(3, 1.1e-3, {"body", "fin"}, {"J"}, {{"ref.vx", [](double) { return 0.1; }}});
  ASSERT_LT(s.time().back(), 3 - 2e-4);
  const Summary r = summarise(two_bodies(), s);
  EXPECT_FALSE(r.partial);
  ASSERT_EQ(r.cycles.size(), 3u);
  EXPECT_EQ(r.cycles.back().end, s.time().back());
  EXPECT_NEAR(r.cycles.back().speed, 0.1, 1e-12);
  EXPECT_EQ(summarise(two_bodies(), test::make_series(2.99, 1e-3, {"body", "fin"}, {"J"}, {})).cycles.size(), 2u);
  // Nor does it make a run of less than a period a whole one.
  EXPECT_TRUE(summarise(two_bodies(), test::make_series(0.99, 1e-3, {"body", "fin"}, {"J"}, {})).partial);
}

TEST(Summary, MarkdownAndCsvCarryEveryRun) {
  const Series s = test::make_series(3, 1e-3, {"body", "fin"}, {"J"}, {{"ref.vx", [](double) { return 0.1; }}});
  Summary a = summarise(two_bodies(), s), b = a;
  a.run = "rigid", b.run = "flexible";
  const std::string md = markdown({a, b});
  EXPECT_NE(md.find("| | rigid | flexible |"), std::string::npos) << md;
  EXPECT_NE(md.find("| mean speed U (BL/s) | 1 | 1 |"), std::string::npos) << md;
  const std::string csv = summary_csv({a, b});
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_NEAR(to_json(a)["speed"]["body_lengths_per_second"].get<double>(), 1.0, 1e-12);
}

// From a case: the default propulsors are every body but the reference; the default length is the
// swimmer's extent at t = 0 (the eel starts straight: its length l = 0.08 m).
TEST(Summary, SetupFromTheEelExample) {
  cases::LoadOptions o;
  o.backend_schemas = backend::Registry::discover(backend::plugin_search_path({})).config_schemas();
  const cases::Case c = cases::load_case(std::string(FISHKIT_SOURCE_DIR) + "/examples/carling-eel/case.yaml", o);
  const SummarySetup s = summary_setup(c, {});
  EXPECT_EQ(s.propulsors.size(), c.bodies.size() - 1);
  EXPECT_NEAR(s.length, 0.08, 1e-12);
  EXPECT_NEAR(s.period, *c.time.period, 0);
  EXPECT_EQ(s.actuated_joints.size(), 7u);
  EXPECT_FALSE(s.driven_reference());  // x held through the ramp is not a prescribed motion
  EXPECT_FALSE(s.tow);
  SummaryOptions given;
  given.length = 0.5, given.propulsors = std::vector<std::string>{"S8"};
  const SummarySetup g = summary_setup(c, given);
  EXPECT_EQ(g.length, 0.5);
  EXPECT_EQ(g.propulsors, std::vector<std::string>{"S8"});
  given.propulsors = std::vector<std::string>{"tail"};
  EXPECT_THROW(summary_setup(c, given), cases::InputError);
}

// The cupping fin's peduncle: towed along x (post.tow), heave and pitch prescribed.
TEST(Summary, SetupFromTheCuppingFinExample) {
  cases::LoadOptions o;
  o.backend_schemas = backend::Registry::discover(backend::plugin_search_path({})).config_schemas();
  const cases::Case c = cases::load_case(std::string(FISHKIT_SOURCE_DIR) + "/examples/cupping-fin/case.yaml", o);
  const SummarySetup s = summary_setup(c, {});
  EXPECT_TRUE(s.driven_reference());
  EXPECT_EQ(s.prescribed, (std::array<bool, 6>{true, true, false, false, false, true}));
  ASSERT_TRUE(s.tow);
  EXPECT_EQ(*s.tow, 0);
}

}  // namespace
}  // namespace fish::post
