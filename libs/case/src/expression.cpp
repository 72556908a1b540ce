#include "fish/case/expression.hpp"

#include <muParser.h>

#include <algorithm>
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

struct TimeFunction::Compiled {
  mu::Parser parser;
  double t = 0;
  std::vector<double> context;  // storage the parser reads; sized once, never reallocated
};

TimeFunction::TimeFunction() = default;
TimeFunction::~TimeFunction() = default;
TimeFunction::TimeFunction(TimeFunction&&) noexcept = default;
TimeFunction& TimeFunction::operator=(TimeFunction&&) noexcept = default;

TimeFunction::TimeFunction(const TimeFunction& other)
    : law_(other.law_), a_(other.a_), omega_(other.omega_), phase_(other.phase_),
      offset_(other.offset_), text_(other.text_), context_(other.context_),
      params_(other.params_), h_(other.h_) {
  if (law_ == Law::expression) {
    ParamTable table;
    for (const auto& [n, v] : params_) table.add(n, v);
    *this = expression(text_, table, context_);
    h_ = other.h_;
  }
}

TimeFunction& TimeFunction::operator=(const TimeFunction& other) {
  if (this != &other) *this = TimeFunction(other);
  return *this;
}

TimeFunction TimeFunction::constant(double value) {
  TimeFunction f;
  f.law_ = Law::constant;
  f.offset_ = value;
  f.text_ = std::to_string(value);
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
  f.params_ = params.entries();
  f.h_ = 1e-3 * step_scale;
  f.compiled_ = std::make_unique<Compiled>();
  auto& c = *f.compiled_;
  c.context.assign(f.context_.size(), 0.0);
  try {
    define_common(c.parser, f.params_);
    c.parser.DefineVar("t", &c.t);
    for (std::size_t i = 0; i < f.context_.size(); ++i) {
      if (params.contains(f.context_[i]))
        throw ExpressionError("parameter '" + f.context_[i] + "' hides the variable of the same name", 0);
      c.parser.DefineVar(f.context_[i], &c.context[i]);
    }
    c.parser.SetExpr(text);
    c.parser.Eval();  // parses now, so syntax errors and unknown names surface at load
  } catch (const mu::Parser::exception_type& e) {
    throw translate(e);
  }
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
  auto& c = *compiled_;
  if (ctx.size() != c.context.size())
    throw std::invalid_argument("time function '" + text_ + "' takes " +
                                std::to_string(c.context.size()) + " context values, got " +
                                std::to_string(ctx.size()));
  c.t = t;
  std::copy(ctx.begin(), ctx.end(), c.context.begin());
  return c.parser.Eval();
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
