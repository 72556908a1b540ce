// The vacuum backend (plugins/vacuum/vacuum.cpp): no fluid, every load and the added mass zero,
// whatever the motion; its checkpoint refuses a model of another size and a file not its own.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "fish/geometry/shapes.hpp"
#include "hydro_fixture.hpp"
#include "temp_path.hpp"

namespace {

using Eigen::Vector3d;

const fish::backend::Plugin& vacuum() {
  static const fish::backend::Registry registry = fish::backend::Registry::discover(fish::backend::plugin_search_path({}));
  return registry.get("vacuum");
}

fish::backend::ModelDescription bodies(int n) {
  std::vector<fish::test::HydroBody> b;
  for (int k = 0; k < n; ++k) b.push_back({"B" + std::to_string(k), k - 1, fish::geometry::ellipsoid(0.1, 0.05, 0.04, 16)});
  return fish::test::hydro_model(3, b);
}

TEST(Vacuum, NoLoadAndNoAddedMassWhateverTheMotion) {
  fish::backend::Instance backend(vacuum(), nlohmann::json::object(), bodies(2));
  std::vector<fish_wrench> loads(2);
  loads[0].force[0] = loads[1].moment[2] = 7;  // overwritten
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Vector3d(1, 2, 3).normalized()));
  backend.solve(0.1, 0.01, {fish::test::motion(q, Vector3d(1, 2, 3), Vector3d(4, -5, 6), Vector3d(1, 1, 1)),
                            fish::test::motion(q, Vector3d(0, 0, 0), Vector3d(-1, 0, 0), Vector3d(0, 9, 0))},
                loads);
  for (const fish_wrench& w : loads) {
    EXPECT_EQ(fish::test::force(w).norm(), 0.0);
    EXPECT_EQ(fish::test::moment(w).norm(), 0.0);
  }
  ASSERT_TRUE(backend.has_added_mass());
  double m[36];
  std::fill(m, m + 36, 1.0);
  backend.added_mass(1, m);
  for (double x : m) EXPECT_EQ(x, 0.0);
}

TEST(Vacuum, ACheckpointIsOfItsModelAndItsOwn) {
  const std::filesystem::path file = fish::test::temp_path("vacuum.checkpoint");
  {
    fish::backend::Instance backend(vacuum(), nlohmann::json::object(), bodies(2));
    backend.accept();
    backend.save(file);
  }
  fish::backend::Instance same(vacuum(), nlohmann::json::object(), bodies(2));
  EXPECT_NO_THROW(same.load(file));
  fish::backend::Instance other(vacuum(), nlohmann::json::object(), bodies(3));
  try {
    other.load(file);
    FAIL();
  } catch (const fish::backend::BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint has 2 bodies, the model 3"), std::string::npos) << e.what();
  }
  std::ofstream(file) << "hydro 1\n";
  try {
    same.load(file);
    FAIL();
  } catch (const fish::backend::BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("not a vacuum checkpoint: " + file.string()), std::string::npos) << e.what();
  }
}

}  // namespace
