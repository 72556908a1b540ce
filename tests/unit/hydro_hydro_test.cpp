// The hydro backend as a whole (plugins/hydro/hydro.cpp): a body at rest in still water feels
// nothing; in a uniform current it feels what it feels towed at minus the current in still water
// (Galilean invariance, to round-off: 1e-12 of the load); each shape gets its model; a checkpoint
// restores the impulses exactly; bad sections are refused by name.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <filesystem>

#include "fish/geometry/shapes.hpp"
#include "hydro_fixture.hpp"
#include "temp_path.hpp"

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
using fish::test::HydroBody;

fish::geometry::Mesh fin_sheet() {
  fish::geometry::Fin fin;
  fin.root[0] = 0, fin.root[1] = 0.03;
  fin.angles[0] = 0.3, fin.angles[1] = 1.2;
  fin.length = [](double) { return 0.04; };
  return fish::geometry::fin_surface(fin, 24);
}

// One body of each model, each in 3D: a blunt ellipsoid, a slender segment, a fin sheet; and a 2D ellipse.
struct Shape {
  const char* what;
  int dimension;
  std::vector<HydroBody> bodies;
};

std::vector<Shape> shapes() {
  return {{"ellipsoid", 3, {{"B", -1, fish::geometry::ellipsoid(0.11, 0.04, 0.03, 48)}}},
          {"slender", 3, {{"B", -1, fish::geometry::slender_segment([](double) { return 0.02; }, [](double) { return 0.03; }, 0, 0.3, 3, 24)}}},
          {"blade", 3, {{"B", -1, fin_sheet(), 1.0}}},
          {"ellipse", 2, {{"B", -1, fish::geometry::ellipse(0.1, 0.02, 64)}}}};
}

// Loads over three steps of a steady motion (velocity v, rate w, fixed orientation), with `current`.
std::vector<fish_wrench> steady(const Shape& s, const Vector3d& v, const Vector3d& w, const Vector3d& current) {
  auto backend = fish::test::hydro(fish::test::hydro_model(s.dimension, s.bodies),
                                   {{"current", {current.x(), current.y(), current.z()}}});
  const Quaterniond q(Eigen::AngleAxisd(0.4, s.dimension == 2 ? Vector3d::UnitZ() : Vector3d(1, 2, 3).normalized()));
  std::vector<fish_wrench> loads, out;
  const double dt = 0.01;
  for (int n = 0; n <= 3; ++n) {
    backend->solve(n * dt, n ? dt : 0, {fish::test::motion(q, v * n * dt, v, w)}, loads);
    backend->accept();
    out.push_back(loads[0]);
  }
  return out;
}

TEST(Hydro, ABodyAtRestInStillWaterFeelsNothing) {
  for (const Shape& s : shapes())
    for (const fish_wrench& l : steady(s, Vector3d::Zero(), Vector3d::Zero(), Vector3d::Zero())) {
      EXPECT_EQ(fish::test::force(l).norm(), 0.0) << s.what;
      EXPECT_EQ(fish::test::moment(l).norm(), 0.0) << s.what;
    }
}

TEST(Hydro, ACurrentIsTheBodyTowedTheOtherWay) {
  for (const Shape& s : shapes()) {
    const Vector3d u = s.dimension == 2 ? Vector3d(0.3, 0.1, 0) : Vector3d(0.3, 0.1, -0.05);
    const Vector3d w = s.dimension == 2 ? Vector3d(0, 0, 0.5) : Vector3d(0.2, -0.3, 0.5);
    const auto in_current = steady(s, Vector3d::Zero(), w, u), towed = steady(s, -u, w, Vector3d::Zero());
    for (std::size_t n = 0; n < towed.size(); ++n) {
      const double scale = fish::test::force(towed[n]).norm() + fish::test::moment(towed[n]).norm();
      EXPECT_GT(scale, 1e-6) << s.what;
      EXPECT_LE((fish::test::force(in_current[n]) - fish::test::force(towed[n])).norm(), 1e-12 * scale) << s.what;
      EXPECT_LE((fish::test::moment(in_current[n]) - fish::test::moment(towed[n])).norm(), 1e-12 * scale) << s.what;
    }
  }
}

