// Run-folder files (libs/fsi/src/files.cpp): the folder lock that keeps a second fishrun out of a
// folder one is writing, and what a run into a held folder leaves there (nothing touched).
#include "fish/fsi/files.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "file_bytes.hpp"
#include "fish/case/run_files.hpp"
#include "fish/fsi/run.hpp"
#include "fishrun_lib.hpp"
#include "fsi_fixture.hpp"

namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) { return fish::fsi::test::fresh_dir("fsi_files_test", name); }

std::string message_of_second_lock(const fs::path& dir) {
  try {
    fish::fsi::FolderLock second(dir);
  } catch (const fish::fsi::FolderError& e) {
    return e.what();
  }
  return "";
}

// flock(2) locks belong to an open file description, so a second lock from this very process
// conflicts as one from another process would.
TEST(FsiFiles, AFolderLockIsHeldUntilItsOwnerGoes) {
  const fs::path dir = fresh_dir("lock");
  {
    fish::fsi::FolderLock first(dir);
    const std::string message = message_of_second_lock(dir);
    EXPECT_NE(message.find("is being written by another fishrun (pid " + std::to_string(::getpid()) + ")"), std::string::npos)
        << message;
  }
  EXPECT_EQ(message_of_second_lock(dir), "");  // released with its owner
  EXPECT_TRUE(fs::exists(dir / fish::run_files::lock));
  fs::remove_all(dir);
}

// A second fishrun into a folder being written, even with --force, is refused (exit 2) before it
// removes or writes anything: the first run's files stay as they were. Before 2026-12-24 it
// removed them and both wrote on, the first into files no longer in the folder.
TEST(FsiFiles, ARunIntoAFolderBeingWrittenTouchesNothing) {
  const fs::path dir = fresh_dir("held");
  const fs::path run = dir / "run";
  std::ofstream(dir / "case.yaml") << "name: held\ndimension: 2\ntime: {dt: 0.1, end: 1}\n"
                                      "bodies:\n  - {name: B, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}\n"
                                      "reference: {body: B}\nbackend: vacuum\n";
  auto fishrun = [](const std::vector<std::string>& args, std::string& err) {
    std::ostringstream out, e;
    const int code = fish::apps::fishrun_main(args, out, e);
    err = e.str();
    return code;
  };
  auto series = [&] { return fish::test::file_bytes(run / fish::run_files::series); };
  std::string err;
  ASSERT_EQ(fishrun({(dir / "case.yaml").string(), "-q", "--steps", "4", "-o", run.string()}, err), 0) << err;
  const std::string first = series();
  ASSERT_FALSE(first.empty());
  {
    fish::fsi::FolderLock held(run);  // as the first run would hold it while it runs
    for (const auto& args : {std::vector<std::string>{(dir / "case.yaml").string(), "-q", "--force", "-o", run.string()},
                             std::vector<std::string>{"--resume", run.string(), "-q"}}) {
      EXPECT_EQ(fishrun(args, err), 2) << err;
      EXPECT_NE(err.find("is being written by another fishrun"), std::string::npos) << err;
      EXPECT_EQ(series(), first);
    }
  }
  EXPECT_EQ(fishrun({"--resume", run.string(), "-q", "--steps", "8"}, err), 0) << err;  // free again
  EXPECT_GT(series().size(), first.size());
  fs::remove_all(dir);
}

}  // namespace
