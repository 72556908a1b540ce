#include "fish/post/series.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "fish/case/diagnostic.hpp"
#include "temp_path.hpp"

namespace fish::post {
namespace {

std::filesystem::path write(const std::string& name, const std::string& text) {
  const auto p = fish::test::temp_path(name);
  std::ofstream(p) << text;
  return p;
}

TEST(Series, ReadsNamesUnitsAndNumbers) {
  const Series s = read_series(write("post_series_ok.csv", "t,a,b\n# s,m,-\n0,1,-0\n0.5,2e-3,inf\n1,3,4\n"));
  ASSERT_EQ(s.rows(), 3u);
  EXPECT_EQ(s.unit("a"), "m");
  EXPECT_EQ(s.column("a")[1], 2e-3);
  EXPECT_TRUE(std::isinf(s.column("b")[1]));
}

TEST(Series, ErrorsNameTheLineAndColumn) {
  try {
    read_series(write("post_series_bad.csv", "t,a,b\n# s,m,-\n0,1,2\n1,x,2\n"));
    FAIL();
  } catch (const cases::InputError& e) {
    EXPECT_EQ(e.diagnostics()[0].mark.line, 4);
    EXPECT_EQ(e.diagnostics()[0].mark.column, 3);
    EXPECT_NE(e.diagnostics()[0].message.find("column 'a'"), std::string::npos);
  }
  EXPECT_THROW(read_series(write("post_series_short.csv", "t,a\n# s,m\n0,1\n1\n2,3\n")), cases::InputError);
  // The row a running fishrun is writing (no newline yet) is left out, and said.
  const Series running = read_series(write("post_series_running.csv", "t,a\n# s,m\n0,1\n1,2\n2"));
  EXPECT_EQ(running.rows(), 2u);
  EXPECT_TRUE(running.incomplete_last_row);
  EXPECT_THROW(read_series(write("post_series_time.csv", "t,a\n# s,m\n0,1\n0,1\n")), cases::InputError);
  const Series s = read_series(write("post_series_ok2.csv", "t,speed\n# s,m/s\n0,1\n"));
  try {
    s.column("sped");
    FAIL();
  } catch (const cases::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'speed'"), std::string::npos) << e.what();
  }
}

// Trapezoidal means are exact for piecewise-linear data, with the ends interpolated.
TEST(Series, TimeMeanOfLinearDataIsExact) {
  const std::vector<double> t{0, 1, 2, 4}, y{0, 2, 4, 8};  // y = 2 t
  EXPECT_NEAR(time_mean(t, y, 0.5, 3.5), 4.0, 1e-14);
  EXPECT_NEAR(value_at(t, y, 3), 6.0, 1e-14);
  const auto [lo, hi] = range_over(t, y, 0.5, 3.5);
  EXPECT_DOUBLE_EQ(lo, 1.0);
  EXPECT_DOUBLE_EQ(hi, 7.0);
}

}  // namespace
}  // namespace fish::post
