#include "motion.hpp"

#include <stdexcept>

#include "fish/fsi/series.hpp"
#include "fish/geometry/case_shapes.hpp"
#include "fish/mbd/dynamics.hpp"

namespace fish::fsi {

namespace {

// A formula is copied into the law (each copy compiles its own parser: a run's laws share no
// state with the case or with another run's).
kinematics::RayLaw ray_law(const cases::RayLawSpec& s) {
  if (s.formula)
    return kinematics::RayLaw::of([f = *s.formula](double theta) { return f(std::span<const double>(&theta, 1)); });
  return s.cosine ? kinematics::RayLaw::cosine(s.offset, s.amplitude, s.omega) : kinematics::RayLaw::polynomial(s.coefficients);
}

int description_index(const backend::ModelDescription& d, const std::string& name) {
  for (std::size_t i = 0; i < d.bodies.size(); ++i)
    if (d.bodies[i].name == name) return static_cast<int>(i);
  throw std::logic_error("body " + name + " is not in the backend's model");
}

}  // namespace

std::vector<Surface> deforming_surfaces(const cases::Case& c, const mbd::Model& model) {
  std::vector<Surface> out;
  for (const cases::Body& b : c.bodies) {
    if (!b.deformation) continue;
    const geometry::BodyGeometry g = geometry::body_geometry(c, b);
    Surface s;
    s.body = model.body_index(b.name);
    s.law = {ray_law(b.deformation->amplitude), ray_law(b.deformation->phase), b.deformation->omega,
             b.deformation->degrees, b.deformation->symmetric};
    const auto& fin = b.shape["fin"];
    const mbd::Vec3 root = mbd::Vec3(fin["root_direction"][0], fin["root_direction"][1], fin["root_direction"][2]).normalized();
    for (int i = 0; i < 3; ++i) s.root[i] = root[i];
    for (const auto& p : g.mesh.vertices) s.rest.insert(s.rest.end(), {p.x(), p.y(), p.z()});
    s.angles = g.ray_angles;
    s.position.resize(s.rest.size()), s.velocity.resize(s.rest.size());
    s.earth_position.resize(s.rest.size()), s.earth_velocity.resize(s.rest.size());
    out.push_back(std::move(s));
  }
  return out;
}

void deform(std::vector<Surface>& surfaces, const mbd::Data& data, double t, std::vector<fish_body_motion>& motion) {
  for (Surface& s : surfaces) {
    s.law.deform_about(s.root, s.angles, s.rest, t, s.position, s.velocity);
    const mbd::Placement& T = data.pose[s.body];
    const mbd::Vec6 v = mbd::earth_twist(data, s.body);
    for (std::size_t i = 0; i < s.rest.size(); i += 3) {
      const mbd::Vec3 r = T.rotation * mbd::Vec3(s.position[i], s.position[i + 1], s.position[i + 2]);
      const mbd::Vec3 x = r + T.translation;
      const mbd::Vec3 u = mbd::linear(v) + mbd::angular(v).cross(r) +
                          T.rotation * mbd::Vec3(s.velocity[i], s.velocity[i + 1], s.velocity[i + 2]);
      for (int a = 0; a < 3; ++a) s.earth_position[i + a] = x[a], s.earth_velocity[i + a] = u[a];
    }
    motion[s.body].vertex_positions = s.earth_position.data();
    motion[s.body].vertex_velocities = s.earth_velocity.data();
  }
}

std::vector<fish_body_motion> body_motion(const mbd::Model& model, const mbd::Data& data) {
  std::vector<fish_body_motion> motion(model.bodies.size());
  for (int k = 0; k < model.size(); ++k) {
    fish_body_motion& m = motion[k];
    const mbd::Placement& T = data.pose[k];
    const mbd::Quat q(T.rotation);
    for (int i = 0; i < 3; ++i) m.position[i] = T.translation[i];
    m.orientation[0] = q.w(), m.orientation[1] = q.x(), m.orientation[2] = q.y(), m.orientation[3] = q.z();
    const mbd::Vec6 v = mbd::earth_twist(data, k);
    for (int i = 0; i < 3; ++i) m.linear_velocity[i] = v[i], m.angular_velocity[i] = v[3 + i];
    m.vertex_positions = nullptr;  // set by deform for deforming bodies
    m.vertex_velocities = nullptr;
  }
  return motion;
}

BackendOrder backend_order(const mbd::Model& model, const backend::ModelDescription& d) {
  BackendOrder o;
  for (const mbd::Body& b : model.bodies) o.of_model.push_back(description_index(d, b.name));
  return o;
}

std::string surfaces_vtp(const mbd::Model& model, const mbd::Data& data, const backend::ModelDescription& description,
                         const BackendOrder& order, std::vector<Surface>& surfaces, double t) {
  std::vector<fish_body_motion> motion = body_motion(model, data);
  deform(surfaces, data, t, motion);
  std::string points, velocities, connectivity, offsets, bodies;
  long base = 0, cells = 0;
  const int per_cell = description.dimension == 2 ? 2 : 3;
  auto triple = [](std::string& out, const double* x) {
    out += format_number(x[0]) + ' ' + format_number(x[1]) + ' ' + format_number(x[2]) + '\n';
  };
  for (int k = 0; k < model.size(); ++k) {
    const auto& d = description.bodies[static_cast<std::size_t>(order.of_model[static_cast<std::size_t>(k)])];
    const std::size_t n = d.vertices.size() / 3;
    if (n == 0) continue;
    const fish_body_motion& m = motion[k];
    const mbd::Placement& T = data.pose[k];
    const mbd::Vec3 v(m.linear_velocity), w(m.angular_velocity);
    for (std::size_t i = 0; i < n; ++i) {
      if (m.vertex_positions) {
        triple(points, m.vertex_positions + 3 * i);
        triple(velocities, m.vertex_velocities + 3 * i);
      } else {
        const mbd::Vec3 r = T.rotation * mbd::Vec3(d.vertices[3 * i], d.vertices[3 * i + 1], d.vertices[3 * i + 2]);
        const mbd::Vec3 x = r + T.translation, u = v + w.cross(r);
        triple(points, x.data());
        triple(velocities, u.data());
      }
    }
    for (std::size_t e = 0; e < d.elements.size(); e += per_cell) {
      for (int a = 0; a < per_cell; ++a) connectivity += std::to_string(base + d.elements[e + a]) + (a + 1 < per_cell ? " " : "\n");
      offsets += std::to_string(per_cell * ++cells) + '\n';
      bodies += std::to_string(order.of_model[static_cast<std::size_t>(k)]) + '\n';
    }
    base += static_cast<long>(n);
  }
  const char* kind = per_cell == 2 ? "Lines" : "Polys";
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n";
  s += "<Piece NumberOfPoints=\"" + std::to_string(base) + "\" NumberOfVerts=\"0\" NumberOfLines=\"" +
       std::to_string(per_cell == 2 ? cells : 0) + "\" NumberOfStrips=\"0\" NumberOfPolys=\"" +
       std::to_string(per_cell == 3 ? cells : 0) + "\">\n";
  s += "<PointData Vectors=\"velocity\">\n<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n" +
       velocities + "</DataArray>\n</PointData>\n";
  s += "<CellData Scalars=\"body\">\n<DataArray type=\"Int32\" Name=\"body\" format=\"ascii\">\n" + bodies +
       "</DataArray>\n</CellData>\n";
  s += "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n" + points + "</DataArray>\n</Points>\n";
  s += std::string("<") + kind + ">\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n" + connectivity +
       "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n" + offsets + "</DataArray>\n</" + kind + ">\n";
  return s + "</Piece>\n</PolyData>\n</VTKFile>\n";
}

}  // namespace fish::fsi
