// The plots (libs/post/src/plot.cpp): the PNG with its data and gnuplot script beside it, titles
// with quotes, a panel with nothing to draw, and a name that is neither a panel nor a column.
#include "fish/post/plot.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "fish/case/diagnostic.hpp"
#include "file_bytes.hpp"
#include "post_fixture.hpp"
#include "temp_path.hpp"

namespace fish::post {
namespace {

namespace fs = std::filesystem;

TEST(PostPlot, ThePngWithItsDataAndScriptAndNothingElseLeft) {
  const fs::path dir = fish::test::temp_folder("post_plot"), file = dir / "sub" / "p.png";
  Panel speed{"t (s)", "U (m/s)", {{"run 'a'", {0, 1, 2}, {0.5, 0.25, 0.125}}, {"empty", {}, {}}}};
  Panel none{"evaluation", "objective", {{"failed", {}, {}}}};
  draw_panels({speed, none}, "it's \"quoted\"", file);  // a quote in gnuplot's single quotes is doubled
  const std::string png = fish::test::file_bytes(file);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_EQ(fish::test::file_bytes(dir / "sub" / "p.dat"), "0 0.5\n1 0.25\n2 0.125\n\n\n");  // one block: empty curves left out
  const std::string script = fish::test::file_bytes(dir / "sub" / "p.gp");
  EXPECT_NE(script.find("title 'it''s \"quoted\"'"), std::string::npos) << script;
  EXPECT_NE(script.find("title 'run ''a'''"), std::string::npos) << script;
  EXPECT_NE(script.find("'no values to draw'"), std::string::npos) << script;
  EXPECT_EQ(script.rfind("# fishkit plot: edit and redraw with 'gnuplot p.gp'\n", 0), 0u);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir / "sub")) {
    ++files;
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  }
  EXPECT_EQ(files, 3u);  // no .log, no temporaries
}

TEST(PostPlot, ANameThatIsNeitherAPanelNorAColumnIsRefusedWithTheNearest) {
  const Series s = test::make_series(1, 0.1, {"fin"}, {}, {});
  EXPECT_NO_THROW(check_plottable({"speed", "forces", "thrust", "power", "fin.Fx"}, {s}));
  try {
    check_plottable({"speed", "fin.Fz2"}, {s});
    FAIL();
  } catch (const cases::InputError& e) {
    EXPECT_EQ(e.diagnostics().front().message,
              "cannot plot 'fin.Fz2': expected speed, forces, thrust, power or a column of synthetic/series.csv (did you mean 'fin.Fz'?)");
  }
  EXPECT_EQ(default_plot_file("run", {"speed", "fin.Fx"}), fs::path("run/post/plot-speed+fin.Fx.png"));
}

}  // namespace
}  // namespace fish::post
