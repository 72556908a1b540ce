#include "fish/post/convergence.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "fish/post/summary.hpp"

namespace fish::post {

double observed_order(double f1, double f2, double f3, double h1, double h2, double h3) {
  // (f3 - f2) / (f2 - f1) = (h3^p - h2^p) / (h2^p - h1^p), for p.
  const double ratio = (f3 - f2) / (f2 - f1);
  if (!std::isfinite(ratio) || ratio <= 0) return NAN;
  const auto g = [&](double p) { return (std::pow(h3, p) - std::pow(h2, p)) / (std::pow(h2, p) - std::pow(h1, p)) - ratio; };
  double lo = 0.1, hi = 8;
  if (g(lo) * g(hi) > 0) return NAN;
  for (int i = 0; i < 200 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(lo) * g(mid) <= 0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

Convergence convergence(std::vector<double> h, std::vector<double> value, double assumed_order) {
  if (h.size() != value.size()) throw std::invalid_argument("convergence: a spacing per value");
  if (h.size() < 2) throw std::invalid_argument("convergence: two values or more are needed");
  std::vector<std::size_t> order(h.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return h[a] < h[b]; });
  Convergence c;
  c.given = order;
  for (std::size_t i : order) c.h.push_back(h[i]), c.value.push_back(value[i]);
  for (std::size_t i = 0; i < c.h.size(); ++i)
    if (!(c.h[i] > 0) || (i > 0 && !(c.h[i] > c.h[i - 1]))) throw std::invalid_argument("convergence: the spacings must be distinct and > 0");
  const double f1 = c.value[0], f2 = c.value[1], h1 = c.h[0], h2 = c.h[1];
  double safety = 3;
  if (c.h.size() >= 3) {
    const double f3 = c.value[2], h3 = c.h[2];
    c.order = observed_order(f1, f2, f3, h1, h2, h3);
    c.observed = true;
    safety = 1.25;
    if (!std::isfinite(c.order)) {
      const bool same = f1 == f2 && f2 == f3;
      c.note = same ? "the same on every grid" : "not monotone";
      c.extrapolated = same ? f1 : NAN;
      c.gci = same ? 0 : NAN;
      return c;
    }
    // f(h) = f_0 + a h^p through the finest and the coarsest of the three.
    const double a = (f3 - f1) / (std::pow(h3, c.order) - std::pow(h1, c.order));
    c.extrapolated = f1 - a * std::pow(h1, c.order);
  } else {
    c.order = assumed_order;
    c.extrapolated = f1 + (f1 - f2) / (std::pow(h2 / h1, c.order) - 1);
  }
  c.gci = safety * std::abs(f1 - f2) / ((std::pow(h2 / h1, c.order) - 1) * std::abs(f1));
  return c;
}

std::vector<FigureConvergence> summary_convergence(const std::vector<Summary>& runs, const std::vector<double>& h, double assumed_order) {
  if (runs.size() != h.size()) throw std::invalid_argument("summary_convergence: a spacing per run");
  std::vector<FigureConvergence> out;
  const auto add = [&](const std::string& figure, auto&& get) {
    std::vector<double> v;
    for (const Summary& s : runs) {
      const std::optional<double> x = get(s);
      if (!x) return;  // a run without it: left out
      v.push_back(*x);
    }
    out.push_back({figure, convergence(h, v, assumed_order)});
  };
  const int dimension = runs.front().setup.dimension;
  const std::string fu = std::string(" (") + force_unit(dimension) + ")", pu = std::string(" (") + power_unit(dimension) + ")";
  add("U (m/s)", [](const Summary& s) { return std::optional<double>(s.speed); });
  add("F_T" + fu, [](const Summary& s) { return std::optional<double>(s.total_force); });
  add("F_P" + fu, [](const Summary& s) { return std::optional<double>(s.propulsive_force); });
  add("P_c" + pu, [](const Summary& s) { return std::optional<double>(s.consumed_power); });
  add("P_out" + pu, [](const Summary& s) { return std::optional<double>(s.output_power); });
  add("Froude efficiency", [](const Summary& s) { return s.efficiency; });
  add("St", [](const Summary& s) { return s.strouhal; });
  const std::vector<std::string>& bodies = runs.front().setup.bodies;
  for (std::size_t b = 0; b < bodies.size(); ++b)
    add("F " + bodies[b] + fu, [&](const Summary& s) {
      return s.setup.bodies == bodies && b < s.body_force_along.size() ? std::optional<double>(s.body_force_along[b]) : std::nullopt;
    });
  return out;
}

namespace {

std::string g(double v, const char* format = "%.6g") {
  if (!std::isfinite(v)) return "-";
  char s[40];
  std::snprintf(s, sizeof s, format, v);
  return s;
}

std::string order_text(const Convergence& c) {
  if (!c.note.empty()) return "- (" + c.note + ")";
  return g(c.order, "%.3g") + (c.observed ? "" : " (assumed)");
}

}  // namespace

std::string convergence_markdown(const std::vector<FigureConvergence>& figures, const std::vector<std::string>& runs, const std::string& by) {
  std::ostringstream out;
  if (figures.empty()) return out.str();
  const Convergence& first = figures.front().convergence;
  const std::vector<double>& h = first.h;
  out << "Refined in " << by << ":";
  for (std::size_t i = 0; i < h.size(); ++i) out << (i ? ", " : " ") << runs.at(first.given[i]) << " (" << g(h[i]) << ")";
  out << "\n\n| figure |";
  for (double x : h) out << " h = " << g(x) << " |";
  out << " order | h -> 0 | GCI (%) |\n|---|";
  for (std::size_t i = 0; i < h.size(); ++i) out << "---|";
  out << "---|---|---|\n";
  for (const auto& f : figures) {
    const Convergence& c = f.convergence;
    out << "| " << f.figure << " |";
    for (double v : c.value) out << ' ' << g(v) << " |";
    out << ' ' << order_text(c) << " | " << g(c.extrapolated) << " | " << g(100 * c.gci, "%.3g") << " |\n";
  }
  return out.str();
}

std::string convergence_csv(const std::vector<FigureConvergence>& figures) {
  std::ostringstream out;
  if (figures.empty()) return out.str();
  out << "figure";
  for (std::size_t i = 0; i < figures.front().convergence.h.size(); ++i) out << ",h" << i + 1 << ",value" << i + 1;
  out << ",order,order_observed,extrapolated,gci,note\n";
  for (const auto& f : figures) {
    const Convergence& c = f.convergence;
    out << '"' << f.figure << '"';
    for (std::size_t i = 0; i < c.h.size(); ++i) out << ',' << g(c.h[i], "%.10g") << ',' << g(c.value[i], "%.10g");
    out << ',' << g(c.order, "%.10g") << ',' << (c.observed ? 1 : 0) << ',' << g(c.extrapolated, "%.10g") << ',' << g(c.gci, "%.10g") << ','
        << c.note << '\n';
  }
  return out.str();
}

std::vector<std::string> other_differences(const nlohmann::ordered_json& first, const nlohmann::ordered_json& other, const std::string& by) {
  std::vector<std::string> allowed = {by};
  const std::string suffix = ".cell_size";
  if (by.rfind("backends.", 0) == 0 && by.size() > suffix.size() && by.compare(by.size() - suffix.size(), suffix.size(), suffix) == 0)
    allowed.push_back(by.substr(0, by.size() - suffix.size()) + ".cells"), allowed.push_back("time.dt");
  const auto skipped = [&](const std::string& path) {
    if (path.rfind("output.", 0) == 0 || path == "output") return true;
    if (path.rfind("backends.", 0) == 0 && path.size() > 8 && path.compare(path.size() - 8, 8, ".threads") == 0) return true;
    return std::find(allowed.begin(), allowed.end(), path) != allowed.end();
  };
  std::vector<std::string> out;
  const std::function<void(const nlohmann::ordered_json*, const nlohmann::ordered_json*, const std::string&)> walk =
      [&](const nlohmann::ordered_json* a, const nlohmann::ordered_json* b, const std::string& path) {
        if (!path.empty() && skipped(path)) return;
        if (a && b && a->is_object() && b->is_object()) {
          for (const auto& [k, v] : a->items()) walk(&v, b->contains(k) ? &b->at(k) : nullptr, path.empty() ? k : path + "." + k);
          for (const auto& [k, v] : b->items())
            if (!a->contains(k)) walk(nullptr, &v, path.empty() ? k : path + "." + k);
          return;
        }
        if (!a || !b || *a != *b) out.push_back(path);
      };
  walk(&first, &other, "");
  return out;
}

}  // namespace fish::post
