// The last row of a run's series.csv by column name, for tests that check where a run ended (an
// empty map when the file has no data row; a missing column then throws std::out_of_range from
// at(), naming nothing, so the test fails there).
#pragma once

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fish::test {

inline std::map<std::string, double> last_series_row(const std::filesystem::path& csv) {
  std::ifstream series(csv);
  std::string header, units, line, last;
  std::getline(series, header), std::getline(series, units);
  while (std::getline(series, line)) last = line;
  std::map<std::string, double> row;
  if (last.empty()) return row;
  std::vector<std::string> names;
  for (std::stringstream h(header); std::getline(h, line, ',');) names.push_back(line);
  std::stringstream v(last);
  for (const std::string& name : names)
    if (std::getline(v, line, ',')) row[name] = std::stod(line);
  return row;
}

}  // namespace fish::test
