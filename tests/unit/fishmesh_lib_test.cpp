// fishmesh through its library entry point (the binary is a thin main over it): --force into a
// mesh folder an earlier fishmesh wrote.
#include "fishmesh_lib.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

int fishmesh(std::vector<std::string> args) {
  args.push_back("-q");
  std::ostringstream out, err;
  return fish::apps::fishmesh_main(args, out, err);
}

// The three-link swimmer's folder (bodies B0, B1, B2), then the light cylinder's (one body,
// cylinder) forced into it: the earlier bodies' meshes, a stopped write's temporary and the earlier preview go, a file of the
// user's stays, and the folder holds the new case's files only.
TEST(Fishmesh, ForceReplacesTheEarlierMeshesAndKeepsOtherFiles) {
  const fs::path dir = fs::temp_directory_path() / ("fishmesh_lib_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string source = FISHKIT_SOURCE_DIR;
  ASSERT_EQ(fishmesh({source + "/examples/three-link/case.yaml", "-o", dir.string()}), 0);
  const fs::path mesh = dir / "mesh";
  ASSERT_TRUE(fs::exists(mesh / "B2.stl"));
  std::ofstream(mesh / "B0.stl.tmp") << "solid torn\n";
  std::ofstream(mesh / "notes.md") << "mine\n";
  EXPECT_EQ(fishmesh({source + "/examples/light-cylinder/case.yaml", "-o", dir.string()}), 2);  // not empty
  EXPECT_TRUE(fs::exists(mesh / "B2.stl"));
  ASSERT_EQ(fishmesh({source + "/examples/light-cylinder/case.yaml", "-o", dir.string(), "--force"}), 0);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(mesh)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  std::string listed;
  for (const auto& n : names) listed += n + " ";
  EXPECT_EQ(listed, "cylinder.stl cylinder.vtp mass.csv notes.md preview.png report.txt ");
  fs::remove_all(dir);
}

}  // namespace