// "auto" gives the blunt body the ellipsoid, the elongated one the slender model, the fin the blade:
// the same loads as naming the model, and its settings (meta.json's backend.settings) say so.
TEST(Hydro, EachShapeGetsItsModel) {
  const std::vector<std::pair<Shape, const char*>> cases = {
      {shapes()[0], "ellipsoid"}, {shapes()[1], "slender"}, {shapes()[2], "blade"}, {shapes()[3], "ellipsoid"}};
  for (const auto& [s, model] : cases) {
    const auto d = fish::test::hydro_model(s.dimension, s.bodies);
    auto a = fish::test::hydro(d, nlohmann::json::object());
    auto b = fish::test::hydro(d, {{"bodies", {{"B", {{"model", model}}}}}});
    auto c = fish::test::hydro(d, {{"bodies", {{"B", {{"model", std::string(model) == "blade" ? "none" : "blade"}}}}}});
    const auto m = fish::test::motion(Quaterniond::Identity(), Vector3d::Zero(), Vector3d(0.1, 0.05, s.dimension == 2 ? 0 : 0.02),
                                      Vector3d(0, 0, 0.3));
    std::vector<fish_wrench> la, lb, lc;
    a->solve(0, 0, {m}, la), b->solve(0, 0, {m}, lb), c->solve(0, 0, {m}, lc);
    EXPECT_EQ(fish::test::force(la[0]), fish::test::force(lb[0])) << s.what << " is " << model;
    EXPECT_NE(fish::test::force(la[0]), fish::test::force(lc[0])) << s.what;
    EXPECT_EQ(a->settings(), (nlohmann::json{{"models", {{"B", model}}}, {"threads", omp_get_max_threads()}})) << s.what;
    EXPECT_EQ(c->settings().at("models").at("B"), std::string(model) == "blade" ? "none" : "blade") << s.what;
  }
}

TEST(Hydro, ACheckpointRestoresTheImpulses) {
  std::vector<std::pair<Shape, nlohmann::json>> runs;
  for (const Shape& s : shapes()) runs.push_back({s, nlohmann::json::object()});
  runs.push_back({shapes()[2], {{"bodies", {{"B", {{"rotational_lift", {{"chord", 0.03}}}}}}}}});  // and the normals it keeps
  for (const auto& [s, config] : runs) {
    const auto d = fish::test::hydro_model(s.dimension, s.bodies);
    auto a = fish::test::hydro(d, config);
    const auto m0 = fish::test::motion(Quaterniond::Identity(), Vector3d::Zero(), Vector3d(0.1, 0.05, 0), Vector3d(0, 0, 0.3));
    const auto m1 = fish::test::motion(Quaterniond(Eigen::AngleAxisd(0.01, Vector3d::UnitZ())), Vector3d(0.001, 0, 0),
                                       Vector3d(0.12, 0.02, 0), Vector3d(0, 0, 0.1));
    std::vector<fish_wrench> la, lb;
    a->solve(0, 0, {m0}, la);
    a->accept();
    const auto file = fish::test::temp_path("hydro_checkpoint_" + std::string(s.what));
    a->save(file);
    auto b = fish::test::hydro(d, config);
    b->load(file);
    a->solve(0, 0.01, {m1}, la);
    b->solve(0, 0.01, {m1}, lb);
    EXPECT_EQ(fish::test::force(la[0]), fish::test::force(lb[0])) << s.what;
    EXPECT_EQ(fish::test::moment(la[0]), fish::test::moment(lb[0])) << s.what;
    std::filesystem::remove(file);
  }
}

TEST(Hydro, BadSectionsAreRefusedByName) {
  const auto d3 = fish::test::hydro_model(3, shapes()[0].bodies);
  EXPECT_THROW(
      {
        try {
          fish::test::hydro(d3, {{"bodies", {{"Nobody", {{"model", "blade"}}}}}});
        } catch (const fish::backend::BackendError& e) {
          EXPECT_NE(std::string(e.what()).find("bodies.Nobody: the model has no body of that name"), std::string::npos) << e.what();
          throw;
        }
      },
      fish::backend::BackendError);
  const auto d2 = fish::test::hydro_model(2, shapes()[3].bodies);
  EXPECT_THROW(fish::test::hydro(d2, {{"bodies", {{"B", {{"model", "slender"}}}}}}), fish::backend::BackendError);
}

}  // namespace
