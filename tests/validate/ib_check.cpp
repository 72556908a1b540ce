// Validation checker (make validate): reads a finished run folder and checks quantities of its
// series (and last field frame) against reference intervals, one line each, and writes them as
// JSON entries for scripts/validation-report.
//
//   ib_check RUN CASE SOURCE OUT.json CHECK...
//   CHECK := KIND COLUMN SCALE FROM LOW HIGH QUANTITY
//   (FROM may be a window FROM:TO for mean, max, min and amplitude: FROM <= t <= TO)
//     mean       time mean of SCALE x COLUMN over t >= FROM
//     max, min   largest, smallest of SCALE x COLUMN over t >= FROM
//     amplitude  (max - min) / 2 of SCALE x COLUMN over t >= FROM
//     strouhal   SCALE x the frequency of COLUMN's oscillation over t >= FROM (mean upward
//                crossings of its mean, interpolated; SCALE = D / U gives St)
//     psurface   SCALE x (p(a) - p(b)) in the last field frame, a and b on a body's surface, each
//                pressure extrapolated to its point from outside the immersed body's smoothed
//                band (linear, from 1.5 h and 2.5 h along the outward normal n; bilinear between
//                cell centres), COLUMN = "xa,ya,nxa,nya|xb,yb,nxb,nyb"
//     final      SCALE x COLUMN at the last row
//     momentum   the largest |SCALE h^D sum (1 - chi) u + P_s(t) - P_s(0)| / |P_s(0)| over the field
//                frames at t >= FROM (fields.pvd), u the frame's vector field COLUMN and chi its
//                mask (cell centres), SCALE the fluid's density, P_s the swimmer's momentum at the
//                frame's time (series sys.px, sys.py, sys.pz in 3D): the fluid's momentum outside
//                the bodies and the swimmer's, which in a box nothing outside acts on (periodic)
//                keep what they start with
//   (mean to final: COLUMN "yaw:BODY" is that body's rotation angle about z, from its quaternion)
//     ratio      the time mean of COLUMN over t >= FROM (or the window) over that of another
//                run's column over the same, COLUMN = "COLUMN|OTHER_RUN|OTHER_COLUMN" (SCALE
//                cancels)
//     morison_drag, morison_inertia
//                the least-squares fit F = -(rho D / 2) C_d u|u| - rho (pi D^2 / 4) C_i du/dt over
//                t >= FROM (Morison et al. 1950), COLUMN = "FORCE|VELOCITY|RHO", SCALE = D
//     richardson:KIND
//                Richardson's extrapolation to h -> 0 of KIND (mean, max, min, amplitude, strouhal)
//                from this run and the same case on a coarser grid: f + (f - f_c) / (r^p - 1), f
//                and f_c the two values, r the ratio of their cell sizes, p the order assumed
//                (1 for this first-order immersion); COLUMN = "COLUMN|COARSE_RUN|r|p". Both grid
//                values are written beside the extrapolated one (Roache, Verification and
//                Validation in Computational Science and Engineering, 1998, ch. 5).
//     richardson3:KIND
//                the same from three grids with the order observed, not assumed: f(h) = f_0 +
//                a h^p through the three values (p by bisection on 0.1..8), f_0 reported;
//                COLUMN = "COLUMN|MEDIUM_RUN|COARSE_RUN|h|h_medium|h_coarse", h this run's.
//     subcell:KIND
//                KIND (mean, max, min, amplitude, strouhal, final or psurface) averaged over
//                the body's position within a cell: this run (offset 0) and runs of the same
//                case with the body moved by k / N of a cell along one axis, k = 1..N (RUN_N a
//                whole cell on), COLUMN = "COLUMN|RUN_1|...|RUN_N" (psurface: "A|B|RUN_1|...",
//                each run's points moved with its body); the runs' offsets, from ref.x and ref.y
//                at t = 0, must be k / N of RUN_N's. The value is the mean over k < N of
//                f_k - (f_N - f_0) k / N: a grid's error that is periodic in the body's offset,
//                with period one cell (its harmonics below N), cancels in the mean, and the line
//                through f_0 and f_N, which share their alignment, takes out the quantity's own
//                change with the offset. The detrended values' range is printed and written too
//                (subcell_range): the error one position's reading carries.
// The reference's source is the SOURCE argument (the case file names it in full). '|' separates
// the parts of a COLUMN (CMake would split ';').
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fish/post/convergence.hpp"
#include "fish/post/image_data.hpp"
#include "fish/post/run_folder.hpp"
#include "fish/post/series.hpp"

