#include "fish/fsi/model.hpp"

#include "fish/geometry/case_shapes.hpp"

namespace fish::fsi {

backend::ModelDescription model_description(const cases::Case& c) {
  backend::ModelDescription m;
  m.dimension = c.dimension;
  m.fluid_density = c.fluid.density;
  m.fluid_viscosity = c.fluid.viscosity;
  for (const auto& b : c.bodies) {
    const geometry::BodyGeometry g = geometry::body_geometry(c, b);
    backend::ModelDescription::Body d;
    d.name = b.name;
    d.deforming = b.deformation.has_value();
    d.mass = g.mass.mass;
    for (int i = 0; i < 3; ++i) {
      d.center_of_mass[i] = g.mass.center_of_mass[i];
      for (int j = 0; j < 3; ++j) d.inertia[3 * i + j] = g.mass.inertia(i, j);
    }
    for (const auto& p : g.mesh.vertices) d.vertices.insert(d.vertices.end(), {p.x(), p.y(), p.z()});
    if (c.dimension == 2) {
      // A closed polyline: segment i joins vertex i and i + 1.
      const int n = static_cast<int>(g.mesh.vertices.size());
      for (int i = 0; i < n; ++i) d.elements.insert(d.elements.end(), {i, (i + 1) % n});
    } else {
      for (const auto& t : g.mesh.triangles) d.elements.insert(d.elements.end(), {t[0], t[1], t[2]});
    }
    m.bodies.push_back(std::move(d));
  }
  for (const auto& j : c.joints) m.bodies[c.body_index(j.child)].parent = c.body_index(j.parent);
  return m;
}

void create_backend(std::optional<backend::Instance>& into, const cases::Case& c, const backend::Plugin& plugin,
                    const backend::ModelDescription& description) {
  try {
    into.emplace(plugin, c.backend_config, description);
  } catch (const backend::BackendError& e) {
    throw cases::InputError(c.document.value_mark("/backends/" + c.backend), "backends." + c.backend, e.what());
  }
}

}  // namespace fish::fsi
