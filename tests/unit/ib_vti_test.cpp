// The ib backend's .vti writer (plugins/ib/vti.*), read back by fishpost's reader: geometry and
// values exact (Float32), several arrays in one appended, compressed section.
#include <filesystem>

#include <gtest/gtest.h>

#include "fish/post/image_data.hpp"
#include "file_size_limit.hpp"
#include "vti.hpp"
#include "temp_path.hpp"

TEST(IbVti, ArraysReadBackExactly) {
  const auto file = fish::test::temp_path("ib_vti_test.vti");
  fish::ib::VtiArray scalar{"p", 1, {}}, vector{"u", 3, {}};
  for (int k = 0; k < 6; ++k) {
    scalar.values.push_back(0.25f * static_cast<float>(k) - 1);
    for (int c = 0; c < 3; ++c) vector.values.push_back(static_cast<float>(10 * k + c));
  }
  std::string error;
  ASSERT_TRUE(fish::ib::write_vti(file.string(), {3, 2, 1}, {0.5, -1, 0}, 0.25, {scalar, vector}, &error)) << error;
  const auto data = fish::post::read_vti(file);
  const auto& p = data.at("p");
  EXPECT_EQ(p.size[0], 3);
  EXPECT_EQ(p.size[1], 2);
  EXPECT_EQ(p.origin[0], 0.5);
  EXPECT_EQ(p.spacing[1], 0.25);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(p.values[static_cast<std::size_t>(k)], scalar.values[static_cast<std::size_t>(k)]);
  EXPECT_EQ(data.at("u").components, 3);
  EXPECT_EQ(data.at("u").values[17], 52.0);
  // A wrong count is refused with the array's name.
  fish::ib::VtiArray bad{"bad", 1, {1, 2}};
  EXPECT_FALSE(fish::ib::write_vti(file.string(), {3, 2, 1}, {0, 0, 0}, 1, {bad}, &error));
  EXPECT_NE(error.find("bad"), std::string::npos);
  std::filesystem::remove(file);
}

// A write the system refuses (a file-size limit standing in for a full disk) is told with its
// reason, and the cut-off frame is removed, not left for ParaView or fishpost to choke on.
TEST(IbVti, AFailedWriteSaysWhyAndLeavesNoPartialFile) {
  const auto file = fish::test::temp_path("ib_vti_full.vti");
  fish::ib::VtiArray noise{"noise", 1, {}};
  unsigned state = 1;
  for (int k = 0; k < 200000; ++k) noise.values.push_back(static_cast<float>((state = state * 1664525u + 1013904223u) >> 8));
  std::string error;
  {
    const fish::test::FileSizeLimit limit(64 * 1024);  // the compressed array is about 600 kB
    ASSERT_TRUE(limit.ok());
    EXPECT_FALSE(fish::ib::write_vti(file.string(), {200000, 1, 1}, {0, 0, 0}, 1, {noise}, &error));
  }
  EXPECT_EQ(error, "cannot write " + file.string() + " (File too large)");
  EXPECT_FALSE(std::filesystem::exists(file));
}
