// Convergence of a figure under refinement (of the grid, or of the time step): the order the
// values show, Richardson's extrapolation to h -> 0 and Roache's grid convergence index (Roache,
// Verification and Validation in Computational Science and Engineering, 1998, ch. 5; the
// procedure of Celik et al., J. Fluids Eng. 130 (2008) 078001).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fish::post {

// The order p of f(h) = f_0 + a h^p through three values (h1 < h2 < h3), found by bisection on
// 0.1 .. 8; NaN when the values are not monotone in h (oscillatory convergence, or none) or p
// lies outside that range.
double observed_order(double f1, double f2, double f3, double h1, double h2, double h3);

struct Convergence {
  std::vector<double> h, value;  // finest first
  std::vector<std::size_t> given;  // each one's position in the input
  double order = 0;              // observed (three values or more: the three finest), else assumed
  bool observed = false;
  double extrapolated = 0;       // f(h -> 0); NaN without an order
  // The finest value's relative uncertainty, Fs |f1 - f2| / ((r^p - 1) |f1|), r = h2 / h1, with
  // the safety factor Fs = 1.25 for an observed order and 3 for an assumed one (Roache).
  double gci = 0;
  std::string note;  // why there is no order ("not monotone"), else empty
};

// From two values or more of one figure at the spacings h (any order, all different and > 0);
// with two, the order is assumed_order. Throws std::invalid_argument on fewer than two values or
// spacings that are not distinct and positive.
Convergence convergence(std::vector<double> h, std::vector<double> value, double assumed_order);

struct Summary;

// The swimming figures of fishpost's summary (U, F_T, F_P, P_c, P_out, the Froude efficiency
// and St where every run has them, each body's force along the axis) across runs of one case at
// the spacings h (one per run).
struct FigureConvergence {
  std::string figure;
  Convergence convergence;
};
std::vector<FigureConvergence> summary_convergence(const std::vector<Summary>& runs, const std::vector<double>& h, double assumed_order);

// The key paths (dotted; a list is one value) where the resolved case `other` differs from `first`
// beyond the refined key `by`: what makes two runs different problems rather than one refined.
// Not counted: `by`, output.*, a backend's threads, and with `by` a backend's cell_size that
// backend's cells (the same domain in more cells) and time.dt (often refined with the grid).
std::vector<std::string> other_differences(const nlohmann::ordered_json& first, const nlohmann::ordered_json& other, const std::string& by);

// A Markdown table (one row per figure: its value at each h, finest first, the order, the value
// at h -> 0 and the GCI in per cent) under a line naming what h is and the runs (their names in
// the order the figures were given, one per h); the same as CSV.
std::string convergence_markdown(const std::vector<FigureConvergence>& figures, const std::vector<std::string>& runs, const std::string& by);
std::string convergence_csv(const std::vector<FigureConvergence>& figures);

}  // namespace fish::post
