// What the backend is told of the model (libs/fsi/src/model.cpp): the bodies with their mass
// properties, surfaces and parents, and a backend's refusal of its section named where it is.
#include "fish/fsi/model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>

#include "fish/backend/loader.hpp"
#include "fish/case/case.hpp"
#include "fish/case/diagnostic.hpp"

namespace fish::fsi {
namespace {

namespace fs = std::filesystem;

backend::Registry& registry() {
  static backend::Registry r = backend::Registry::discover(backend::plugin_search_path({}));
  return r;
}

cases::Case load(const std::string& example, const std::vector<std::string>& overrides = {}) {
  cases::LoadOptions o;
  o.backend_schemas = registry().config_schemas();
  for (const auto& s : overrides) o.overrides.push_back(cases::parse_override(s));
  return cases::load_case(fs::path(FISHKIT_SOURCE_DIR) / "examples" / example / "case.yaml", o);
}

// The three-link swimmer: B0 the root, B1 and B2 its children; each ellipse's mass as the case
// gives it (rho pi a b / 4 per unit depth), its outline closed segment by segment.
TEST(FsiModel, TheBodiesTheirParentsMassesAndClosedOutlines) {
  const cases::Case c = load("three-link");
  const backend::ModelDescription m = model_description(c);
  EXPECT_EQ(m.dimension, 2);
  EXPECT_EQ(m.fluid_density, 1.0);
  EXPECT_DOUBLE_EQ(m.fluid_viscosity, 1.0 / 200);
  ASSERT_EQ(m.bodies.size(), 3u);
  EXPECT_EQ(m.bodies[0].parent, -1);
  EXPECT_EQ(m.bodies[1].parent, 0);
  EXPECT_EQ(m.bodies[2].parent, 0);
  for (const auto& b : m.bodies) {
    EXPECT_FALSE(b.deforming);
    EXPECT_NEAR(b.mass, M_PI * 0.5 * 0.05, 1e-15) << b.name;
    const std::size_t n = b.vertices.size() / 3;
    ASSERT_EQ(b.elements.size(), 2 * n) << b.name;  // n segments of two vertices
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(b.elements[2 * i], static_cast<int>(i));
      EXPECT_EQ(b.elements[2 * i + 1], static_cast<int>((i + 1) % n));
    }
  }
}

// 3D: triangles; the flexible pufferfish's fins are deforming bodies.
TEST(FsiModel, TrianglesIn3DAndDeformingBodies) {
  const backend::ModelDescription m = model_description(load("pufferfish-flexible", {"bodies.dorsal.shape.resolution=8",
                                                                                      "bodies.anal.shape.resolution=8",
                                                                                      "bodies.caudal.shape.resolution=8"}));
  ASSERT_EQ(m.bodies.size(), 4u);
  EXPECT_FALSE(m.bodies[0].deforming);
  for (std::size_t k = 1; k < 4; ++k) {
    EXPECT_TRUE(m.bodies[k].deforming) << m.bodies[k].name;
    EXPECT_EQ(m.bodies[k].parent, 0);
    EXPECT_EQ(m.bodies[k].elements.size() % 3, 0u);
    for (int v : m.bodies[k].elements) EXPECT_LT(static_cast<std::size_t>(v), m.bodies[k].vertices.size() / 3);
  }
}

// A section the schema takes but the backend itself refuses (ib's transforms for the weighted
// projection's variable coefficients) is an input error at the backend's section, not a failure
// of the run.
TEST(FsiModel, ABackendsRefusalOfItsSectionIsAnInputErrorThere) {
  const cases::Case c = load("three-link", {"backends.ib.projection=weighted", "backends.ib.pressure_solver=fft"});
  std::optional<backend::Instance> instance;
  try {
    create_backend(instance, c, registry().get(c.backend), model_description(c));
    FAIL();
  } catch (const cases::InputError& e) {
    EXPECT_EQ(e.diagnostics().front().key_path, "backends.ib");
    EXPECT_NE(e.diagnostics().front().mark.line, 0);
    EXPECT_NE(e.diagnostics().front().message.find("projection: weighted needs pressure_solver: multigrid"), std::string::npos);
  }
  EXPECT_FALSE(instance.has_value());
}

}  // namespace
}  // namespace fish::fsi
