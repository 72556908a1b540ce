// Convergence under refinement (libs/post/src/convergence.cpp): the observed order, Richardson's
// extrapolation and Roache's GCI on values of known f(h) = f_0 + a h^p, and the cases without an
// order. The values are exact functions of h, so the figures are recovered to rounding (1e-9
// relative for the bisection's p, which stops at 1e-12).
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "fish/post/convergence.hpp"

using fish::post::convergence;
using fish::post::observed_order;

TEST(PostConvergence, ThreeGridsGiveTheOrderAndTheLimit) {
  const auto f = [](double h) { return 2 + 0.5 * std::pow(h, 1.5); };
  // Given coarse first: sorted finest first.
  const auto c = convergence({0.4, 0.1, 0.2}, {f(0.4), f(0.1), f(0.2)}, 1);
  ASSERT_EQ(c.h.size(), 3u);
  EXPECT_EQ(c.h[0], 0.1);
  EXPECT_EQ(c.value[0], f(0.1));
  EXPECT_EQ(c.given, (std::vector<std::size_t>{1, 2, 0}));
  EXPECT_TRUE(c.observed);
  EXPECT_TRUE(c.note.empty());
  EXPECT_NEAR(c.order, 1.5, 1e-9);
  EXPECT_NEAR(c.extrapolated, 2, 1e-9);
  // Roache's GCI of the finest value: 1.25 |f1 - f2| / ((r^p - 1) |f1|), r = 2.
  EXPECT_NEAR(c.gci, 1.25 * (f(0.2) - f(0.1)) / ((std::pow(2, 1.5) - 1) * f(0.1)), 1e-9);
}

TEST(PostConvergence, UnevenRatiosToo) {
  const auto f = [](double h) { return -1 + 3 * h * h; };
  const auto c = convergence({0.1, 0.15, 0.3}, {f(0.1), f(0.15), f(0.3)}, 1);
  EXPECT_NEAR(c.order, 2, 1e-9);
  EXPECT_NEAR(c.extrapolated, -1, 1e-9);
  EXPECT_NEAR(observed_order(f(0.1), f(0.15), f(0.3), 0.1, 0.15, 0.3), 2, 1e-9);
}

TEST(PostConvergence, TwoGridsTakeTheOrderGiven) {
  const auto f = [](double h) { return 1 + h * h; };
  const auto c = convergence({0.2, 0.1}, {f(0.2), f(0.1)}, 2);
  EXPECT_FALSE(c.observed);
  EXPECT_EQ(c.order, 2);
  EXPECT_NEAR(c.extrapolated, 1, 1e-12);
  EXPECT_NEAR(c.gci, 3 * (f(0.2) - f(0.1)) / (3 * f(0.1)), 1e-12);  // Fs = 3, r^p - 1 = 3
  // Assumed wrong (1 for a second-order figure), the limit is off by what that costs.
  EXPECT_NEAR(convergence({0.2, 0.1}, {f(0.2), f(0.1)}, 1).extrapolated, f(0.1) - (f(0.2) - f(0.1)), 1e-12);
}

TEST(PostConvergence, NoOrderWhereTheValuesDoNotConvergeMonotonically) {
  const auto c = convergence({0.1, 0.2, 0.4}, {1.0, 1.2, 0.9}, 1);
  EXPECT_TRUE(std::isnan(c.order));
  EXPECT_TRUE(std::isnan(c.extrapolated));
  EXPECT_TRUE(std::isnan(c.gci));
  EXPECT_EQ(c.note, "not monotone");
  // Diverging (the steps grow as h falls): no order in 0.1 .. 8 either.
  EXPECT_TRUE(std::isnan(observed_order(1.0, 0.5, 0.4, 0.1, 0.2, 0.4)));
  // The same on every grid: converged, the value itself.
  const auto same = convergence({0.1, 0.2, 0.4}, {3.0, 3.0, 3.0}, 1);
  EXPECT_EQ(same.note, "the same on every grid");
  EXPECT_EQ(same.extrapolated, 3.0);
  EXPECT_EQ(same.gci, 0.0);
}

TEST(PostConvergence, BadSpacingsAreRefused) {
  EXPECT_THROW(convergence({0.1}, {1.0}, 1), std::invalid_argument);
  EXPECT_THROW(convergence({0.1, 0.1}, {1.0, 2.0}, 1), std::invalid_argument);
  EXPECT_THROW(convergence({0.1, -0.2}, {1.0, 2.0}, 1), std::invalid_argument);
  EXPECT_THROW(convergence({0.1, 0.2}, {1.0}, 1), std::invalid_argument);
}

namespace fish::post {
namespace {

// Runs refined in one key differ in nothing else that changes the problem: the grid's count
// with its cell size, the step with the grid, the outputs and the threads are let go; a fluid
// property, a body's mass, a key only one run has are named.
TEST(OtherDifferences, NameWhatMakesTheRunsDifferentProblems) {
  const auto first = nlohmann::ordered_json::parse(R"({"name": "eel", "time": {"dt": 0.01, "end": 12},
      "fluid": {"density": 1000}, "bodies": [{"name": "S0", "mass": 1}], "output": {"series_every": 1},
      "backends": {"ib": {"cells": [320, 128], "cell_size": 0.0015, "threads": 2}}})");
  auto refined = first;
  refined["backends"]["ib"]["cells"] = {640, 256};
  refined["backends"]["ib"]["cell_size"] = 0.00075;
  refined["backends"]["ib"]["threads"] = 1;
  refined["time"]["dt"] = 0.005;
  refined["output"]["series_every"] = 2;
  EXPECT_TRUE(other_differences(first, refined, "backends.ib.cell_size").empty());
  // Refined in dt, the grid must stay.
  EXPECT_EQ(other_differences(first, refined, "time.dt"), (std::vector<std::string>{"backends.ib.cells", "backends.ib.cell_size"}));
  auto other = refined;
  other["fluid"]["density"] = 2000;
  other["bodies"][0]["mass"] = 2;
  other["time"]["period"] = 1.2;
  EXPECT_EQ(other_differences(first, other, "backends.ib.cell_size"), (std::vector<std::string>{"time.period", "fluid.density", "bodies"}));
}

}  // namespace
}  // namespace fish::post
