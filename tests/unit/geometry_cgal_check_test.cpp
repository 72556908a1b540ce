// Reading, checking and repairing user meshes (libs/geometry/src/cgal_check.cpp) on the small
// meshes of tests/data/meshes (made by hand: a unit cube and broken variants).
#include "fish/geometry/check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>

#include "fish/geometry/mass.hpp"
#include "temp_path.hpp"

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

// A face naming a vertex the file lacks (an OBJ face's 0, which CGAL reads as a huge number) is
// refused on reading, naming the face (it was read out of bounds).
TEST(GeometryCheck, AFaceNamingAMissingVertexIsRefused) {
  const std::filesystem::path file = fish::test::temp_path("geometry_missing_vertex.obj");
  for (const char* face : {"f 1 2 0", "f 0 1 2 3"}) {  // (CGAL refuses a number past the count itself)
    std::ofstream(file) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\n" << face << "\nf 2 3 4\n";
    try {
      read_mesh(file);
      ADD_FAILURE() << face;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("face 3 names a vertex the file does not have (4 vertices"), std::string::npos) << e.what();
    }
  }
}

// What CGAL's readers do not refuse themselves: a PLY property before any element (its reader
// crashed), a vertex at infinity or NaN (its exact predicates assert), a count too large to
// allocate (std::bad_alloc). Each is an error naming the file.
TEST(GeometryCheck, AFileCGALWouldMisreadIsRefused) {
  const std::filesystem::path dir = fish::test::temp_folder("geometry_check");
  const auto refused = [](const std::filesystem::path& file, const std::string& says) {
    try {
      read_mesh(file);
      ADD_FAILURE() << file;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  std::ofstream(dir / "geometry_bad_header.ply") << "ply\nformat ascii 1.0\nproperty float x\nelement vertex 3\nend_header\n";
  refused(dir / "geometry_bad_header.ply", "geometry_bad_header.ply:3: a PLY property before any element line");
  // A binary STL (whose floats may be anything) of a tetrahedron with one corner at infinity, then
  // NaN (which CGAL's reader, merging equal corners, would merge with another before we see it).
  for (const float bad : {HUGE_VALF, std::numeric_limits<float>::quiet_NaN()}) {
    const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, bad, 0}, {0, 0, 1}};
    const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    std::ofstream stl(dir / "geometry_nan.stl", std::ios::binary);
    const std::string header(80, ' ');
    const std::uint32_t count = 4;
    const std::uint16_t attribute = 0;
    const float normal[3] = {0, 0, 0};
    stl.write(header.data(), 80).write(reinterpret_cast<const char*>(&count), 4);
    for (const auto& f : faces) {
      stl.write(reinterpret_cast<const char*>(normal), sizeof normal);
      for (int k : f) stl.write(reinterpret_cast<const char*>(p[k]), sizeof p[k]);
      stl.write(reinterpret_cast<const char*>(&attribute), 2);
    }
    stl.close();
    refused(dir / "geometry_nan.stl", "geometry_nan.stl: triangle 1, corner 2 has a coordinate that is infinite or NaN");
  }
  std::ofstream(dir / "geometry_huge.off") << "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n9000000000000000000 0 2 1\n";
  refused(dir / "geometry_huge.off", "geometry_huge.off: cannot read a surface mesh");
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
