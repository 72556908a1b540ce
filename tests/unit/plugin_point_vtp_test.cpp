// What the backends write as fields (plugins/common/point_vtp.hpp): the point .vtp and the per-body
// power file, and a failed write told with its reason and no partial file left.
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "appended_vtk.hpp"
#include "file_bytes.hpp"
#include "file_size_limit.hpp"
#include "point_vtp.hpp"
#include "temp_path.hpp"

namespace fs = std::filesystem;
using fish::plugin::Triple;

TEST(PluginPointVtp, WritesEveryPointAndArrayExactly) {
  const fs::path file = fish::test::temp_path("point.vtp");
  ASSERT_TRUE(fish::plugin::write_point_vtp(file.string(), {{0.1, 0, -2}, {1.0 / 3, 2.0 / 3, 3}}, {{"force", {{1e-300, 0, 1}, {-0.5, 2, 3}}}}));
  const std::string text = fish::test::file_bytes(file);
  EXPECT_NE(text.find("NumberOfPoints=\"2\" NumberOfVerts=\"2\""), std::string::npos) << text;
  EXPECT_NE(text.find("Name=\"force\""), std::string::npos);
  EXPECT_NE(text.find("format=\"ascii\">\n1e-300 0 1\n-0.5 2 3\n</DataArray>"), std::string::npos) << text;
  EXPECT_NE(text.find("format=\"ascii\">\n0.1 0 -2\n0.3333333333333333 0.6666666666666666 3\n</DataArray>"), std::string::npos) << text;
  // The fewest digits that read back exactly: every number read back from the file is the one written.
  std::istringstream numbers(text.substr(text.find("<Points>")));
  numbers.ignore(1000, '\n'), numbers.ignore(1000, '\n');  // <Points>, <DataArray ...>
  for (const Triple& p : {Triple{0.1, 0, -2}, Triple{1.0 / 3, 2.0 / 3, 3}})
    for (double x : p) {
      double read = 0;
      ASSERT_TRUE(numbers >> read);
      EXPECT_EQ(read, x);
    }
  EXPECT_NE(text.find("\"connectivity\" format=\"ascii\">\n0\n1\n</DataArray>"), std::string::npos) << text;
  EXPECT_NE(text.find("\"offsets\" format=\"ascii\">\n1\n2\n</DataArray>"), std::string::npos) << text;
  // The power file: a body without a figure gets 0.
  const fs::path power = fish::test::temp_path("power.csv");
  ASSERT_TRUE(fish::plugin::write_power_csv(power.string(), {"a", "b"}, {{1.0 / 3, -2e-300}}));
  EXPECT_EQ(fish::test::file_bytes(power), "body,power,deformation_power\na,0.3333333333333333,-2e-300\nb,0,0\n");
}

