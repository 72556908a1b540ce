// fishmesh through its library entry point (the binary is a thin main over it): --force into a
// mesh folder an earlier fishmesh wrote.
#include "fishmesh_lib.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "file_bytes.hpp"

namespace {

namespace fs = std::filesystem;

int fishmesh(std::vector<std::string> args) {
  args.push_back("-q");
  std::ostringstream out, err;
  return fish::apps::fishmesh_main(args, out, err);
}

// The three-link swimmer's folder (bodies B0, B1, B2), then the light cylinder's (one body,
// cylinder) forced into it: the earlier bodies' meshes (those its mass.csv lists), a stopped
// write's temporary and the earlier preview go; files of the user's stay, a mesh among them.
TEST(Fishmesh, ForceReplacesTheEarlierMeshesAndKeepsOtherFiles) {
  const fs::path dir = fs::temp_directory_path() / ("fishmesh_lib_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string source = FISHKIT_SOURCE_DIR;
  ASSERT_EQ(fishmesh({source + "/examples/three-link/case.yaml", "-o", dir.string()}), 0);
  const fs::path mesh = dir / "mesh";
  ASSERT_TRUE(fs::exists(mesh / "B2.stl"));
  std::ofstream(mesh / "B0.stl.tmp") << "solid torn\n";
  std::ofstream(mesh / "notes.md") << "mine\n";
  fs::copy_file(source + "/tests/data/meshes/cube.stl", mesh / "scan.stl");
  EXPECT_EQ(fishmesh({source + "/examples/light-cylinder/case.yaml", "-o", dir.string()}), 2);  // not empty
  EXPECT_TRUE(fs::exists(mesh / "B2.stl"));
  ASSERT_EQ(fishmesh({source + "/examples/light-cylinder/case.yaml", "-o", dir.string(), "--force"}), 0);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(mesh)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  std::string listed;
  for (const auto& n : names) listed += n + " ";
  EXPECT_EQ(listed, "cylinder.stl cylinder.vtp mass.csv notes.md preview.png report.txt scan.stl ");
  fs::remove_all(dir);
}

// A case whose body reads its shape from the mesh folder, under the name fishmesh would write the
// body's mesh to, is refused (exit 2) before anything is written: the file would be replaced by
// its own scaled copy, and a second fishmesh would scale it again.
TEST(Fishmesh, AMeshThatWouldBeWrittenOverTheShapeFileItIsReadFromIsRefused) {
  const fs::path dir = fs::temp_directory_path() / ("fishmesh_lib_test_" + std::to_string(::getpid()) + "_input");
  fs::remove_all(dir);
  fs::create_directories(dir / "mesh");
  fs::copy_file(std::string(FISHKIT_SOURCE_DIR) + "/tests/data/meshes/cube.stl", dir / "mesh" / "cube.stl");
  std::ofstream(dir / "case.yaml") << "name: c\ndimension: 3\ntime: {dt: 0.1, end: 1}\n"
                                      "bodies: [{name: cube, density: 1000, shape: {file: {path: mesh/cube.stl, scale: 0.01}}}]\n"
                                      "reference: {body: cube}\n";
  const std::string before = fish::test::file_bytes(dir / "mesh" / "cube.stl");
  std::vector<std::string> args = {(dir / "case.yaml").string(), "-o", dir.string(), "--force"};
  std::ostringstream out, err;
  EXPECT_EQ(fish::apps::fishmesh_main(args, out, err), 2);
  EXPECT_NE(err.str().find("fishmesh would write the mesh of body 'cube' over"), std::string::npos) << err.str();
  EXPECT_EQ(fish::test::file_bytes(dir / "mesh" / "cube.stl"), before);
  EXPECT_EQ(fishmesh({(dir / "case.yaml").string(), "-o", (dir / "elsewhere").string()}), 0);
  // An earlier fishmesh's mesh that the case now reads as a body's shape stays, --force or not.
  std::ofstream(dir / "mesh" / "mass.csv") << "body,source,mass\ncube,shape,1\n";
  std::ofstream(dir / "case.yaml") << "name: c\ndimension: 3\ntime: {dt: 0.1, end: 1}\n"
                                      "bodies: [{name: scan, density: 1000, shape: {file: {path: mesh/cube.stl, scale: 0.01}}}]\n"
                                      "reference: {body: scan}\n";
  EXPECT_EQ(fishmesh({(dir / "case.yaml").string(), "-o", dir.string(), "--force"}), 0);
  EXPECT_EQ(fish::test::file_bytes(dir / "mesh" / "cube.stl"), before);
  EXPECT_TRUE(fs::exists(dir / "mesh" / "scan.stl"));
  fs::remove_all(dir);
}

}  // namespace
