// Vorticity images, compared pixel by pixel with a tolerance (never byte for byte): the colour of
// a known vorticity, the colour bar's ends, the body outline, the time stamp, and a stored image.
#include "fish/post/vorticity.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "fish/case/diagnostic.hpp"
#include "post_fixture.hpp"
#include "temp_path.hpp"

namespace fish::post {
namespace {

namespace fs = std::filesystem;
using L = FrameLayout;

// A run folder with frames of solid rotation u = (-W y, W x) (omega_z = 2 W) on [-1, 1] x [-0.5, 0.5]
// and a disk mask of radius 0.25 at the centre.
fs::path rotation_run(const std::string& name, double W, bool three_d = false) {
  const fs::path run = fish::test::temp_path(name);
  fs::remove_all(run);
  fs::create_directories(run / "fields");
  const std::array<int, 3> n = three_d ? std::array<int, 3>{41, 21, 5} : std::array<int, 3>{81, 41, 1};
  const Field u = test::sampled(n, {-1, -0.5, 0}, {1, 0.5, 1}, 3, [&](double x, double y, double) {
    return std::vector<double>{-W * y, W * x, 0};
  });
  const Field mask = test::sampled(n, {-1, -0.5, 0}, {1, 0.5, 1}, 1, [](double x, double y, double) {
    return std::vector<double>{x * x + y * y < 0.0625 ? 1.0 : 0.0};
  });
  std::ofstream pvd(run / "fields.pvd");
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (int k = 0; k < 3; ++k) {
    const std::string file = "fields/ib_00000" + std::to_string(k) + ".vti";
    test::write_vti(run / file, {{"velocity", u}, {"mask", mask}}, k % 2 == 1);
    pvd << "<DataSet timestep=\"" << 0.5 * k << "\" file=\"" << file << "\"/>\n";
  }
  pvd << "</Collection>\n</VTKFile>\n";
  return run;
}

cv::Vec3b colour(double s) {
  const auto rgb = diverging_colour(s);
  return {rgb[2], rgb[1], rgb[0]};
}

int difference(const cv::Vec3b& a, const cv::Vec3b& b) {
  return std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
}

TEST(Vorticity, DivergingMapIsWhiteAtZeroAndSymmetric) {
  EXPECT_EQ(diverging_colour(0.5), (std::array<unsigned char, 3>{255, 255, 255}));
  EXPECT_EQ(diverging_colour(0), (std::array<unsigned char, 3>{33, 102, 172}));
  EXPECT_EQ(diverging_colour(1), (std::array<unsigned char, 3>{178, 24, 43}));
  EXPECT_NE(diverging_colour(0.25), diverging_colour(0.75));
}

TEST(Vorticity, ColourOutlineBarAndStamp) {
  const fs::path run = rotation_run("post_vorticity_2d", 2.0);  // omega_z = 4
  VorticityOptions o;
  o.range = {-5, 5};
  o.width = 400;
  const VorticityResult r = render_vorticity(run, 1.0, o);
  ASSERT_EQ(r.images.size(), 3u);
  EXPECT_EQ(r.images[1].filename(), "vorticity_000001.png");
  const cv::Mat image = cv::imread(r.images[0].string());
  ASSERT_FALSE(image.empty());
  // Each sample is drawn as a cell: 81 x 41 samples of 0.025 m cover [-1.0125, 1.0125] x [-0.5125, 0.5125].
  const int width = 400, height = static_cast<int>(std::lround(400 * 41.0 / 81));
  const auto pixel_x = [&](double x) { return L::left + static_cast<int>((x + 1.0125) / 2.025 * width); };
  const auto pixel_y = [&](double y) { return L::top + static_cast<int>((0.5125 - y) / 1.025 * height); };
  EXPECT_EQ(image.cols, L::left + width + L::right);
  const cv::Vec3b expected = colour((4.0 + 5) / 10);
  // Inside the disk and outside it, away from the outline: omega_z = 4 everywhere.
  for (double x : {-0.1, 0.6, -0.8})
    for (double y : {0.0, 0.3}) {
      const int px = pixel_x(x), py = pixel_y(y);
      EXPECT_LE(difference(image.at<cv::Vec3b>(py, px), expected), 2) << x << ", " << y;
    }
  // The outline crosses the centre row near x = +-0.25.
  const int row = pixel_y(0);
  for (double x : {-0.25, 0.25}) {
    const int at = pixel_x(x);
    int darkest = 255 * 3;
    for (int px = at - 5; px <= at + 5; ++px) {
      const cv::Vec3b p = image.at<cv::Vec3b>(row, px);
      darkest = std::min(darkest, p[0] + p[1] + p[2]);
    }
    EXPECT_LT(darkest, 200) << "no outline near x = " << x;
  }
  // The colour bar: the range's top (red) at the top, its bottom (blue) at the bottom, white at 0.
  const int bx = L::left + width + L::bar_gap + L::bar_width / 2, bar = std::max(100, height);
  EXPECT_LE(difference(image.at<cv::Vec3b>(L::top + 1, bx), colour(1)), 3);
  EXPECT_LE(difference(image.at<cv::Vec3b>(L::top + bar - 2, bx), colour(0)), 3);
  EXPECT_LE(difference(image.at<cv::Vec3b>(L::top + bar / 2, bx), colour(0.5)), 3);
  // Text: the time stamp above the field.
  int dark = 0;
  for (int y = 0; y < L::top - 15; ++y)
    for (int x = L::left; x < L::left + 200; ++x) dark += image.at<cv::Vec3b>(y, x)[0] < 128;
  EXPECT_GT(dark, 50);

  // The stored image: at most 0.5 % of the pixels differ by more than 16 levels (fonts, rounding).
  const fs::path golden = fs::path(FISHKIT_SOURCE_DIR) / "tests/data/post/vorticity_rotation.png";
  if (const char* regenerate = std::getenv("FISHKIT_REGENERATE"); regenerate && std::string(regenerate) == "1")
    fs::copy_file(r.images[0], golden, fs::copy_options::overwrite_existing);
  const cv::Mat stored = cv::imread(golden.string());
  ASSERT_EQ(stored.size(), image.size()) << golden;
  int differing = 0;
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) differing += difference(image.at<cv::Vec3b>(y, x), stored.at<cv::Vec3b>(y, x)) > 16;
  EXPECT_LT(differing, 0.005 * image.total());
}

TEST(Vorticity, DefaultRangeIsTheLargestMagnitude) {
  const fs::path run = rotation_run("post_vorticity_range", -1.5);  // omega_z = -3
  VorticityOptions o;
  o.width = 200;
  o.every = 2;
  o.gif = true;
  const VorticityResult r = render_vorticity(run, std::nullopt, o);
  EXPECT_NEAR(r.range[0], -3, 1e-5);
  EXPECT_NEAR(r.range[1], 3, 1e-5);
  ASSERT_EQ(r.images.size(), 2u);  // frames 0 and 2
  EXPECT_EQ(r.images[1].filename(), "vorticity_000002.png");
  const cv::Mat image = cv::imread(r.images[0].string());
  EXPECT_LE(difference(image.at<cv::Vec3b>(L::top + 20, L::left + 20), colour(0)), 2);
  std::ifstream gif(run / "post/vorticity/vorticity.gif", std::ios::binary);
  char magic[6] = {};
  gif.read(magic, 6);
  EXPECT_EQ(std::string(magic, 6), "GIF89a");
  EXPECT_FALSE(r.all_zero);
}

// Frames that are zero everywhere (a run's still start) are drawn on -1 to 1, and the result says
// so (fishpost warns): the range was printed as if measured.
TEST(Vorticity, FramesOfZerosAreSaidToBe) {
  const fs::path run = rotation_run("post_vorticity_zero", 0.0);
  VorticityOptions o;
  o.width = 100;
  const VorticityResult r = render_vorticity(run, std::nullopt, o);
  EXPECT_TRUE(r.all_zero);
  EXPECT_EQ(r.range[0], -1);
  EXPECT_EQ(r.range[1], 1);
}

TEST(Vorticity, ThreeDimensionalSliceAndProjection) {
  const fs::path run = rotation_run("post_vorticity_3d", 1.0, true);
  VorticityOptions o;
  o.width = 200;
  o.range = {-4, 4};
  o.plane = parse_plane("z=0.5");
  EXPECT_EQ(render_vorticity(run, 1.0, o).images.size(), 3u);
  o.quantity = "q";  // Q = W^2 = 1
  o.plane.reset();
  o.project = "z";
  const auto q = render_vorticity(run, 1.0, o);
  EXPECT_EQ(q.images.front().filename(), "q_000000.png");
  const cv::Mat image = cv::imread(q.images.front().string());
  EXPECT_LE(difference(image.at<cv::Vec3b>(L::top + 10, L::left + 10), colour((1.0 + 4) / 8)), 2);
  o.project.reset();
  o.quantity = "vorticity";
  o.plane = parse_plane("z=3");
  EXPECT_THROW(render_vorticity(run, 1.0, o), cases::InputError);
  // A plane and a projection together: refused, not the plane silently dropped.
  o.plane = parse_plane("z=0.5");
  o.project = "z";
  try {
    render_vorticity(run, 1.0, o);
    ADD_FAILURE() << "a plane and a projection were both accepted";
  } catch (const cases::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--plane or --project, not both"), std::string::npos) << e.what();
  }
}

TEST(Vorticity, RunsWithoutImagesSaySo) {
  const fs::path run = fish::test::temp_path("post_vorticity_none");
  fs::remove_all(run);
  fs::create_directories(run);
  try {
    render_vorticity(run, 1.0, {});
    FAIL();
  } catch (const cases::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has no fields"), std::string::npos) << e.what();
  }
  std::ofstream(run / "fields.pvd") << "<?xml version=\"1.0\"?><VTKFile type=\"Collection\"><Collection>"
                                       "<DataSet timestep=\"0\" file=\"fields/hydro_000000.vtp\"/></Collection></VTKFile>";
  try {
    render_vorticity(run, 1.0, {});
    FAIL();
  } catch (const cases::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no .vti"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_range("5,-5"), cases::InputError);
  EXPECT_THROW(parse_plane("w=1"), cases::InputError);
  EXPECT_EQ(parse_plane("y=-0.25").axis, 1);
}

}  // namespace
}  // namespace fish::post
