// What fishpost reads from a run folder besides series.csv (libs/post/src/run_folder.cpp): here
// what the run warned of, and how far it ran, from meta.json (the collections and power frames are tested with the
// summary and the vorticity images that use them).
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "fish/case/diagnostic.hpp"
#include "fish/post/run_folder.hpp"

namespace fs = std::filesystem;

namespace {

fs::path folder(const std::string& name) { return fs::temp_directory_path() / ("fishkit_run_folder_" + name + "_" + std::to_string(::getpid())); }

fs::path folder_with_meta(const std::string& name, const std::string& meta) {
  const fs::path dir = folder(name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  if (!meta.empty()) std::ofstream(dir / "meta.json") << meta;
  return dir;
}

TEST(RunFolder, TheRunsWarningsComeFromItsMeta) {
  const fs::path dir = folder_with_meta("warned", R"({"status": "finished", "warnings": ["step 1: backend 'ib': one", "two"]})");
  EXPECT_EQ(fish::post::read_run_warnings(dir), (std::vector<std::string>{"step 1: backend 'ib': one", "two"}));
  // A folder without meta.json, or a run from before fishrun kept its warnings: none.
  const fs::path none = folder_with_meta("none", ""), older = folder_with_meta("older", R"({"status": "finished"})");
  EXPECT_TRUE(fish::post::read_run_warnings(none).empty());
  EXPECT_TRUE(fish::post::read_run_warnings(older).empty());
  // A meta.json that is not what fishrun writes is an error naming the file.
  for (const std::string& bad : {std::string("{\"warnings\": \"one\"}"), std::string("{\"warnings\": [1]}"), std::string("[1, 2]"), std::string("{")}) {
    const fs::path broken = folder_with_meta("broken", bad);
    try {
      fish::post::read_run_warnings(broken);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const fish::cases::InputError& e) {
      EXPECT_NE(std::string(e.what()).find((broken / "meta.json").string()), std::string::npos) << e.what();
    }
  }
  for (const fs::path& d : {dir, none, older, folder("broken")}) fs::remove_all(d);
}

// A run whose series ends before time.end says why, in meta.json's words for it; one that reached
// time.end (to round-off: its last step lands there) says nothing, whatever its status.
TEST(RunFolder, ARunThatStoppedShortSaysWhy) {
  using fish::post::unfinished_run_warning;
  for (const auto& [status, says] : std::vector<std::pair<std::string, std::string>>{
           {"running", "meta.json says the run is still running (or was killed): its series ends at t = 1.5 s of time.end = 4 s"},
           {"interrupted", "the run was interrupted at t = 1.5 s of time.end = 4 s (fishrun --resume goes on)"},
           {"failed", "the run failed at t = 1.5 s of time.end = 4 s (meta.json's failure says why)"},
           {"finished", "the run was stopped by --steps or --until at t = 1.5 s of time.end = 4 s"}}) {
    const fs::path dir = folder_with_meta("short_" + status, "{\"status\": \"" + status + "\"}");
    const auto w = unfinished_run_warning(dir, 1.5, 4);
    ASSERT_TRUE(w) << status;
    EXPECT_EQ(*w, says + ": the figures are of the part it ran");
    EXPECT_FALSE(unfinished_run_warning(dir, 4 * (1 - 1e-12), 4)) << status;
    fs::remove_all(dir);
  }
  const fs::path none = folder_with_meta("short_none", "");  // no meta.json: still said
  EXPECT_TRUE(unfinished_run_warning(none, 1, 2));
  fs::remove_all(none);
}

}  // namespace