namespace fs = std::filesystem;

namespace {

double frequency(const std::vector<double>& t, const std::vector<double>& y, double from) {
  std::vector<double> tt, yy;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= from) tt.push_back(t[i]), yy.push_back(y[i]);
  if (tt.size() < 3) return NAN;
  const double mean = fish::post::time_mean(tt, yy, tt.front(), tt.back());
  std::vector<double> up;
  for (std::size_t i = 1; i < tt.size(); ++i)
    if (yy[i - 1] < mean && yy[i] >= mean) up.push_back(tt[i - 1] + (mean - yy[i - 1]) / (yy[i] - yy[i - 1]) * (tt[i] - tt[i - 1]));
  if (up.size() < 2) return NAN;
  return static_cast<double>(up.size() - 1) / (up.back() - up.front());
}

// A body's rotation angle about z (2D), 2 atan2(q_z, q_w) of its quaternion columns, unwrapped.
std::vector<double> yaw(const fish::post::Series& series, const std::string& body) {
  const std::vector<double>&qw = series.column(body + ".qw"), &qz = series.column(body + ".qz");
  std::vector<double> a(qw.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    a[i] = 2 * std::atan2(qz[i], qw[i]);
    if (i > 0) a[i] -= 2 * M_PI * std::round((a[i] - a[i - 1]) / (2 * M_PI));
  }
  return a;
}

double pressure_at(const fish::post::Field& p, double x, double y) {
  const double s = (x - p.origin[0]) / p.spacing[0], r = (y - p.origin[1]) / p.spacing[1];
  const int i = std::clamp(static_cast<int>(std::floor(s)), 0, p.size[0] - 2), j = std::clamp(static_cast<int>(std::floor(r)), 0, p.size[1] - 2);
  const double a = s - i, b = r - j;
  const auto at = [&](int ii, int jj) { return p.values[static_cast<std::size_t>(ii + p.size[0] * jj)]; };
  return (1 - a) * (1 - b) * at(i, j) + a * (1 - b) * at(i + 1, j) + (1 - a) * b * at(i, j + 1) + a * b * at(i + 1, j + 1);
}

// Morison's two coefficients by least squares: F = a u|u| + b du/dt (du/dt by central
// differences of the samples), C_d = -2 a / (rho D), C_i = -b / (rho pi D^2 / 4).
double morison(const fish::post::Series& s, const std::string& spec, double D, double from, bool drag) {
  const auto first = spec.find('|'), second = spec.find('|', first + 1);
  if (first == std::string::npos || second == std::string::npos) throw std::invalid_argument("morison: COLUMN is FORCE|VELOCITY|RHO");
  const std::vector<double>& f = s.column(spec.substr(0, first));
  const std::vector<double>& u = s.column(spec.substr(first + 1, second - first - 1));
  const double rho = std::atof(spec.substr(second + 1).c_str());
  const std::vector<double>& t = s.time();
  double s11 = 0, s12 = 0, s22 = 0, r1 = 0, r2 = 0;
  for (std::size_t i = 1; i + 1 < t.size(); ++i) {
    if (t[i] < from) continue;
    const double x1 = u[i] * std::abs(u[i]), x2 = (u[i + 1] - u[i - 1]) / (t[i + 1] - t[i - 1]);
    s11 += x1 * x1, s12 += x1 * x2, s22 += x2 * x2, r1 += x1 * f[i], r2 += x2 * f[i];
  }
  const double det = s11 * s22 - s12 * s12;
  const double a = (r1 * s22 - r2 * s12) / det, b = (s11 * r2 - s12 * r1) / det;
  return drag ? -2 * a / (rho * D) : -b / (rho * M_PI * D * D / 4);
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t bar; (bar = s.find('|', start)) != std::string::npos; start = bar + 1) parts.push_back(s.substr(start, bar - start));
  parts.push_back(s.substr(start));
  return parts;
}

