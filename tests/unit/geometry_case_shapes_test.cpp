// A case's bodies as meshes with their mass properties (libs/geometry/src/case_shapes.cpp): given
// mass properties kept, computed ones from the shape and its density, buoyancy from the shape, and
// a density that does not fit the shape refused at the shape's place.
#include "fish/geometry/case_shapes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fish/case/case.hpp"
#include "fish/case/diagnostic.hpp"

namespace fish::geometry {
namespace {

cases::Case load(const std::string& bodies, int dimension = 2) {
  cases::LoadOptions o;
  o.backend_schemas["vacuum"] = nlohmann::json::object();
  const std::string text = "name: s\ndimension: " + std::to_string(dimension) + "\ntime: {dt: 0.1, end: 1}\nbodies:\n" + bodies +
                           "reference: {body: B}\n";
  return cases::load_case(cases::parse_yaml_document(text, "s.yaml"), o);
}

TEST(GeometryCaseShapes, GivenMassPropertiesAreKept) {
  const cases::Case c = load("  - {name: B, mass: 2, inertia: [1, 2, 3, 0, 0, 0.5], center_of_mass: [0.1, 0, 0], "
                             "shape: {ellipse: {length: 0.2, width: 0.04}}}\n");
  const BodyGeometry g = body_geometry(c, c.bodies[0]);
  EXPECT_FALSE(g.computed);
  EXPECT_EQ(g.mass.mass, 2);
  EXPECT_EQ(g.mass.inertia(0, 1), 0.0);
  EXPECT_EQ(g.mass.inertia(1, 2), 0.5);
  EXPECT_EQ(g.mass.center_of_mass, Point(0.1, 0, 0));
  EXPECT_EQ(g.mesh.vertices.size(), static_cast<std::size_t>(default_resolution(2)));
  EXPECT_EQ(g.mesh.dimension, 2);
}

// An ellipse of semi-axes 0.1 and 0.02 at 1000 kg/m^3: mass rho pi a b per metre of depth, its
// polygon of 256 vertices short of the ellipse's area by (2 pi^2 / 3) / n^2 = 1e-4 of it; the
// displaced volume and the centre of buoyancy are the shape's. A mass alone scales the shape's.
TEST(GeometryCaseShapes, MassPropertiesFromTheShapeAndItsDensity) {
  const double exact = 1000 * M_PI * 0.1 * 0.02;
  const cases::Case c = load("  - {name: B, density: 1000, shape: {ellipse: {length: 0.2, width: 0.04}}}\n");
  const BodyGeometry g = body_geometry(c, c.bodies[0]);
  EXPECT_TRUE(g.computed);
  EXPECT_NEAR(g.mass.mass, exact, 1.1e-4 * exact);
  EXPECT_LT(g.mass.mass, exact);
  EXPECT_NEAR(g.volume, g.mass.mass / 1000, 1e-15);
  EXPECT_LT(g.center_of_buoyancy.norm(), 1e-15);
  const cases::Case m = load("  - {name: B, mass: 3, shape: {ellipse: {length: 0.2, width: 0.04}}}\n");
  const BodyGeometry scaled = body_geometry(m, m.bodies[0]);
  EXPECT_DOUBLE_EQ(scaled.mass.mass, 3.0);
  EXPECT_NEAR(scaled.mass.inertia(2, 2) / g.mass.inertia(2, 2), 3.0 / g.mass.mass, 1e-12);
}

TEST(GeometryCaseShapes, ADensityThatDoesNotFitTheShapeIsRefusedAtTheShape) {
  const std::string sheet = "shape: {fin: {root: [0, 0.01], angles: [0, 0.5], length: 0.02, thickness: 0}}";
  const std::string wedge = "shape: {fin: {root: [0, 0.01], angles: [0, 0.5], length: 0.02, thickness: 0.001}}";
  const auto message = [](const cases::Case& c) {
    try {
      body_geometry(c, c.bodies[0]);
    } catch (const cases::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(load("  - {name: B, density: 1000, " + sheet + "}\n", 3)),
            "s.yaml:5:37: bodies.0.shape: a zero-thickness fin has no volume: give it areal_density (kg/m^2) or a mass");
  EXPECT_EQ(message(load("  - {name: B, areal_density: 1, " + wedge + "}\n", 3)),
            "s.yaml:5:40: bodies.0.shape: areal_density is for zero-thickness fins: give density (kg/m^3)");
  const cases::Case fin = load("  - {name: B, areal_density: 2, " + sheet + "}\n", 3);
  EXPECT_TRUE(body_geometry(fin, fin.bodies[0]).mesh.sheet);
  EXPECT_FALSE(body_geometry(fin, fin.bodies[0]).ray_angles.empty());
}

}  // namespace
}  // namespace fish::geometry
