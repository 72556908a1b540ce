#include "fish/post/image_data.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "fish/case/diagnostic.hpp"
#include "post_fixture.hpp"
#include "temp_path.hpp"

namespace fish::post {
namespace {

namespace fs = std::filesystem;

// The same field written ascii and compressed-appended reads back equal (Float32 on disk: 1e-6).
TEST(ImageData, ReadsAsciiAndCompressedAppended) {
  const Field u = test::sampled({7, 5, 3}, {-1, -0.5, 0}, {2, 1.5, 0.4}, 3, [](double x, double y, double z) {
    return std::vector<double>{std::sin(x) * y, z - x, 0.25 * y};
  });
  for (bool compressed : {false, true}) {
    const fs::path file = fish::test::temp_path(compressed ? "post_zlib.vti" : "post_ascii.vti");
    test::write_vti(file, {{"velocity", u}}, compressed);
    const ImageData d = read_vti(file);
    ASSERT_EQ(d.count("velocity"), 1u);
    const Field& r = d.at("velocity");
    EXPECT_EQ(r.size, u.size);
    EXPECT_EQ(r.components, 3);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(r.origin[a], u.origin[a], 1e-12);
      EXPECT_NEAR(r.spacing[a], u.spacing[a], 1e-6);
    }
    ASSERT_EQ(r.values.size(), u.values.size());
    for (std::size_t i = 0; i < u.values.size(); ++i) EXPECT_NEAR(r.values[i], u.values[i], 1e-6) << i;
  }
}

TEST(ImageData, RefusesWhatItCannotRead) {
  const fs::path file = fish::test::temp_path("post_not_image.vti");
  std::ofstream(file) << "<?xml version=\"1.0\"?><VTKFile type=\"PolyData\"></VTKFile>";
  EXPECT_THROW(read_vti(file), cases::InputError);
  std::ofstream(file) << "not xml at all <";
  EXPECT_THROW(read_vti(file), cases::InputError);
  EXPECT_THROW(read_vti(fish::test::temp_path("post_absent.vti")), cases::InputError);
}

// A frame whose geometry is not a grid (a spacing of 0, inf or below 0, an origin that is not a
// number, an empty extent) is refused naming the attribute, instead of drawn with a NaN aspect.
TEST(ImageData, RefusesAGeometryThatIsNotAGrid) {
  const Field u = test::sampled({4, 3, 1}, {0, 0, 0}, {1, 1, 1}, 1, [](double x, double y, double) {
    return std::vector<double>{x + y};
  });
  const fs::path good = fish::test::temp_path("post_geometry_good.vti"), bad = fish::test::temp_path("post_geometry.vti");
  test::write_vti(good, {{"pressure", u}}, false);
  std::stringstream text;
  text << std::ifstream(good).rdbuf();
  const std::string original = text.str();
  ASSERT_NO_THROW(read_vti(good));
  const auto replaced = [&](const std::string& attribute, const std::string& value) {
    const auto at = original.find(attribute + "=\"");
    const auto end = original.find('"', at + attribute.size() + 2);
    return original.substr(0, at) + attribute + "=\"" + value + original.substr(end);
  };
  for (const auto& [attribute, value, says] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"Spacing", "0 0 0", "Spacing is not three finite positive numbers"},
           {"Spacing", "inf 1 1", "Spacing is not three finite positive numbers"},
           {"Spacing", "0.5 -0.5 1", "Spacing is not three finite positive numbers"},
           {"Spacing", "0.5 0.5", "Spacing is not three finite positive numbers"},
           {"Origin", "0 nan 0", "Origin is not three finite numbers"},
           {"WholeExtent", "0 3 2 0 0 0", "WholeExtent has an empty range on axis 1"},
           {"WholeExtent", "-2147483648 2147483647 0 2 0 0", "WholeExtent spans more than 2^30 points on axis 0"},
           {"WholeExtent", "0 99999 0 99999 0 99999", "WholeExtent spans more than 1e11 points"}}) {
    std::ofstream(bad) << replaced(attribute, value);
    try {
      read_vti(bad);
      ADD_FAILURE() << attribute << "=" << value;
    } catch (const cases::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  }
}

// An array with more or fewer values than the grid has samples, or a word among its numbers, is
// refused naming the array (it was read up to the grid's count without a word).
TEST(ImageData, RefusesAnArrayOfAnotherSize) {
  const Field u = test::sampled({4, 3, 1}, {0, 0, 0}, {1, 1, 1}, 1, [](double x, double y, double) {
    return std::vector<double>{x + y};
  });
  const fs::path dir = fish::test::temp_folder("post_image_data");
  const auto text_of = [](const fs::path& f) {
    std::stringstream t;
    t << std::ifstream(f, std::ios::binary).rdbuf();
    return t.str();
  };
  const auto refused = [&](const std::string& content, const std::string& says) {
    std::ofstream(dir / "post_array_size.vti", std::ios::binary) << content;
    try {
      read_vti(dir / "post_array_size.vti");
      ADD_FAILURE() << "read: " << says;
    } catch (const cases::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  // ascii: one value more, one fewer, a word after the last.
  test::write_vti(dir / "post_array_ascii.vti", {{"pressure", u}}, false);
  const std::string ascii = text_of(dir / "post_array_ascii.vti");
  const auto end = ascii.find("</DataArray>");
  refused(ascii.substr(0, end) + " 7\n" + ascii.substr(end), "array 'pressure': 13 values, expected 12");
  const auto last = ascii.find_last_not_of(" \n", end - 1);
  const auto before = ascii.find_last_of(" \n", last);
  refused(ascii.substr(0, before) + ascii.substr(last + 1), "array 'pressure': 11 values, expected 12");
  refused(ascii.substr(0, end) + " seven\n" + ascii.substr(end), "array 'pressure': value 13 is not a number");
  // compressed: the data of 12 samples under a grid of 8 (extents 0 3 0 1), and of 6 (0 2 0 1).
  test::write_vti(dir / "post_array_zlib.vti", {{"pressure", u}}, true);
  const std::string zlib = text_of(dir / "post_array_zlib.vti");
  for (const auto& [to, says] : std::vector<std::pair<std::string, std::string>>{
           {"0 3 0 1 0 0", "48 bytes, more than the grid's 8 samples of 1 Float32 take (32)"},
           {"0 5 0 2 0 0", "48 bytes, fewer than the grid's 18 samples of 1 Float32 take (72)"}}) {
    std::string t = zlib;
    for (std::size_t at = 0; (at = t.find("Extent=\"0 3 0 2 0 0\"", at)) != std::string::npos;)
      t.replace(at + 8, 11, to), at += 8;
    refused(t, says);
  }
}

}  // namespace
}  // namespace fish::post