// mean, max, min, amplitude, strouhal, final of SCALE x COLUMN over FROM <= t (<= TO, window
// the text after FROM's ':' or null).
double statistic(const std::string& kind, const fish::post::Series& series, const std::string& column, double scale, double from,
                 const char* window) {
  const std::vector<double>& t = series.time();
  const double lo = std::max(from, t.front()), to = std::min(window ? std::atof(window + 1) : INFINITY, t.back());
  std::vector<double> y = column.rfind("yaw:", 0) == 0 ? yaw(series, column.substr(4)) : series.column(column);
  for (double& v : y) v *= scale;
  if (kind == "mean") return fish::post::time_mean(t, y, lo, to);
  if (kind == "max") return fish::post::range_over(t, y, lo, to).second;
  if (kind == "min") return fish::post::range_over(t, y, lo, to).first;
  if (kind == "amplitude") {
    const auto r = fish::post::range_over(t, y, lo, to);
    return 0.5 * (r.second - r.first);
  }
  if (kind == "strouhal") return scale * frequency(t, series.column(column), from);
  if (kind == "final") return y.back();
  throw std::invalid_argument("unknown check kind " + kind);
}

fs::path last_frame(const fs::path& run) {
  fs::path best;
  for (const auto& e : fs::directory_iterator(run / "fields"))
    if (e.path().extension() == ".vti" && (best.empty() || e.path().filename() > best.filename())) best = e.path();
  return best;
}

// SCALE x (p(a) - p(b)) in RUN's last field frame, the points A|B in COLUMN ("x,y,nx,ny" each)
// moved by (dx, dy): each surface pressure extrapolated along the outward normal from 1.5 h and
// 2.5 h, outside the smoothed band.
double psurface(const fs::path& run, const std::string& column, double scale, double dx, double dy) {
  double xa, ya, nxa, nya, xb, yb, nxb, nyb;
  if (std::sscanf(column.c_str(), "%lf,%lf,%lf,%lf|%lf,%lf,%lf,%lf", &xa, &ya, &nxa, &nya, &xb, &yb, &nxb, &nyb) != 8)
    throw std::invalid_argument("psurface points: " + column);
  const auto fields = fish::post::read_vti(last_frame(run));
  const auto& p = fields.at("pressure");
  const double h = p.spacing[0];
  const auto surface = [&](double x, double y, double nx, double ny) {
    x += dx, y += dy;
    const double p1 = pressure_at(p, x + 1.5 * h * nx, y + 1.5 * h * ny), p2 = pressure_at(p, x + 2.5 * h * nx, y + 2.5 * h * ny);
    return p1 + 1.5 * (p1 - p2);
  };
  return scale * (surface(xa, ya, nxa, nya) - surface(xb, yb, nxb, nyb));
}

