#include "fish/post/series.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "fish/case/diagnostic.hpp"
#include "fish/case/number.hpp"

namespace fish::post {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

cases::InputError error_at(const std::filesystem::path& file, int line, int column, const std::string& message) {
  return cases::InputError({file.string(), line, column}, "", message);
}

}  // namespace

int Series::index(const std::string& name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

const std::vector<double>& Series::column(const std::string& name) const {
  const int i = index(name);
  if (i < 0) {
    const std::string guess = cases::closest_match(name, names);
    throw error_at(file, 1, 0, "no column '" + name + "'" + (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
  }
  return columns[i];
}

const std::string& Series::unit(const std::string& name) const {
  column(name);
  return units[index(name)];
}

Series read_series(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw error_at(file, 0, 0, "cannot read the series (is this a run folder of fishrun?)");
  Series s;
  s.file = file;
  std::string line;
  if (!std::getline(in, line) || line.empty()) throw error_at(file, 1, 1, "empty file: expected the column names");
  s.names = split(line);
  if (s.names.front() != "t") throw error_at(file, 1, 1, "expected the first column to be 't', found '" + s.names.front() + "'");
  if (!std::getline(in, line) || line.rfind("# ", 0) != 0)
    throw error_at(file, 2, 1, "expected the units line, starting with '# '");
  s.units = split(line.substr(2));
  s.units.resize(s.names.size());
  s.columns.assign(s.names.size(), {});
  int number = 2;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    const std::vector<std::string> fields = split(line);
    // A run in progress (or killed) may end in a row being written: without its newline, it is left out.
    if (in.eof() && fields.size() != s.names.size()) {
      s.incomplete_last_row = true;
      break;
    }
    if (fields.size() != s.names.size())
      throw error_at(file, number, 1, "expected " + std::to_string(s.names.size()) + " values, found " +
                                          std::to_string(fields.size()) + " (a truncated row?)");
    int col = 1;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::string& f = fields[i];
      const std::optional<double> v = cases::parse_double(f);
      if (!v) throw error_at(file, number, col, "column '" + s.names[i] + "': expected a number, found '" + f + "'");
      s.columns[i].push_back(*v);
      col += static_cast<int>(f.size()) + 1;
    }
  }
  if (s.rows() == 0) throw error_at(file, number, 0, "the series has no rows");
  const auto& t = s.columns.front();
  for (std::size_t r = 1; r < t.size(); ++r)
    if (!(t[r] > t[r - 1])) throw error_at(file, static_cast<int>(r) + 3, 1, "time does not increase");
  return s;
}

double value_at(const std::vector<double>& t, const std::vector<double>& y, double time) {
  if (time <= t.front()) return y.front();
  if (time >= t.back()) return y.back();
  const std::size_t j = std::upper_bound(t.begin(), t.end(), time) - t.begin();  // t[j-1] <= time < t[j]
  const double w = (time - t[j - 1]) / (t[j] - t[j - 1]);
  return (1 - w) * y[j - 1] + w * y[j];
}

double time_mean(const std::vector<double>& t, const std::vector<double>& y, double t0, double t1) {
  if (!(t1 > t0)) return value_at(t, y, t0);
  // Integrate the piecewise-linear interpolant from t0 to t1.
  double integral = 0, ta = t0, ya = value_at(t, y, t0);
  for (std::size_t j = std::upper_bound(t.begin(), t.end(), t0) - t.begin(); j < t.size() && t[j] < t1; ++j) {
    integral += 0.5 * (ya + y[j]) * (t[j] - ta);
    ta = t[j], ya = y[j];
  }
  integral += 0.5 * (ya + value_at(t, y, t1)) * (t1 - ta);
  return integral / (t1 - t0);
}

std::pair<double, double> range_over(const std::vector<double>& t, const std::vector<double>& y, double t0, double t1) {
  double lo = std::min(value_at(t, y, t0), value_at(t, y, t1)), hi = std::max(value_at(t, y, t0), value_at(t, y, t1));
  for (std::size_t j = 0; j < t.size(); ++j)
    if (t[j] >= t0 && t[j] <= t1) lo = std::min(lo, y[j]), hi = std::max(hi, y[j]);
  return {lo, hi};
}

}  // namespace fish::post
