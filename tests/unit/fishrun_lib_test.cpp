// fishrun through its library entry point (the binary is a thin main over it).
#include "fishrun_lib.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "app_result.hpp"
#include "fish/backend.h"

using fish::apps::fishrun_main;

namespace {
using Result = fish::test::AppResult;
Result run(const std::vector<std::string>& args) {
  return fish::test::run_app([](const auto& a, auto& out, auto& err) { return fishrun_main(a, out, err); }, args);
}
const std::string three_link = std::string(FISHKIT_SOURCE_DIR) + "/examples/three-link/case.yaml";
}  // namespace

TEST(Fishrun, HelpGoesToStdoutAndExitsZero) {
  const Result r = run({"--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--check"), std::string::npos);
  EXPECT_NE(r.out.find("series.csv"), std::string::npos);
  EXPECT_EQ(r.err, "");
}

TEST(Fishrun, VersionNamesAbiAndLibraries) {
  const Result r = run({"--version"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("backend plugin ABI " + std::to_string(FISH_BACKEND_ABI_VERSION)), std::string::npos);
  for (const char* lib : {"yaml-cpp", "nlohmann-json", "valijson", "muParser", "CLI11"})
    EXPECT_NE(r.out.find(lib), std::string::npos) << lib;
}

TEST(Fishrun, UsageErrorsExitTwo) {
  EXPECT_EQ(run({"--no-such-option"}).code, 2);
  EXPECT_EQ(run({}).code, 2);
  EXPECT_EQ(run({three_link}).code, 2);  // no -o
}

TEST(Fishrun, CheckPrintsNothingOnSuccess) {
  const Result r = run({"--check", three_link});
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");
}

TEST(Fishrun, CheckReportsInputErrorsWithExitTwo) {
  const Result r = run({"--check", three_link, "-s", "time.dt=-1"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("time.dt: must be > 0 (got -1)"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST(Fishrun, RunWritesTheRunFolder) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("fishrun_lib_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const Result r = run({three_link, "-q", "-o", dir.string(), "--steps", "10"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  for (const char* f : {"case.resolved.yaml", "meta.json", "series.csv"}) EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  std::ifstream series(dir / "series.csv");
  int lines = 0;
  for (std::string line; std::getline(series, line);) ++lines;
  EXPECT_EQ(lines, 2 + 11);  // names, units, t = 0 and 10 steps
  // meta.json names the backend and keeps what it chose (ib's settings entry).
  std::ifstream meta_file(dir / "meta.json");
  const nlohmann::json meta = nlohmann::json::parse(meta_file);
  EXPECT_EQ(meta.at("backend").at("name"), "ib");
  EXPECT_EQ(meta.at("backend").at("settings").at("pressure_solver"), "fft");  // auto, projection plain
  // Resumed, a resumption keeps what this invocation's backend chose and runs with too.
  const Result resumed = run({"-q", "--resume", dir.string(), "--steps", "12"});
  EXPECT_EQ(resumed.code, 0) << resumed.err;
  std::ifstream again_file(dir / "meta.json");
  const nlohmann::json again = nlohmann::json::parse(again_file);
  ASSERT_EQ(again.at("resumed").size(), 1u);
  EXPECT_EQ(again.at("resumed").at(0).at("settings"), meta.at("backend").at("settings"));
  // Again into the same folder: refused without --force (exit 2), accepted with it.
  EXPECT_EQ(run({three_link, "-q", "-o", dir.string(), "--steps", "1"}).code, 2);
  EXPECT_EQ(run({three_link, "-q", "-o", dir.string(), "--steps", "1", "--force"}).code, 0);
  std::filesystem::remove_all(dir);
}

TEST(Fishrun, QuietSilencesWarningsNotErrors) {
  const Result noisy = run({"--list-backends", "--plugin-path", FISHKIT_TEST_PLUGIN_DIR});
  EXPECT_EQ(noisy.code, 0);
  EXPECT_NE(noisy.err.find("refused plugin"), std::string::npos);
  EXPECT_NE(noisy.out.find("vacuum"), std::string::npos);
  const Result quiet = run({"--list-backends", "-q", "--plugin-path", FISHKIT_TEST_PLUGIN_DIR});
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(quiet.out, noisy.out);
  EXPECT_NE(run({"-q", "--check", "/nonexistent.yaml"}).err, "");
}
