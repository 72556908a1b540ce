// series.csv columns and number format (libs/fsi/src/series.cpp).
#include "fish/fsi/series.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "fish/mbd/dynamics.hpp"

namespace fish::fsi {
namespace {

mbd::Model model_with_fixed_joint() {
  mbd::ModelSpec spec;
  for (const char* n : {"A", "B", "C"}) {
    mbd::BodySpec b;
    b.name = n, b.mass = 1, b.inertia = mbd::Mat3::Identity();
    b.parent = std::string(n) == "A" ? "" : "A";
    b.joint.name = std::string("to_") + n;
    b.joint.motion = [](double t) { return mbd::Motion{t, 1, 0}; };
    spec.bodies.push_back(b);
  }
  spec.bodies[2].joint.kind = mbd::JointKind::fixed;
  return mbd::build_model(spec);
}

TEST(FsiSeries, ColumnsOfTheIssue) {
  const auto columns = series_columns(model_with_fixed_joint(), 3);
  std::vector<std::string> names;
  for (const auto& c : columns) names.push_back(c.name);
  for (const char* n : {"t", "ref.x", "ref.qw", "ref.vz", "ref.wz", "ref.power.x", "ref.power.rotation", "A.Fx", "C.Mz", "to_B.angle", "to_B.torque",
                        "to_B.power", "sys.px", "sys.Lz", "sys.KE", "coupling.iterations", "coupling.residual"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  // A fixed joint has no angle, rate or torque columns.
  EXPECT_EQ(std::find(names.begin(), names.end(), "to_C.angle"), names.end());
  EXPECT_EQ(columns.size(), 1u + 13 + 4 + 3 * 6 + 5 + 7 + 2);
  EXPECT_EQ(series_columns(model_with_fixed_joint(), 2)[14].unit, "W/m");
  EXPECT_EQ(series_columns(model_with_fixed_joint(), 2)[18].unit, "N/m");
}

TEST(FsiSeries, RowsMatchTheHeaderAndNumbersRoundTrip) {
  const mbd::Model model = model_with_fixed_joint();
  mbd::Data data(model);
  const mbd::State state = mbd::initial_state(model);
  mbd::hybrid_dynamics(model, data, state, 0.25);
  std::ostringstream out;
  SeriesWriter writer(out, model, 3);
  std::vector<fish_wrench> loads(3, fish_wrench{{1.0 / 3, 0, 0}, {0, 0, 1e-300}});
  writer.write(0.25, model, data, state, loads, 1, 0);
  std::istringstream in(out.str());
  std::string header, units, row;
  std::getline(in, header);
  std::getline(in, units);
  std::getline(in, row);
  EXPECT_EQ(units[0], '#');
  auto count = [](const std::string& s) { return std::count(s.begin(), s.end(), ','); };
  EXPECT_EQ(count(header), count(row));
  EXPECT_EQ(count(header), count(units));
  for (double v : {1.0 / 3, 1e-300, -2.5e17, 0.1}) EXPECT_EQ(std::strtod(format_number(v).c_str(), nullptr), v);
  EXPECT_NE(row.find("0.3333333333333333,"), std::string::npos);
}

// With the backend's per-body power (its power entry): B.power and B.deformation_power after each
// body's load, the row as long as the header, the numbers where their names say.
TEST(FsiSeries, TheBackendsBodyPowerFollowsEachBodysLoad) {
  const mbd::Model model = model_with_fixed_joint();
  const auto plain = series_columns(model, 3), with = series_columns(model, 3, true);
  EXPECT_EQ(with.size(), plain.size() + 6);
  std::vector<std::string> names;
  for (const auto& c : with) names.push_back(c.name);
  const auto at = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) - names.begin(); };
  EXPECT_EQ(at("A.power"), at("A.Mz") + 1);
  EXPECT_EQ(at("A.deformation_power"), at("A.Mz") + 2);
  EXPECT_EQ(at("B.Fx"), at("A.Mz") + 3);
  EXPECT_EQ(with[at("C.deformation_power")].unit, "W");
  mbd::Data data(model);
  const mbd::State state = mbd::initial_state(model);
  mbd::hybrid_dynamics(model, data, state, 0.25);
  std::ostringstream out;
  SeriesWriter writer(out, model, 3, true, true);
  const std::vector<fish_wrench> loads(3, fish_wrench{});
  EXPECT_THROW(writer.write(0.25, model, data, state, loads, 1, 0), std::invalid_argument);  // no power given
  writer.write(0.25, model, data, state, loads, 1, 0, {{0.5, 0.25}, {1.5, 0.125}, {2.5, 0.0625}});
  std::istringstream in(out.str());
  std::string header, units, row;
  std::getline(in, header), std::getline(in, units), std::getline(in, row);
  std::vector<std::string> cells;
  std::stringstream r(row);
  for (std::string c; std::getline(r, c, ',');) cells.push_back(c);
  ASSERT_EQ(cells.size(), with.size());
  EXPECT_EQ(cells[at("B.power")], "1.5");
  EXPECT_EQ(cells[at("C.deformation_power")], "0.0625");
}

}  // namespace
}  // namespace fish::fsi
