// fishpost through its library entry point (the binary is a thin main over it): the data on
// stdout, logs on stderr that -q silences, usage errors with exit 2.
#include "fishpost_lib.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "app_result.hpp"
#include "fishrun_lib.hpp"
#include "temp_path.hpp"

namespace {

using Result = fish::test::AppResult;
Result fishpost(const std::vector<std::string>& args) { return fish::test::run_app(fish::apps::fishpost_main, args); }

// The three-link swimmer on vacuum for one period (a tenth of its steps: dt = T/50), shared.
const std::string& run_folder() {
  static const std::string dir = [] {
    const std::filesystem::path d = fish::test::temp_folder("fishpost_lib_run");
    const Result r = fish::test::run_app([](const auto& a, auto& out, auto& err) { return fish::apps::fishrun_main(a, out, err); },
                                         {std::string(FISHKIT_SOURCE_DIR) + "/examples/three-link/case.yaml", "-q", "--force",
                                          "--backend", "vacuum", "-o", d.string(), "-s", "time.end=T", "-s", "time.dt=T/50"});
    EXPECT_EQ(r.code, 0) << r.err;
    return d.string();
  }();
  return dir;
}

TEST(Fishpost, HelpGoesToStdoutAndExitsZero) {
  const Result r = fishpost({"--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("summary"), std::string::npos);
  EXPECT_EQ(r.err, "");
}

TEST(Fishpost, TheSummaryIsDataOnStdoutAndTheLogIsQuietWithQ) {
  const Result r = fishpost({run_folder(), "summary"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("| complete cycles | 1 |"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("fishpost: wrote "), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(run_folder()) / "post" / "summary.json"));
  const Result quiet = fishpost({"-q", run_folder(), "summary"});
  EXPECT_EQ(quiet.code, 0);
  EXPECT_EQ(quiet.out, r.out);
  EXPECT_EQ(quiet.err, "");
}

TEST(Fishpost, UsageAndInputErrorsExitTwo) {
  EXPECT_EQ(fishpost({}).code, 2);
  EXPECT_EQ(fishpost({"--no-such-option"}).code, 2);
  const Result not_a_run = fishpost({FISHKIT_SOURCE_DIR, "summary"});
  EXPECT_EQ(not_a_run.code, 2);
  EXPECT_EQ(not_a_run.out, "");
  const Result unknown = fishpost({run_folder(), "plot", "sped"});
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.err.find("cannot plot 'sped'"), std::string::npos) << unknown.err;
}

}  // namespace
