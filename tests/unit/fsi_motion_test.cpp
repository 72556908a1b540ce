// The surfaces a run writes (libs/fsi/src/motion.cpp, surfaces_vtp): every vertex's velocity is the
// time derivative of its position. Frames are written every step at a small dt; the central
// difference (x(t + dt) - x(t - dt)) / 2 dt of the positions must match the velocity written at t
// to its truncation error, dt^2 |x'''| / 6 (bounded here by 1e-6 of the largest speed plus the
// scale of the motion; a wrong frame or a missing omega x r term is an O(|v|) error). Rigid links
// (three-link: a swinging, drifting chain) and deforming fins (pufferfish-flexible) both.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "file_bytes.hpp"
#include "fishrun_lib.hpp"

namespace {

namespace fs = std::filesystem;

// The numbers of the DataArray whose opening tag contains `marker`.
std::vector<double> data_array(const std::string& text, const std::string& marker) {
  const std::size_t tag = text.find(marker);
  EXPECT_NE(tag, std::string::npos) << marker;
  const std::size_t begin = text.find('>', tag + marker.size()) + 1, end = text.find("</DataArray>", begin);
  std::istringstream in(text.substr(begin, end - begin));
  std::vector<double> out;
  for (double x; in >> x;) out.push_back(x);
  return out;
}

struct Frame {
  std::vector<double> x, v;
};

Frame frame(const fs::path& file) {
  const std::string text = fish::test::file_bytes(file);
  return {data_array(text, "<Points>\n<DataArray"), data_array(text, "Name=\"velocity\"")};
}

void check_velocities(const std::string& example, double dt, const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("fsi_motion_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  std::ostringstream out, err;
  const std::string dt_text = "time.dt=" + std::to_string(dt);
  ASSERT_EQ(fish::apps::fishrun_main({std::string(FISHKIT_SOURCE_DIR) + "/examples/" + example + "/case.yaml", "-q", "-o",
                                      dir.string(), "--steps", "3", "--backend", "vacuum", "-s", dt_text, "-s", "output.surfaces_every=1"},
                                     out, err),
            0)
      << err.str();
  const Frame a = frame(dir / "surfaces" / "surfaces_000000.vtp"), b = frame(dir / "surfaces" / "surfaces_000001.vtp"),
              c = frame(dir / "surfaces" / "surfaces_000002.vtp");
  ASSERT_EQ(a.x.size(), b.v.size());
  ASSERT_EQ(a.x.size(), c.x.size());
  ASSERT_GT(a.x.size(), 30u);
  double speed = 0, worst = 0;
  for (double v : b.v) speed = std::max(speed, std::abs(v));
  for (std::size_t i = 0; i < a.x.size(); ++i) worst = std::max(worst, std::abs((c.x[i] - a.x[i]) / (2 * dt) - b.v[i]));
  std::printf("%s: largest speed %.4g m/s, worst |central difference - velocity| %.3e m/s\n", example.c_str(), speed, worst);
  EXPECT_GT(speed, 1e-3);
  EXPECT_LE(worst, 1e-6 * (1 + speed)) << example;
  fs::remove_all(dir);
}

TEST(FsiMotion, RigidSurfaceVelocitiesAreTheDerivativeOfTheirPositions) { check_velocities("three-link", 1e-5, "rigid"); }

TEST(FsiMotion, DeformingSurfaceVelocitiesAreTheDerivativeOfTheirPositions) {
  check_velocities("pufferfish-flexible", 1e-5, "deforming");
}

// The caudal fin's cosine laws (eq. 5.3) written as formulas of theta move the fin as the built-in
// laws do: the same surfaces, point by point, to round-off (the formula's arithmetic is the
// law's), and its velocities are still the derivative of its positions.
TEST(FsiMotion, AFinRayLawWrittenAsAFormulaOfThetaMovesTheFinAsTheBuiltInLaw) {
  const auto run = [](const std::string& name, std::vector<std::string> sets) {
    const fs::path dir = fs::temp_directory_path() / ("fsi_motion_test_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir);
    std::vector<std::string> args = {std::string(FISHKIT_SOURCE_DIR) + "/examples/pufferfish-flexible/case.yaml", "-q", "-o",
                                     dir.string(), "--steps", "3", "--backend", "vacuum", "-s", "time.dt=1e-5",
                                     "-s", "output.surfaces_every=1"};
    for (auto& s : sets) args.insert(args.end(), {"-s", s});
    std::ostringstream out, err;
    EXPECT_EQ(fish::apps::fishrun_main(args, out, err), 0) << err.str();
    std::vector<Frame> frames;
    for (int k = 0; k < 3; ++k) {
      char file[64];
      std::snprintf(file, sizeof file, "surfaces_%06d.vtp", k);
      frames.push_back(frame(dir / "surfaces" / file));
    }
    fs::remove_all(dir);
    return frames;
  };
  const auto law = run("law", {});
  const auto formula = run("formula", {"bodies.caudal.deformation.fin_rays.amplitude=gain_caudal*0.357 + gain_caudal*0.092*cos(theta*6.601)",
                                       "bodies.caudal.deformation.fin_rays.phase=1.111 + shift_caudal - 0.843*cos(theta*4.087)"});
  ASSERT_EQ(law.size(), formula.size());
  double largest = 0, worst = 0, speed = 0, worst_rate = 0;
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(law[k].x.size(), formula[k].x.size());
    for (std::size_t i = 0; i < law[k].x.size(); ++i) {
      largest = std::max(largest, std::abs(law[k].x[i]));
      worst = std::max({worst, std::abs(law[k].x[i] - formula[k].x[i]), std::abs(law[k].v[i] - formula[k].v[i])});
    }
  }
  for (std::size_t i = 0; i < formula[1].v.size(); ++i) {
    speed = std::max(speed, std::abs(formula[1].v[i]));
    worst_rate = std::max(worst_rate, std::abs((formula[2].x[i] - formula[0].x[i]) / 2e-5 - formula[1].v[i]));
  }
  EXPECT_GT(largest, 0.01);
  EXPECT_LE(worst, 1e-14 * (1 + largest));  // the frames' numbers are written to round-trip
  EXPECT_GT(speed, 1e-3);
  EXPECT_LE(worst_rate, 1e-6 * (1 + speed));  // as DeformingSurfaceVelocities... above
}

}  // namespace
