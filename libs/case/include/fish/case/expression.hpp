// Expressions (muParser): numbers written as formulas of params, and time functions of t.
#pragma once

#include <memory>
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

  TimeFunction(const TimeFunction& other);
  TimeFunction& operator=(const TimeFunction& other);
  TimeFunction(TimeFunction&&) noexcept;
  TimeFunction& operator=(TimeFunction&&) noexcept;
  ~TimeFunction();

  double value(double t, std::span<const double> context = {}) const;
  double rate(double t, std::span<const double> context = {}) const;          // d/dt
  double acceleration(double t, std::span<const double> context = {}) const;  // d2/dt2

  Law law() const { return law_; }
  const std::string& text() const { return text_; }  // the expression, or a description
  const std::vector<std::string>& context() const { return context_; }
  double step() const { return h_; }

 private:
  struct Compiled;
  Law law_ = Law::constant;
  double a_ = 0, omega_ = 0, phase_ = 0, offset_ = 0;  // constant: offset_; sine: all
  std::string text_;
  std::vector<std::string> context_;
  std::vector<std::pair<std::string, double>> params_;
  double h_ = 1e-3;
  std::unique_ptr<Compiled> compiled_;
};

}  // namespace fish::cases
