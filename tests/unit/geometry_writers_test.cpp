// The mesh writers (libs/geometry/src/writers.cpp): a file is written to a temporary and renamed
// over the old one when whole, so that a write that fails leaves the earlier file as it was
// (fishmesh --check F --repair -o F repairs a mesh in place).
#include "fish/geometry/writers.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <iterator>

#include "file_bytes.hpp"
#include "fish/case/diagnostic.hpp"

namespace fish::geometry {
namespace {

namespace fs = std::filesystem;

std::string text_of(const fs::path& p) { return fish::test::file_bytes(p); }

Mesh triangle(double size) {
  Mesh m;
  m.vertices = {Point(0, 0, 0), Point(size, 0, 0), Point(0, size, 0)};
  m.triangles = {{0, 1, 2}};
  m.sheet = true;
  return m;
}

TEST(GeometryWriters, AFailedWriteLeavesTheEarlierFile) {
  const fs::path dir = fs::temp_directory_path() / ("geometry_writers_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* name : {"m.stl", "m.vtp"}) {
    const fs::path file = dir / name;
    const auto write = [&](const Mesh& m) {
      if (file.extension() == ".stl") write_stl(m, file, "m");
      else write_vtp(m, file);
    };
    write(triangle(1));
    const std::string first = text_of(file);
    EXPECT_NE(first.find("1 0 0"), std::string::npos) << first;
    EXPECT_FALSE(fs::exists(file.string() + ".tmp"));
    // The temporary cannot be made (a folder stands in its place): the write fails, the file stays.
    fs::create_directory(file.string() + ".tmp");
    EXPECT_THROW(write(triangle(2)), cases::WriteError);
    EXPECT_EQ(text_of(file), first);
    fs::remove(file.string() + ".tmp");
    write(triangle(2));
    EXPECT_NE(text_of(file).find("2 0 0"), std::string::npos);
    EXPECT_FALSE(fs::exists(file.string() + ".tmp"));
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fish::geometry
