// The swimmer's length for BL/s and Re when the case gives no post.length (libs/post/src/length.cpp):
// the extent of every body's surface along the reference body's x axis, at the initial pose.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <cmath>

#include "fish/backend/loader.hpp"
#include "fish/case/case.hpp"
#include "fish/case/diagnostic.hpp"
#include "fish/post/summary.hpp"

namespace fish::post {
namespace {

namespace fs = std::filesystem;

cases::LoadOptions with_plugins() {
  cases::LoadOptions o;
  o.backend_schemas = backend::Registry::discover(backend::plugin_search_path({})).config_schemas();
  return o;
}

cases::Case three_link(const std::vector<std::string>& overrides = {}) {
  cases::LoadOptions o = with_plugins();
  for (const auto& s : overrides) o.overrides.push_back(cases::parse_override(s));
  return cases::load_case(fs::path(FISHKIT_SOURCE_DIR) / "examples/three-link/case.yaml", o);
}

// Three ellipses of length a = 1 (width a/10) in a row with gaps of 0.2 a: 3.4 a from tip to tip
// when straight (the outlines' vertices include each ellipse's tips).
TEST(PostLength, TheExtentOfTheBodiesAlongTheReferenceBodysAxis) {
  EXPECT_NEAR(swimmer_length(three_link({"joints.J2.actuated.angle=0"})), 3.4, 1e-12);
  EXPECT_NEAR(swimmer_length(three_link({"joints.J2.actuated.angle=0", "params.a=2"})), 6.8, 1e-12);
  // Turned with its reference body, the swimmer keeps its length (the axis turns with it).
  EXPECT_NEAR(swimmer_length(three_link({"joints.J2.actuated.angle=0", "reference.initial.orientation=[0, 0, 0.7]"})), 3.4, 1e-12);
  // As shipped, J2's angle -cos(t) bends the rear link by 1 rad at t = 0 (J1's cos(t - pi/2) is
  // 0): its ellipse (semi-axes 0.5, 0.05), centred 0.6 behind the hinge at x = -0.6, reaches
  // x = -0.6 - 0.6 cos 1 - sqrt(0.5^2 cos^2 1 + 0.05^2 sin^2 1); the front tip stays at 1.7. The
  // outline is a polygon inscribed in the ellipse: short of the extreme by less than 1e-4 here.
  const double rear = -0.6 - 0.6 * std::cos(1.0) - std::hypot(0.5 * std::cos(1.0), 0.05 * std::sin(1.0));
  EXPECT_NEAR(swimmer_length(three_link()), 1.7 - rear, 1e-4);
  EXPECT_LE(swimmer_length(three_link()), 1.7 - rear);
}

TEST(PostLength, BodiesWithoutShapesAreRefusedWithWhatToDo) {
  const cases::Case c = cases::load_case(
      cases::parse_yaml_document("name: m\ndimension: 2\ntime: {dt: 0.1, end: 1}\n"
                                 "bodies: [{name: B0, mass: 1, inertia: [1, 1, 1, 0, 0, 0]}]\nreference: {body: B0}\n",
                                 "t.yaml"),
      with_plugins());
  try {
    swimmer_length(c);
    FAIL();
  } catch (const cases::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("post.length: the bodies have no shapes to measure the swimmer's length"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fish::post
