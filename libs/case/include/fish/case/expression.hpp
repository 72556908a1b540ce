// Expressions (muParser): numbers written as formulas of params, and time functions of t.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace fish::cases {

// A bad expression; position is the 0-based offset inside the expression text.
class ExpressionError : public std::runtime_error {
 public:
  ExpressionError(const std::string& message, int position)
      : std::runtime_error(message), position_(position) {}
  int position() const { return position_; }

 private:
  int position_;
};

// Named constants (the case's params, in order) plus pi.
class ParamTable {
 public:
  ParamTable();
  void add(const std::string& name, double value);  // throws ExpressionError for a bad name
  const std::vector<std::pair<std::string, double>>& entries() const { return entries_; }
  bool contains(const std::string& name) const;
  static bool reserved(const std::string& name);    // t, theta-like context names are checked by callers

 private:
  std::vector<std::pair<std::string, double>> entries_;
};

// Evaluates a constant expression of params (no t). Throws ExpressionError.
double evaluate(const std::string& expression, const ParamTable& params);

// A formula of named variables (no t unless named), pi and the params, compiled once: a shape's
// profile w(s), a fin-ray law A(theta), and the expression of a TimeFunction. Not thread-safe:
// evaluation writes this instance's variables (copies are independent, each compiled anew).
class Formula {
 public:
  // Compiles text over `variables`; throws ExpressionError (an unknown name, such as t where it is
  // not a variable, or a variable a param hides).
  Formula(const std::string& text, const ParamTable& params, std::vector<std::string> variables);
  Formula(const Formula& other);
  Formula& operator=(const Formula& other);
  Formula(Formula&&) noexcept;
  Formula& operator=(Formula&&) noexcept;
  ~Formula();

  double operator()(std::span<const double> values) const;  // one value per variable, in order
  const std::string& text() const { return text_; }
  const std::vector<std::string>& variables() const { return variables_; }

 private:
  struct Compiled;
  std::string text_;
  std::vector<std::string> variables_;
  std::vector<std::pair<std::string, double>> params_;
  std::unique_ptr<Compiled> compiled_;
};

// A function of time t (and of context variables such as theta), compiled once.
// Derivatives: exact for the built-in laws; for expressions, fourth-order central differences
//   f'  = [8 (f(t+h) - f(t-h)) - (f(t+2h) - f(t-2h))] / (12 h)
//   f'' = [-f(t+2h) + 16 f(t+h) - 30 f(t) + 16 f(t-h) - f(t-2h)] / (12 h^2)
// with h = step_scale * 1e-3 (step_scale is the case's time scale, its period when it has one).
// Truncation error is O(h^4); tests/unit/case_expression_test.cpp measures it.
// Not thread-safe: evaluation writes the variables of this instance (copies are independent).
class TimeFunction {
 public:
  enum class Law { constant, sine, expression };

  TimeFunction();  // constant 0
  static TimeFunction constant(double value);
  // amplitude * sin(omega * t + phase) + offset
  static TimeFunction sine(double amplitude, double omega, double phase, double offset);
  // Compiles text as a function of t and the given context variables; throws ExpressionError.
  static TimeFunction expression(const std::string& text, const ParamTable& params,
                                 std::vector<std::string> context = {}, double step_scale = 1.0);

  double value(double t, std::span<const double> context = {}) const;
  double rate(double t, std::span<const double> context = {}) const;          // d/dt
  double acceleration(double t, std::span<const double> context = {}) const;  // d2/dt2

  Law law() const { return law_; }
  const std::string& text() const { return text_; }  // the expression, or a description
  const std::vector<std::string>& context() const { return context_; }
  double step() const { return h_; }

 private:
  Law law_ = Law::constant;
  double a_ = 0, omega_ = 0, phase_ = 0, offset_ = 0;  // constant: offset_; sine: all
  std::string text_;
  std::vector<std::string> context_;
  double h_ = 1e-3;
  std::optional<Formula> formula_;  // expression: of t and the context, in that order
  mutable std::vector<double> values_;  // the formula's arguments, t first
};

}  // namespace fish::cases
