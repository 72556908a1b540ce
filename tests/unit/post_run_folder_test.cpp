// What fishpost reads from a run folder besides series.csv (libs/post/src/run_folder.cpp): here
// what the run warned of, from meta.json (the collections and power frames are tested with the
// summary and the vorticity images that use them).
#include <filesystem>
#include <fstream>
#include <string>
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

}  // namespace