// Binary (hydro's panel forces: the flexible pufferfish's 55,867 points were 8.1 MB of text a
// frame), the same file but its numbers in blocks of the appended section, each read back bit for
// bit, with offsets that follow each other.
TEST(PluginPointVtp, WritesEveryPointAndArrayExactlyInBinary) {
  const fs::path file = fish::test::temp_path("point_binary.vtp");
  const std::vector<Triple> points{{0.1, 0, -2}, {1.0 / 3, 2.0 / 3, 3}, {-1e300, 5e-324, 7}}, force{{1e-300, 0, 1}, {-0.5, 2, 3}, {4, 5, 6}},
      moment{{9, 8, 7}, {6, 5, 4}, {3, 2, 1}};
  ASSERT_TRUE(fish::plugin::write_point_vtp(file.string(), points, {{"force", force}, {"moment", moment}}, fish::plugin::VtpEncoding::binary));
  const std::string bytes = fish::test::file_bytes(file);
  EXPECT_NE(bytes.find("byte_order=\"LittleEndian\" header_type=\"UInt64\">"), std::string::npos);
  EXPECT_EQ(bytes.find("compressor"), std::string::npos);
  EXPECT_NE(bytes.find("NumberOfPoints=\"3\" NumberOfVerts=\"3\""), std::string::npos);
  EXPECT_NE(bytes.find("<PointData Vectors=\"force\">"), std::string::npos);
  EXPECT_NE(bytes.find("</PolyData>\n<AppendedData encoding=\"raw\">\n_"), std::string::npos);
  const std::string tail = "\n</AppendedData>\n</VTKFile>\n";
  ASSERT_GE(bytes.size(), tail.size());
  EXPECT_EQ(bytes.substr(bytes.size() - tail.size()), tail);
  std::uint64_t end = 0;
  const auto arrays = fish::test::appended_arrays(bytes, &end);
  // The arrays in the file's order, each block right after the one before, the last the section's end.
  const std::vector<std::string> tags{"type=\"Float64\" Name=\"force\" NumberOfComponents=\"3\"", "type=\"Float64\" Name=\"moment\" NumberOfComponents=\"3\"",
                                      "type=\"Float64\" NumberOfComponents=\"3\"", "type=\"Int64\" Name=\"connectivity\"", "type=\"Int64\" Name=\"offsets\""};
  ASSERT_EQ(arrays.size(), tags.size());
  std::uint64_t next = 0;
  for (std::size_t k = 0; k < tags.size(); ++k) {
    EXPECT_EQ(arrays[k].tag.rfind("<DataArray " + tags[k] + " format=\"appended\" offset=\"", 0), 0u) << arrays[k].tag;
    EXPECT_EQ(arrays[k].offset, next) << arrays[k].tag;
    next = arrays[k].offset + sizeof(std::uint64_t) + arrays[k].bytes.size();
  }
  const std::size_t section = bytes.find('_', bytes.find("<AppendedData")) + 1;
  EXPECT_EQ(end, bytes.size() - tail.size() - section);
  EXPECT_EQ(fish::test::values_of<Triple>(arrays[0].bytes), force);
  EXPECT_EQ(fish::test::values_of<Triple>(arrays[1].bytes), moment);
  EXPECT_EQ(fish::test::values_of<Triple>(arrays[2].bytes), points);
  EXPECT_EQ(fish::test::values_of<std::int64_t>(arrays[3].bytes), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(fish::test::values_of<std::int64_t>(arrays[4].bytes), (std::vector<std::int64_t>{1, 2, 3}));
}

// A full disk (here a file-size limit: EFBIG for ENOSPC, the same failed write) is told with the
// system's reason, and the truncated file is removed: 2026-12-24, a hydro run on a full 3 MB disk
// left a 3.1 MB panel-force frame cut off mid-number and said only "cannot write ...".
TEST(PluginPointVtp, AFailedWriteSaysWhyAndLeavesNoPartialFile) {
  const fs::path file = fish::test::temp_path("full.vtp"), power = fish::test::temp_path("full.csv");
  std::vector<Triple> points(20000, Triple{0.123456789, 1.5, -2.25});
  {
    const fish::test::FileSizeLimit limit(64 * 1024);  // the file is about 1.4 MB
    ASSERT_TRUE(limit.ok());
    EXPECT_FALSE(fish::plugin::write_point_vtp(file.string(), points, {{"force", points}}));
    EXPECT_EQ(fish::plugin::cannot_write(file.string()), "cannot write " + file.string() + " (File too large)");
    EXPECT_FALSE(fs::exists(file));
    // Binary: about 1.3 MB.
    EXPECT_FALSE(fish::plugin::write_point_vtp(file.string(), points, {{"force", points}}, fish::plugin::VtpEncoding::binary));
    EXPECT_EQ(fish::plugin::cannot_write(file.string()), "cannot write " + file.string() + " (File too large)");
    std::vector<std::string> bodies(5000, "a_body_with_a_long_name");
    EXPECT_FALSE(fish::plugin::write_power_csv(power.string(), bodies, {}));
    EXPECT_EQ(errno, EFBIG);
  }
  EXPECT_FALSE(fs::exists(file));
  EXPECT_FALSE(fs::exists(power));
  // A folder that is not there: the reason too, from the open.
  const std::string missing = (fish::test::temp_path("no_such_folder") / "f.csv").string();
  EXPECT_FALSE(fish::plugin::write_power_csv(missing, {"b"}, {}));
  EXPECT_EQ(fish::plugin::cannot_write(missing), "cannot write " + missing + " (No such file or directory)");
}