// The largest relative departure of the fluid's and the swimmer's momentum from what they had at
// t = 0 over the frames at t >= from (the momentum kind above); each frame's figures printed.
double momentum(const fs::path& run, const fish::post::Series& series, const std::string& column, double density, double from) {
  const std::vector<double>& t = series.time();
  const char* names[3] = {"sys.px", "sys.py", "sys.pz"};
  const auto swimmer = [&](std::size_t row) {
    std::array<double, 3> p{};
    for (int d = 0; d < 3; ++d) p[static_cast<std::size_t>(d)] = series.column(names[d])[row];
    return p;
  };
  const std::array<double, 3> start = swimmer(0);
  const double size = std::hypot(start[0], start[1], start[2]);
  if (!(size > 0)) throw std::invalid_argument("momentum: the swimmer's momentum at t = 0 is zero");
  double worst = NAN;
  for (const fish::post::Frame& frame : fish::post::read_collection(run / "fields.pvd")) {
    if (frame.time < from || frame.file.extension() != ".vti") continue;
    const auto fields = fish::post::read_vti(frame.file);
    if (!fields.count(column) || !fields.count("mask")) throw std::invalid_argument("momentum: " + frame.file.string() + " lacks " + column + " or mask");
    const fish::post::Field &u = fields.at(column), &chi = fields.at("mask");
    // The series row at the frame's time (both are written at the same steps).
    const auto row = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), frame.time - 1e-9 * std::max(1.0, std::abs(frame.time))) - t.begin());
    if (row == t.size() || std::abs(t[row] - frame.time) > 1e-9 * std::max(1.0, std::abs(frame.time)))
      throw std::invalid_argument("momentum: no series row at the frame's time " + std::to_string(frame.time));
    double volume = density;
    for (int d = 0; d < u.dimension(); ++d) volume *= u.spacing[static_cast<std::size_t>(d)];
    std::array<double, 3> fluid{};
    for (std::size_t k = 0; k < u.samples(); ++k)
      for (int d = 0; d < u.dimension(); ++d)
        fluid[static_cast<std::size_t>(d)] += (1 - chi.values[k]) * u.values[k * static_cast<std::size_t>(u.components) + static_cast<std::size_t>(d)];
    const std::array<double, 3> body = swimmer(row);
    std::array<double, 3> total;
    for (std::size_t d = 0; d < 3; ++d) total[d] = fluid[d] * volume + body[d];
    const double departure = std::hypot(total[0] - start[0], total[1] - start[1], total[2] - start[2]) / size;
    std::printf("  t = %.5g: fluid outside the bodies (%+.4e, %+.4e, %+.4e) + swimmer (%+.4e, %+.4e, %+.4e): %.4f of |P_s(0)| from P_s(0)\n",
                frame.time, fluid[0] * volume, fluid[1] * volume, fluid[2] * volume, body[0], body[1], body[2], departure);
    worst = std::isnan(worst) ? departure : std::max(worst, departure);
  }
  if (std::isnan(worst)) throw std::invalid_argument("momentum: no field frame at t >= " + std::to_string(from));
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5 || (argc - 5) % 7 != 0) {
    std::fprintf(stderr, "usage: ib_check RUN CASE SOURCE OUT.json [KIND COLUMN SCALE FROM LOW HIGH QUANTITY]...\n");
    return 2;
  }
  const fs::path run = argv[1];
  const std::string name = argv[2], source = argv[3];
  try {
    const fish::post::Series series = fish::post::read_series(run / "series.csv");
    nlohmann::json out = nlohmann::json::array();
    int failed = 0;
    for (int a = 5; a < argc; a += 7) {
      const std::string kind = argv[a], column = argv[a + 1], quantity = argv[a + 6];
      const double scale = std::atof(argv[a + 2]), from = std::atof(argv[a + 3]), low = std::atof(argv[a + 4]), high = std::atof(argv[a + 5]);
      const char* window = std::strchr(argv[a + 3], ':');
      double value = NAN, fine = NAN, coarse = NAN, medium = NAN, observed = NAN;
      std::vector<double> spread;
      if (kind == "psurface") {
        value = psurface(run, column, scale, 0, 0);
      } else if (kind == "momentum") {
        value = momentum(run, series, column, scale, from);
      } else if (kind.rfind("subcell:", 0) == 0) {
        const std::string inner = kind.substr(8);
        const auto parts = split(column);
        const std::size_t skip = inner == "psurface" ? 2 : 1;
        if (parts.size() < skip + 2) throw std::invalid_argument("subcell: COLUMN is COLUMN|RUN_1|...|RUN_N, N >= 2");
        const std::string what = skip == 2 ? parts[0] + "|" + parts[1] : parts[0];
        const std::size_t n = parts.size() - skip;
        std::vector<fish::post::Series> runs{series};
        for (std::size_t k = 1; k <= n; ++k) runs.push_back(fish::post::read_series(fs::path(parts[skip + k - 1]) / "series.csv"));
        // Each run's body moved from this run's by (dx, dy) at t = 0: k / N of RUN_N's, or the
        // runs are not the sweep this check means.
        const auto moved = [&](std::size_t k, const char* c) {
          const std::string ref = std::string("ref.") + c;
          return runs[k].column(ref).front() - series.column(ref).front();
        };
        const double whole = std::hypot(moved(n, "x"), moved(n, "y"));
        for (std::size_t k = 1; k <= n; ++k) {
          const double share = static_cast<double>(k) / static_cast<double>(n);
          if (!(whole > 0) || std::hypot(moved(k, "x") - share * moved(n, "x"), moved(k, "y") - share * moved(n, "y")) > 1e-6 * whole)
            throw std::invalid_argument("subcell: run " + std::to_string(k) + " (" + parts[skip + k - 1] +
                                        ") is not moved by k / N of the last run's offset from this one");
        }
        std::vector<double> f;
        for (std::size_t k = 0; k <= n; ++k)
          f.push_back(skip == 2 ? psurface(k == 0 ? run : fs::path(parts[skip + k - 1]), what, scale, moved(k, "x"), moved(k, "y"))
                                : statistic(inner, runs[k], what, scale, from, window));
        double sum = 0, low_k = INFINITY, high_k = -INFINITY;
        for (std::size_t k = 0; k < n; ++k) {
          const double d = f[k] - (f[n] - f[0]) * static_cast<double>(k) / static_cast<double>(n);
          sum += d, low_k = std::min(low_k, d), high_k = std::max(high_k, d);
        }
        value = sum / static_cast<double>(n);
        spread = {low_k, high_k};
        std::printf("%s: %s at %zu offsets of the body within a cell:", name.c_str(), quantity.c_str(), n + 1);
        for (double v : f) std::printf(" %.5g", v);
        std::printf("; less the line through the ends, %.5g to %.5g\n", low_k, high_k);
      } else if (kind == "ratio") {
        const auto first = column.find('|'), second = column.find('|', first + 1);
        if (first == std::string::npos || second == std::string::npos) throw std::invalid_argument("ratio: COLUMN is COLUMN|OTHER_RUN|OTHER_COLUMN");
        const fish::post::Series other = fish::post::read_series(fs::path(column.substr(first + 1, second - first - 1)) / "series.csv");
        value = statistic("mean", series, column.substr(0, first), scale, from, window) /
                statistic("mean", other, column.substr(second + 1), scale, from, window);
      } else if (kind.rfind("morison", 0) == 0) {
        value = morison(series, column, scale, from, kind == "morison_drag");
      } else if (kind.rfind("richardson:", 0) == 0) {
        const auto parts = split(column);
        if (parts.size() != 4) throw std::invalid_argument("richardson: COLUMN is COLUMN|COARSE_RUN|r|p");
        const fish::post::Series coarse_series = fish::post::read_series(fs::path(parts[1]) / "series.csv");
        const std::string inner = kind.substr(11);
        fine = statistic(inner, series, parts[0], scale, from, window);
        coarse = statistic(inner, coarse_series, parts[0], scale, from, window);
        const double r = std::atof(parts[2].c_str()), order = std::atof(parts[3].c_str());
        if (!(r > 1) || !(order > 0)) throw std::invalid_argument("richardson: r > 1 and p > 0, got " + parts[2] + ", " + parts[3]);
        value = fish::post::convergence({1, r}, {fine, coarse}, order).extrapolated;
        std::printf("%s: %s on the two grids: %.5g (fine), %.5g (coarse, %g x the cell size); order %g assumed\n", name.c_str(),
                    quantity.c_str(), fine, coarse, r, order);
      } else if (kind.rfind("richardson3:", 0) == 0) {
        const auto parts = split(column);
        if (parts.size() != 6) throw std::invalid_argument("richardson3: COLUMN is COLUMN|MEDIUM_RUN|COARSE_RUN|h|h_medium|h_coarse");
        const std::string inner = kind.substr(12);
        const double f1 = statistic(inner, series, parts[0], scale, from, window);
        const double f2 = statistic(inner, fish::post::read_series(fs::path(parts[1]) / "series.csv"), parts[0], scale, from, window);
        const double f3 = statistic(inner, fish::post::read_series(fs::path(parts[2]) / "series.csv"), parts[0], scale, from, window);
        const double h1 = std::atof(parts[3].c_str()), h2 = std::atof(parts[4].c_str()), h3 = std::atof(parts[5].c_str());
        if (!(0 < h1 && h1 < h2 && h2 < h3)) throw std::invalid_argument("richardson3: 0 < h < h_medium < h_coarse");
        const fish::post::Convergence c = fish::post::convergence({h1, h2, h3}, {f1, f2, f3}, 1);
        const double order = c.order;
        value = c.extrapolated;
        fine = f1, coarse = f3, medium = f2, observed = order;
        std::printf("%s: %s on the three grids: %.5g, %.5g, %.5g (h %g, %g, %g); observed order %.3g\n", name.c_str(), quantity.c_str(), f1,
                    f2, f3, h1, h2, h3, order);
      } else {
        value = statistic(kind, series, column, scale, from, window);
      }
      const bool pass = std::isfinite(value) && value >= low && value <= high;
      failed += !pass;
      std::printf("%s: %s = %.5g, reference [%.5g, %.5g] (%s): %s\n", name.c_str(), quantity.c_str(), value, low, high, source.c_str(), pass ? "pass" : "FAIL");
      out.push_back({{"case", name}, {"quantity", quantity}, {"value", std::isfinite(value) ? nlohmann::json(value) : nlohmann::json()},
                     {"low", low}, {"high", high}, {"source", source}, {"pass", pass}});
      if (std::isfinite(fine)) out.back()["grids"] = {{"fine", fine}, {"coarse", coarse}};
      if (std::isfinite(medium)) out.back()["grids"]["medium"] = medium;
      if (std::isfinite(observed)) out.back()["observed_order"] = observed;
      if (!spread.empty()) out.back()["subcell_range"] = spread;
    }
    std::ofstream(argv[4]) << out.dump(1) << "\n";
    return failed ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ib_check: %s\n", e.what());
    return 2;
  }
}
