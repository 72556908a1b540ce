#include "fish/case/expression.hpp"

#include <muParser.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <regex>
#include <set>

namespace fish::cases {

namespace {

const std::set<std::string>& builtin_names() {
  static const std::set<std::string> names = {
      "sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "asinh", "acosh",
      "atanh", "log2", "log10", "log", "ln", "exp", "sqrt", "sign", "rint", "abs", "min", "max",
      "sum", "avg", "pi", "t", "_pi", "_e"};
  return names;
}

// muParser messages name the token; keep them but make the common ones plain.
ExpressionError translate(const mu::Parser::exception_type& e) {
  const int pos = std::max(0, static_cast<int>(e.GetPos()));  // -1 where muParser has no position (an empty expression)
  std::string msg;
  switch (e.GetCode()) {
    case mu::ecUNASSIGNABLE_TOKEN:
      msg = "unknown name '" + e.GetToken() + "'";
      break;
    case mu::ecUNEXPECTED_EOF:
      msg = "unexpected end of expression";
      break;
    case mu::ecMISSING_PARENS:
      msg = "missing closing parenthesis";
      break;
    default:
      // muParser appends a 0-based position; ours is reported separately.
      msg = std::regex_replace(e.GetMsg(), std::regex(" (found )?at position [0-9]+\\.?"), "");
      break;
  }
  return ExpressionError(msg, pos);
}

}  // namespace

ParamTable::ParamTable() = default;

bool ParamTable::reserved(const std::string& name) { return builtin_names().count(name) != 0; }

bool ParamTable::contains(const std::string& name) const {
  for (const auto& [n, v] : entries_)
    if (n == name) return true;
  return false;
}

void ParamTable::add(const std::string& name, double value) {
  static const std::regex identifier("[A-Za-z][A-Za-z0-9_]*");
  if (!std::regex_match(name, identifier))
    throw ExpressionError("'" + name + "' is not a valid parameter name (a letter, then letters, digits or _)", 0);
  if (reserved(name))
    throw ExpressionError("'" + name + "' is a reserved name (a function, pi or t)", 0);
  if (contains(name)) throw ExpressionError("parameter '" + name + "' is defined twice", 0);
  entries_.emplace_back(name, value);
}

namespace {
void define_common(mu::Parser& p, const std::vector<std::pair<std::string, double>>& params) {
  p.DefineConst("pi", std::numbers::pi);
  for (const auto& [name, value] : params) p.DefineConst(name, value);
}
}  // namespace

double evaluate(const std::string& expression, const ParamTable& params) {
  try {
    mu::Parser p;
    define_common(p, params.entries());
    p.SetExpr(expression);
    const double v = p.Eval();
    if (!std::isfinite(v)) throw ExpressionError("the expression evaluates to " + std::to_string(v), 0);
    return v;
  } catch (const mu::Parser::exception_type& e) {
    throw translate(e);
  }
}

// ---------------------------------------------------------------------------------------------

struct Formula::Compiled {
  mu::Parser parser;
  std::vector<double> values;  // storage the parser reads; sized once, never reallocated
};

Formula::Formula(const std::string& text, const ParamTable& params, std::vector<std::string> variables)
    : text_(text), variables_(std::move(variables)), params_(params.entries()), compiled_(std::make_unique<Compiled>()) {
  auto& c = *compiled_;
  c.values.assign(variables_.size(), 0.0);
  try {
    define_common(c.parser, params_);
    for (std::size_t i = 0; i < variables_.size(); ++i) {
      if (params.contains(variables_[i]))
        throw ExpressionError("parameter '" + variables_[i] + "' hides the variable of the same name", 0);
      c.parser.DefineVar(variables_[i], &c.values[i]);
    }
    c.parser.SetExpr(text);
    c.parser.Eval();  // parses now, so syntax errors and unknown names surface at load
  } catch (const mu::Parser::exception_type& e) {
    throw translate(e);
  }
}

Formula::~Formula() = default;
Formula::Formula(Formula&&) noexcept = default;
Formula& Formula::operator=(Formula&&) noexcept = default;

// A copy compiles its own parser (the parser holds pointers to this instance's variables).
Formula::Formula(const Formula& other) : Formula(other.text_, [&] {
  ParamTable table;
  for (const auto& [n, v] : other.params_) table.add(n, v);
  return table;
}(), other.variables_) {}

Formula& Formula::operator=(const Formula& other) {
  if (this != &other) *this = Formula(other);
  return *this;
}

double Formula::operator()(std::span<const double> values) const {
  auto& c = *compiled_;
  if (values.size() != c.values.size())
    throw std::invalid_argument("formula '" + text_ + "' takes " + std::to_string(c.values.size()) + " values, got " +
                                std::to_string(values.size()));
  std::copy(values.begin(), values.end(), c.values.begin());
  return c.parser.Eval();
}

// ---------------------------------------------------------------------------------------------

TimeFunction::TimeFunction() = default;

TimeFunction TimeFunction::constant(double value) {
  TimeFunction f;
  f.law_ = Law::constant;
  f.offset_ = value;
  char text[32];
  f.text_.assign(text, std::to_chars(text, text + sizeof text, value).ptr);  // 0.3, not 0.300000
  return f;
}

TimeFunction TimeFunction::sine(double amplitude, double omega, double phase, double offset) {
  TimeFunction f;
  f.law_ = Law::sine;
  f.a_ = amplitude;
  f.omega_ = omega;
  f.phase_ = phase;
  f.offset_ = offset;
  f.text_ = "sine law";
  return f;
}

TimeFunction TimeFunction::expression(const std::string& text, const ParamTable& params,
                                      std::vector<std::string> context, double step_scale) {
  TimeFunction f;
  f.law_ = Law::expression;
  f.text_ = text;
  f.context_ = std::move(context);
  f.h_ = 1e-3 * step_scale;
  std::vector<std::string> variables{"t"};
  variables.insert(variables.end(), f.context_.begin(), f.context_.end());
  f.formula_.emplace(text, params, std::move(variables));
  f.values_.assign(1 + f.context_.size(), 0.0);
  return f;
}

double TimeFunction::value(double t, std::span<const double> ctx) const {
  switch (law_) {
    case Law::constant:
      return offset_;
    case Law::sine:
      return a_ * std::sin(omega_ * t + phase_) + offset_;
    case Law::expression:
      break;
  }
  if (ctx.size() != context_.size())
    throw std::invalid_argument("time function '" + text_ + "' takes " + std::to_string(context_.size()) +
                                " context values, got " + std::to_string(ctx.size()));
  values_[0] = t;
  std::copy(ctx.begin(), ctx.end(), values_.begin() + 1);
  return (*formula_)(values_);
}

double TimeFunction::rate(double t, std::span<const double> ctx) const {
  switch (law_) {
    case Law::constant:
      return 0.0;
    case Law::sine:
      return a_ * omega_ * std::cos(omega_ * t + phase_);
    case Law::expression:
      break;
  }
  const double h = h_;
  return (8.0 * (value(t + h, ctx) - value(t - h, ctx)) - (value(t + 2 * h, ctx) - value(t - 2 * h, ctx))) /
         (12.0 * h);
}

double TimeFunction::acceleration(double t, std::span<const double> ctx) const {
  switch (law_) {
    case Law::constant:
      return 0.0;
    case Law::sine:
      return -a_ * omega_ * omega_ * std::sin(omega_ * t + phase_);
    case Law::expression:
      break;
  }
  const double h = h_;
  return (-value(t + 2 * h, ctx) + 16.0 * value(t + h, ctx) - 30.0 * value(t, ctx) +
          16.0 * value(t - h, ctx) - value(t - 2 * h, ctx)) /
         (12.0 * h * h);
}

}  // namespace fish::cases
