// fishopt's journal (libs/opt/src/journal.cpp): whole lines only, a crash's cut-off line dropped,
// a line that is not fishopt's named at its line, and a failed append that leaves no part behind.
#include "fish/opt/journal.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "fish/case/diagnostic.hpp"
#include "file_bytes.hpp"
#include "file_size_limit.hpp"
#include "temp_path.hpp"

namespace fish::opt {
namespace {

namespace fs = std::filesystem;

fs::path fresh(const std::string& name) {
  const fs::path f = fish::test::temp_path(name);
  fs::remove(f);
  return f;
}

TEST(OptJournal, LinesReadBackAsWrittenAndACrashsCutOffLineIsDropped) {
  const fs::path file = fresh("journal_cut.jsonl");
  Journal j(file);
  EXPECT_TRUE(j.read().empty());  // no file yet: no lines
  j.append({{"id", 0}, {"x", 0.1}});
  j.append({{"id", 1}, {"x", 1.0 / 3}});
  std::ofstream(file, std::ios::app) << R"({"id": 2, "x")";  // a crash mid-line
  const auto lines = j.read();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1]["x"].get<double>(), 1.0 / 3);
  EXPECT_EQ(fish::test::file_bytes(file), "{\"id\":0,\"x\":0.1}\n{\"id\":1,\"x\":0.3333333333333333}\n");  // truncated back
  j.append({{"id", 2}});
  EXPECT_EQ(j.read().size(), 3u);
}

TEST(OptJournal, ALineThatIsNotJsonIsNamedAtItsLine) {
  const fs::path file = fresh("journal_bad.jsonl");
  std::ofstream(file) << "{\"id\": 0}\nnot json\n{\"id\": 1}\n";
  try {
    Journal(file).read();
    FAIL();
  } catch (const cases::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(file.string() + ":2: not a line fishopt wrote (not JSON: ", 0), 0u) << e.what();
  }
}

// A full disk (a file-size limit: EFBIG for ENOSPC) part way through a line: the append throws
// with the reason, and the part it wrote is taken back, so that a line appended after it (by
// another start's thread, or once there is room) starts a line of its own. Before 2026-12-24 the
// part stayed, and the next line, glued to it, made the journal unreadable in the middle.
TEST(OptJournal, AnAppendThatFailsPartWayLeavesNoPartOfItsLine) {
  const fs::path file = fresh("journal_full.jsonl");
  Journal j(file);
  j.append({{"id", 0}});
  const std::string before = fish::test::file_bytes(file);
  {
    const fish::test::FileSizeLimit limit(before.size() + 20);
    ASSERT_TRUE(limit.ok());
    try {
      j.append({{"id", 1}, {"message", std::string(100, 'x')}});
      FAIL();
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "cannot append to " + file.string() + ": File too large");
    }
  }
  EXPECT_EQ(fish::test::file_bytes(file), before);
  j.append({{"id", 2}});
  ASSERT_EQ(j.read().size(), 2u);
  EXPECT_EQ(j.read()[1]["id"], 2);
}

}  // namespace
}  // namespace fish::opt
