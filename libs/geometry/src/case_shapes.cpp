#include "fish/geometry/case_shapes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "fish/geometry/check.hpp"
#include "fish/geometry/shapes.hpp"

namespace fish::geometry {

namespace {

using cases::Json;

// A profile from the case: a number, or an expression of one variable (s or theta).
Profile profile(const Json& v, const cases::ParamTable& params, const std::string& variable) {
  if (v.is_number()) {
    const double x = v.get<double>();
    return [x](double) { return x; };
  }
  const cases::Formula f(v.get<std::string>(), params, {variable});
  return [f](double x) { return f(std::span<const double>(&x, 1)); };
}

// Linear interpolation in a table, constant beyond its ends.
Profile table(std::vector<double> x, std::vector<double> y) {
  return [x = std::move(x), y = std::move(y)](double q) {
    if (q <= x.front()) return y.front();
    if (q >= x.back()) return y.back();
    const auto it = std::upper_bound(x.begin(), x.end(), q);
    const std::size_t i = static_cast<std::size_t>(it - x.begin());
    const double s = (q - x[i - 1]) / (x[i] - x[i - 1]);
    return y[i - 1] + s * (y[i] - y[i - 1]);
  };
}

std::vector<double> numbers(const Json& a) {
  std::vector<double> v;
  for (const auto& x : a) v.push_back(x.get<double>());
  return v;
}

Mesh make_mesh(const cases::Case& c, const Json& shape, const std::string& pointer, std::vector<double>& ray_angles) {
  const int dim = c.dimension;
  const int n = shape.contains("resolution") ? shape["resolution"].get<int>() : default_resolution(dim);
  auto fail = [&](const std::string& key, const std::string& message) -> Mesh {
    throw cases::InputError(c.document.value_mark(pointer + "/" + key), cases::key_path(pointer + "/" + key), message);
  };
  std::vector<std::string> kinds;
  for (const char* k : {"ellipse", "ellipsoid", "naca", "slender", "fin", "file"})
    if (shape.contains(k)) kinds.push_back(k);
  if (kinds.size() != 1) {
    throw cases::InputError(c.document.value_mark(pointer), cases::key_path(pointer),
                            kinds.empty() ? "a shape needs one of ellipse, ellipsoid, naca, slender, fin or file"
                                          : "a shape is one of ellipse, ellipsoid, naca, slender, fin or file, not " +
                                                kinds[0] + " and " + kinds[1]);
  }
  const std::string kind = kinds[0];
  const Json& s = shape[kind];
  try {
    if (kind == "ellipse") {
      if (dim != 2) return fail(kind, "an ellipse is a 2D shape (use ellipsoid in 3D)");
      return ellipse(s["length"], s["width"], n);
    }
    if (kind == "ellipsoid") {
      if (dim != 3) return fail(kind, "an ellipsoid is a 3D shape (use ellipse in 2D)");
      return ellipsoid(s["length"], s["width"], s["height"], n);
    }
    if (kind == "naca") {
      if (dim == 3 && !s.contains("span")) return fail(kind, "a 3D foil needs a span");
      if (dim == 2 && s.contains("span")) return fail(kind + "/span", "a 2D foil has no span");
      return naca_foil(s["code"], s["chord"], s.value("origin", 0.5), dim == 3 ? s["span"].get<double>() : 0.0, n);
    }
    if (kind == "slender") {
      if (dim == 3 && !s.contains("height")) return fail(kind, "a 3D slender body needs a height law h(s)");
      const Profile w = profile(s["width"], c.params, "s");
      const Profile h = dim == 3 ? profile(s["height"], c.params, "s") : Profile([](double) { return 0.0; });
      return slender_segment(w, h, s["from"], s["to"], dim, n);
    }
    if (kind == "fin") {
      if (dim != 3) return fail(kind, "a fin surface is 3D");
      Fin fin;
      fin.root[0] = s["root"][0], fin.root[1] = s["root"][1];
      fin.angles[0] = s["angles"][0], fin.angles[1] = s["angles"][1];
      if (!(fin.angles[1] > fin.angles[0]))
        return fail(kind + "/angles", "the last ray's angle must be above the first's (theta0 < theta1)");
      if (!(fin.angles[0] >= -std::numbers::pi && fin.angles[1] <= std::numbers::pi))
        return fail(kind + "/angles", "ray angles are in radians, within [-pi, pi]");
      fin.thickness = s.value("thickness", 0.0);
      if (s.contains("length") == s.contains("chords")) return fail(kind, "a fin needs its ray lengths: length (a function of theta) or chords (a table)");
      if (s.contains("length")) {
        fin.length = profile(s["length"], c.params, "theta");
      } else {
        const auto a = numbers(s["chords"]["angles"]), l = numbers(s["chords"]["lengths"]);
        if (a.size() != l.size()) return fail(kind + "/chords", "angles and lengths must have the same length");
        for (std::size_t i = 1; i < a.size(); ++i)
          if (!(a[i] > a[i - 1])) return fail(kind + "/chords/angles", "the angles must increase");
        fin.length = table(a, l);
      }
      // The fin's frame in the body: z along the root, x along the theta = 0 ray.
      const Point z = Point(s["root_direction"][0], s["root_direction"][1], s["root_direction"][2]);
      Point x = Point(s["ray_direction"][0], s["ray_direction"][1], s["ray_direction"][2]);
      if (z.norm() == 0) return fail(kind + "/root_direction", "the direction has zero length");
      x -= x.dot(z.normalized()) * z.normalized();
      if (x.norm() < 1e-9)
        return fail(kind + "/ray_direction", "the ray direction must not be parallel to the root direction");
      Eigen::Matrix3d R;
      R.col(0) = x.normalized();
      R.col(2) = z.normalized();
      R.col(1) = R.col(2).cross(R.col(0));
      return transformed(fin_surface(fin, n, &ray_angles), R, Point::Zero());
    }
    // file
    if (dim != 3) return fail(kind, "a mesh file is a 3D shape");
    const std::filesystem::path path = s["path"].get<std::string>();  // absolute: the loader made it so
    Mesh m = read_mesh(path, s.value("scale", 1.0));
    const MeshReport report = check_mesh(m);
    if (!report.ok()) {
      if (!s.value("repair", false)) {
        std::string text = path.string() + " is not a closed, oriented, manifold mesh:";
        for (const auto& p : report.problems) text += "\n  " + p;
        text += "\n  (set repair: true to repair what is safe, or check it with fishmesh --check)";
        return fail(kind + "/path", text);
      }
      std::vector<std::string> actions;
      m = repair_mesh(m, actions);
    }
    return m;
  } catch (const cases::InputError&) {
    throw;
  } catch (const std::exception& e) {
    return fail(kind, e.what());
  }
}

}  // namespace

int default_resolution(int dimension) { return dimension == 2 ? 256 : 192; }

BodyGeometry body_geometry(const cases::Case& c, const cases::Body& b) {
  BodyGeometry g;
  const int index = c.body_index(b.name);
  const std::string pointer = "/bodies/" + std::to_string(index);
  if (b.shape.is_object() && !b.shape.empty()) g.mesh = make_mesh(c, b.shape, pointer + "/shape", g.ray_angles);
  g.mesh.dimension = c.dimension;
  if (!b.mass_from_shape()) {
    g.mass.mass = *b.mass;
    g.mass.center_of_mass = Point(b.center_of_mass[0], b.center_of_mass[1], b.center_of_mass[2]);
    const auto& I = *b.inertia;
    g.mass.inertia << I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2];
    g.volume = b.volume.value_or(0);
    g.center_of_buoyancy = Point(b.center_of_buoyancy[0], b.center_of_buoyancy[1], b.center_of_buoyancy[2]);
    return g;
  }
  g.computed = true;
  try {
    if (g.mesh.sheet) {
      if (b.density) throw std::invalid_argument("a zero-thickness fin has no volume: give it areal_density (kg/m^2) or a mass");
      g.mass = sheet_properties(g.mesh, b.areal_density.value_or(1.0));
    } else {
      if (b.areal_density) throw std::invalid_argument("areal_density is for zero-thickness fins: give density (kg/m^3)");
      g.mass = solid_properties(g.mesh, b.density.value_or(1.0));
    }
    if (!b.density && !b.areal_density) g.mass = with_mass(g.mass, *b.mass);
    if (!std::isfinite(g.mass.mass) || !std::isfinite(g.mass.volume) || !g.mass.inertia.allFinite() ||
        !g.mass.center_of_mass.allFinite())
      throw std::invalid_argument("its mass properties are out of a double's range (a size or density too large?)");
  } catch (const std::exception& e) {
    throw cases::InputError(c.document.value_mark(pointer + "/shape"), cases::key_path(pointer + "/shape"), e.what());
  }
  g.volume = b.volume ? *b.volume : g.mass.volume;
  g.center_of_buoyancy = b.center_of_buoyancy_given
                             ? Point(b.center_of_buoyancy[0], b.center_of_buoyancy[1], b.center_of_buoyancy[2])
                             : g.mass.center_of_mass;
  return g;
}

std::vector<BodyGeometry> case_geometry(const cases::Case& c) {
  std::vector<BodyGeometry> out;
  for (const auto& b : c.bodies) out.push_back(body_geometry(c, b));
  return out;
}

}  // namespace fish::geometry
