// Reading, checking and repairing user meshes (libs/geometry/src/cgal_check.cpp) on the small
// meshes of tests/data/meshes (made by hand: a unit cube and broken variants).
#include "fish/geometry/check.hpp"

#include <gtest/gtest.h>

#include "fish/geometry/mass.hpp"

namespace fish::geometry {
namespace {

const std::string dir = std::string(FISHKIT_SOURCE_DIR) + "/tests/data/meshes/";

TEST(GeometryCheck, ReadsEveryFormat) {
  for (const char* f : {"cube.stl", "cube_binary.stl", "cube.off", "cube.obj", "cube.ply"}) {
    const Mesh m = read_mesh(dir + f);
    EXPECT_EQ(m.vertices.size(), 8u) << f;  // STL's repeated corners merged
    EXPECT_EQ(m.triangles.size(), 12u) << f;
    const MeshReport r = check_mesh(m);
    EXPECT_TRUE(r.ok()) << f;
    EXPECT_NEAR(r.volume, 1.0, 1e-15) << f;
  }
  EXPECT_THROW(read_mesh(dir + "not_a_mesh.stl"), std::runtime_error);
  EXPECT_THROW(read_mesh(dir + "missing.stl"), std::runtime_error);
}

TEST(GeometryCheck, ReportsEachProblem) {
  const MeshReport hole = check_mesh(read_mesh(dir + "cube_hole.stl"));
  EXPECT_EQ(hole.border_edges, 3u);
  EXPECT_EQ(hole.holes, 1u);
  EXPECT_FALSE(hole.closed());
  const MeshReport flipped = check_mesh(read_mesh(dir + "cube_flipped.stl"));
  EXPECT_FALSE(flipped.consistently_oriented);
  const MeshReport inward = check_mesh(read_mesh(dir + "cube_inward.stl"));
  EXPECT_FALSE(inward.outward);
  const MeshReport degenerate = check_mesh(read_mesh(dir + "cube_repairable.stl"));
  EXPECT_EQ(degenerate.degenerate_faces, 1u);
  const MeshReport crossing = check_mesh(read_mesh(dir + "cubes_overlapping.stl"));
  EXPECT_GT(crossing.self_intersections, 0u);
  EXPECT_FALSE(crossing.intersection_sample.empty());
  for (const MeshReport* r : {&hole, &flipped, &inward, &degenerate, &crossing}) EXPECT_FALSE(r->ok());
}

TEST(GeometryCheck, RepairGivesAClosedOutwardMesh) {
  for (const char* f : {"cube_hole.stl", "cube_flipped.stl", "cube_inward.stl", "cube_repairable.stl"}) {
    std::vector<std::string> actions;
    const Mesh m = repair_mesh(read_mesh(dir + f), actions);
    const MeshReport r = check_mesh(m);
    EXPECT_TRUE(r.ok()) << f << ": " << (r.problems.empty() ? "" : r.problems[0]);
    EXPECT_NEAR(solid_properties(m, 1).volume, 1.0, 1e-14) << f;
    EXPECT_FALSE(actions.empty()) << f;
  }
}

// One triangle: its hole filled by a second face back to back with it, a closed mesh with no
// volume, which has no outward side (CGAL's is_outward_oriented asserted on it).
TEST(GeometryCheck, RepairRefusesAClosedMeshWithNoVolume) {
  Mesh m;
  m.vertices = {Point(0, 0, 0), Point(1, 0, 0), Point(0, 1, 0)};
  m.triangles = {{0, 1, 2}};
  std::vector<std::string> actions;
  try {
    repair_mesh(m, actions);
    FAIL() << "repaired";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("encloses no volume"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fish::geometry
