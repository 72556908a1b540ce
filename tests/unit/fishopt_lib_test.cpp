// fishopt through its library entry point (the binary is a thin main over it): the study folder's
// lock, which keeps a second fishopt from interleaving its journal with the first's.
#include "fishopt_lib.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app_result.hpp"
#include "fish/fsi/files.hpp"
#include "fish/fsi/run.hpp"
#include "fish/opt/journal.hpp"

namespace {

namespace fs = std::filesystem;

using Result = fish::test::AppResult;
Result run(std::vector<std::string> args) {
  args.insert(args.end(), {"-q", "--plugin-path", FISHKIT_TEST_PLUGIN_DIR});
  return fish::test::run_app(fish::apps::fishopt_main, args);
}
const std::string study = std::string(FISHKIT_SOURCE_DIR) + "/tests/data/opt/optimum.study.yaml";

// While a study folder is held (as a running fishopt holds it), a resume of it, and a new study
// forced into it, are refused (exit 2) naming the holder's pid, and leave its journal as it was.
TEST(Fishopt, AStudyFolderBeingWrittenIsRefusedToASecondFishopt) {
  const fs::path dir = fs::temp_directory_path() / ("fishopt_lib_test_" + std::to_string(::getpid()) + "_lock");
  fs::remove_all(dir);
  const Result first = run({study, "-o", dir.string(), "-s", "budget.evaluations=12"});
  ASSERT_EQ(first.code, 0) << first.err;
  const auto journal_lines = [&] { return fish::opt::Journal(dir / "journal.jsonl").read().size(); };
  ASSERT_EQ(journal_lines(), 12u);
  {
    const fish::fsi::FolderLock held(dir, fish::fsi::FolderLock::study);
    for (const auto& args : {std::vector<std::string>{"--resume", dir.string(), "-s", "budget.evaluations=20"},
                             std::vector<std::string>{study, "-o", dir.string(), "--force"}}) {
      const Result second = run(args);
      EXPECT_EQ(second.code, 2) << second.err;
      EXPECT_NE(second.err.find("the study folder '" + dir.string() + "' is being written by another fishopt (pid " +
                                std::to_string(::getpid()) + ")"),
                std::string::npos)
          << second.err;
      EXPECT_EQ(journal_lines(), 12u) << args[0];
    }
  }
  const Result resumed = run({"--resume", dir.string()});  // free again
  EXPECT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_TRUE(fs::exists(dir / ".fishopt.lock"));
  fs::remove_all(dir);
}

}  // namespace
