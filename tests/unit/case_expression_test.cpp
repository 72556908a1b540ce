#include "fish/case/expression.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace fish::cases;

TEST(Expression, EvaluatesWithParamsAndPi) {
  ParamTable p;
  p.add("omega", 21.4);
  p.add("T", 2 * std::numbers::pi / 21.4);
  EXPECT_DOUBLE_EQ(evaluate("T/500", p), 2 * std::numbers::pi / 21.4 / 500);
  EXPECT_DOUBLE_EQ(evaluate("2*pi/omega", p), 2 * std::numbers::pi / 21.4);
  EXPECT_DOUBLE_EQ(evaluate("1e-3", p), 1e-3);
}

TEST(Expression, ErrorsCarryThePosition) {
  ParamTable p;
  p.add("T", 1.0);
  try {
    evaluate("T/N", p);
    FAIL();
  } catch (const ExpressionError& e) {
    EXPECT_EQ(e.position(), 2);
    EXPECT_STREQ(e.what(), "unknown name 'N'");
  }
  EXPECT_THROW(evaluate("T/(2", p), ExpressionError);
  EXPECT_THROW(evaluate("1/0", p), ExpressionError);  // not finite
  for (const char* blank : {"", " "}) {  // muParser has no position for these (-1): the start
    try {
      evaluate(blank, p);
      FAIL() << "'" << blank << "'";
    } catch (const ExpressionError& e) {
      EXPECT_EQ(e.position(), 0) << "'" << blank << "'";
    }
  }
}

TEST(Expression, ParamNamesAreChecked) {
  ParamTable p;
  EXPECT_THROW(p.add("sin", 1), ExpressionError);
  EXPECT_THROW(p.add("t", 1), ExpressionError);
  EXPECT_THROW(p.add("2x", 1), ExpressionError);
  p.add("x", 1);
  EXPECT_THROW(p.add("x", 2), ExpressionError);
}

TEST(TimeFunction, SineLawDerivativesAreExact) {
  const auto f = TimeFunction::sine(0.94, 21.4, 0.3, 0.1);
  const double t = 0.37;
  EXPECT_DOUBLE_EQ(f.value(t), 0.94 * std::sin(21.4 * t + 0.3) + 0.1);
  EXPECT_DOUBLE_EQ(f.rate(t), 0.94 * 21.4 * std::cos(21.4 * t + 0.3));
  EXPECT_DOUBLE_EQ(f.acceleration(t), -0.94 * 21.4 * 21.4 * std::sin(21.4 * t + 0.3));
}

// The numerical derivatives of expressions are fourth-order central differences with h = 1e-3 T.
// Their truncation error is h^4 |f^(5)| / 30 for the rate and h^4 |f^(6)| / 90 for the
// acceleration; for A sin(omega t) with omega T = 2 pi that is (2 pi)^4 1e-12 (A omega / 30,
// A omega^2 / 90) relative to (A omega, A omega^2): 5.2e-11 and 1.7e-11. Roundoff adds about
// eps |f| / h and 16 eps |f| / (3 h^2). The tolerances below are those bounds times 10.
TEST(TimeFunction, ExpressionDerivativesMeetTheirErrorBound) {
  ParamTable p;
  const double A = 0.94, omega = 21.4, psi = 0.7, T = 2 * std::numbers::pi / omega;
  p.add("A", A);
  p.add("omega", omega);
  p.add("psi", psi);
  const auto f = TimeFunction::expression("A*sin(omega*t + psi)", p, {}, T);
  EXPECT_DOUBLE_EQ(f.step(), 1e-3 * T);
  const double h = f.step(), eps = 2.2e-16;
  double worst_rate = 0, worst_acc = 0;
  for (int i = 0; i <= 100; ++i) {
    const double t = i * T / 100;
    worst_rate = std::max(worst_rate, std::fabs(f.rate(t) - A * omega * std::cos(omega * t + psi)));
    worst_acc = std::max(worst_acc, std::fabs(f.acceleration(t) + A * omega * omega * std::sin(omega * t + psi)));
    EXPECT_DOUBLE_EQ(f.value(t), A * std::sin(omega * t + psi));
  }
  const double rate_bound = std::pow(h, 4) * A * std::pow(omega, 5) / 30 + eps * A / h;
  const double acc_bound = std::pow(h, 4) * A * std::pow(omega, 6) / 90 + 16 * eps * A / (3 * h * h);
  EXPECT_LT(worst_rate, 10 * rate_bound) << "rate error " << worst_rate;
  EXPECT_LT(worst_acc, 10 * acc_bound) << "acceleration error " << worst_acc;
  // and it is fourth order: halving the step divides the truncation error by about 16
  const auto g = TimeFunction::expression("A*sin(omega*t + psi)", p, {}, 20 * T);
  const auto g2 = TimeFunction::expression("A*sin(omega*t + psi)", p, {}, 10 * T);
  const double t = 0.1;
  const double e1 = std::fabs(g.rate(t) - A * omega * std::cos(omega * t + psi));
  const double e2 = std::fabs(g2.rate(t) - A * omega * std::cos(omega * t + psi));
  EXPECT_NEAR(e1 / e2, 16.0, 1.0);
}

TEST(TimeFunction, ContextVariables) {
  ParamTable p;
  const auto f = TimeFunction::expression("theta*t", p, {"theta"});
  const double theta[] = {2.0};
  EXPECT_DOUBLE_EQ(f.value(3.0, theta), 6.0);
  EXPECT_NEAR(f.rate(3.0, theta), 2.0, 1e-10);
  EXPECT_THROW(f.value(1.0), std::invalid_argument);  // context missing
  EXPECT_THROW(TimeFunction::expression("phi*t", p, {"theta"}), ExpressionError);
}

TEST(TimeFunction, CopiesAreIndependent) {
  ParamTable p;
  p.add("k", 3.0);
  const auto f = TimeFunction::expression("k*t", p);
  TimeFunction g = f;
  EXPECT_DOUBLE_EQ(g.value(2.0), 6.0);
  EXPECT_DOUBLE_EQ(f.value(1.0), 3.0);
  EXPECT_DOUBLE_EQ(g.value(2.0), 6.0);
  EXPECT_EQ(g.step(), f.step());
  TimeFunction c = TimeFunction::constant(4.0);
  EXPECT_DOUBLE_EQ(c.value(9.0), 4.0);
  EXPECT_DOUBLE_EQ(c.rate(9.0), 0.0);
}

// A formula of named variables only: t is not one unless named (a shape's profile or a fin-ray
// law is not a function of time); copies compile their own parser.
TEST(Formula, OfItsVariablesOnly) {
  ParamTable p;
  p.add("a", 0.5);
  const Formula f("a + theta^2", p, {"theta"});
  const double theta[] = {3.0};
  EXPECT_DOUBLE_EQ(f(theta), 9.5);
  EXPECT_THROW(f(std::span<const double>()), std::invalid_argument);
  try {
    Formula("a*sin(t)", p, {"theta"});
    ADD_FAILURE() << "t accepted";
  } catch (const ExpressionError& e) {
    EXPECT_EQ(std::string(e.what()), "unknown name 't'");
    EXPECT_EQ(e.position(), 6);
  }
  EXPECT_THROW(Formula("a*theta", p, {"a"}), ExpressionError);  // a param hides the variable
  Formula g = f;
  const double other[] = {1.0};
  EXPECT_DOUBLE_EQ(g(other), 1.5);
  EXPECT_DOUBLE_EQ(f(theta), 9.5);
  EXPECT_EQ(g.text(), "a + theta^2");
  EXPECT_EQ(g.variables(), std::vector<std::string>{"theta"});
}
