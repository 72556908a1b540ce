#include "fish/case/case.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <regex>
#include <set>
#include <span>

#include "fish/case/schema.hpp"
#include "case_schema_text.h"

namespace fish::cases {

using nlohmann::json;

int Case::body_index(const std::string& n) const {
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == n) return static_cast<int>(i);
  return -1;
}

json case_schema(const LoadOptions& options) {
  json schema = json::parse(fishkit_case_schema_text);
  json& backends = schema["properties"]["backends"];
  backends["additionalProperties"] = false;
  backends["properties"] = json::object();
  for (const auto& [name, s] : options.backend_schemas) backends["properties"][name] = s;
  return schema;
}

namespace {

void throw_if(std::vector<Diagnostic>& errors) {
  if (!errors.empty()) throw InputError(errors);
}

// Params: evaluated in order; each may use the earlier ones and pi.
ParamTable evaluate_params(Document& doc) {
  ParamTable table;
  if (!doc.root.contains("params") || doc.root["params"].is_null()) return table;
  Json& params = doc.root["params"];
  if (!params.is_object())
    throw InputError(doc.value_mark("/params"), "params", "expected a mapping of name: value");
  for (auto it = params.begin(); it != params.end(); ++it) {
    const std::string pointer = "/params/" + pointer_token(it.key());
    const NodeMark m = doc.mark(pointer);
    double v = 0;
    try {
      if (it->is_number()) v = it->get<double>();
      else if (it->is_string()) v = evaluate(it->get<std::string>(), table);
      else
        throw InputError(m.value, key_path(pointer),
                         "expected a number or an expression, got " + describe_value(*it));
      table.add(it.key(), v);
    } catch (const ExpressionError& e) {
      if (it->is_string()) {
        throw InputError(doc.offset_mark(pointer, e.position()), key_path(pointer),
                         "in expression '" + it->get<std::string>() + "' at position " +
                             std::to_string(e.position() + 1) + ": " + e.what() +
                             " (a param may use pi and the params above it)");
      }
      throw InputError(m.key, key_path(pointer), e.what());
    }
    *it = v;
  }
  return table;
}

// Reference-body DOFs default to the dimension: 2D swims in the XY plane.
void fill_dimension_defaults(Document& doc) {
  Json& root = doc.root;
  if (!root.contains("dimension") || !root["dimension"].is_number_integer()) return;
  if (!root.contains("reference") || !root["reference"].is_object()) return;
  Json& ref = root["reference"];
  if (!ref.contains("dofs")) ref["dofs"] = Json::object();
  if (!ref["dofs"].is_object()) return;
  const bool planar = root["dimension"] == 2;
  for (const char* d : dof_names) {
    if (ref["dofs"].contains(d)) continue;
    const std::string n = d;
    ref["dofs"][d] = (!planar || n == "x" || n == "y" || n == "yaw") ? "free" : "locked";
  }
}

// The selected backend's section exists (so that the walker fills in its defaults). One the case
// lacks is marked where the backend was chosen (the `backend:` line, or --backend), so that a key
// the backend requires is reported there rather than at the top of the file.
// Returns the section's key path where it added one ("" where the case has it).
std::string add_selected_backend_section(Document& doc, const LoadOptions& options, const json& schema) {
  Json& root = doc.root;
  const Json backend = root.contains("backend") ? root["backend"]
                                                : Json(schema["properties"]["backend"]["default"].get<std::string>());
  if (!backend.is_string() || !options.backend_schemas.count(backend.get<std::string>())) return "";
  const SourceMark chosen = doc.value_mark("/backend");
  if (!root.contains("backends")) {
    root["backends"] = Json::object();
    doc.set_mark("/backends", {chosen, chosen, false});
  }
  const std::string name = backend.get<std::string>();
  if (root["backends"].is_object() && !root["backends"].contains(name)) {
    root["backends"][name] = Json::object();
    doc.set_mark("/backends/" + pointer_token(name), {chosen, chosen, false});
    return "backends." + name;
  }
  return "";
}

// A key the backend requires, missing from a section the case does not have at all (a case run
// on another backend than its own): say how to give it.
void hint_missing_section(std::vector<Diagnostic>& errors, const std::string& section) {
  if (section.empty()) return;
  for (Diagnostic& d : errors)
    if (d.message == "required key is missing" && d.key_path.rfind(section + ".", 0) == 0)
      d.message += " (the case has no " + section + " section: add one, or give it with -s " + d.key_path + "=VALUE)";
}

class Converter {
 public:
  Converter(const Document& doc, const ParamTable& params, double time_scale)
      : doc_(doc), params_(params), time_scale_(time_scale) {}

  const Json& at(const std::string& p) const { return doc_.root.at(Json::json_pointer(p)); }
  bool has(const std::string& p) const { return doc_.root.contains(Json::json_pointer(p)); }
  double number(const std::string& p) const { return at(p).get<double>(); }
  Vec3 vec3(const std::string& p) const {
    const Json& v = at(p);
    return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
  }
  TimeFunction time_function(const std::string& p, std::vector<std::string> context = {}) const {
    const Json& v = at(p);
    if (v.is_number()) return TimeFunction::constant(v.get<double>());
    if (v.is_string()) return TimeFunction::expression(v.get<std::string>(), params_, context, time_scale_);
    // a law mapping (validated by the schema)
    return TimeFunction::sine(v["amplitude"].get<double>(), v["omega"].get<double>(),
                              v["phase"].get<double>(), v["offset"].get<double>());
  }
  // A formula of the given variables (the schema walker has checked that it compiles).
  Formula formula(const std::string& p, std::vector<std::string> variables) const {
    return Formula(at(p).get<std::string>(), params_, std::move(variables));
  }
  void error(const std::string& p, const std::string& message, bool at_key = false) {
    errors.push_back({at_key ? doc_.key_mark(p) : doc_.value_mark(p), key_path(p), message});
  }
  std::vector<Diagnostic> errors;

 private:
  const Document& doc_;
  const ParamTable& params_;
  double time_scale_;
};

// A sampled value in an error: %.6g, or "not a number (NaN)".
std::string sample_text(double x) { return std::isnan(x) ? "not a number (NaN)" : shown(x); }

// A time law written as a formula (a prescribed DOF, an actuated angle, a passive joint's torque)
// must be finite over the run, with its rate and acceleration, which the motion takes at every
// step by central differences over t +- 2 h (h = 1e-3 of the period): it is sampled at 257
// instants from 0 to time.end. Without this, 0.1*sqrt(t) (its rate at t = 0 reaches t < 0) ran
// one step and stopped with "the reference body's state is not finite". A sampling, not a proof.
void check_time_law(Converter& cv, const std::string& p, const TimeFunction& f, double end) {
  if (f.law() != TimeFunction::Law::expression || !f.context().empty()) return;
  constexpr int samples = 257;
  for (int i = 0; i < samples; ++i) {
    const double t = end * i / (samples - 1);
    for (const auto& [what, v] : {std::pair{"its value", f.value(t)}, std::pair{"its rate (a difference over t +- 2 h)", f.rate(t)},
                                  std::pair{"its acceleration (a difference over t +- 2 h)", f.acceleration(t)}})
      if (!std::isfinite(v)) {
        cv.error(p, "'" + f.text() + "': " + what + " is " + sample_text(v) +
                        " at t = " + sample_text(t) + " s (h = " + sample_text(f.step()) +
                        " s); the motion needs all three finite over the run, 0 to time.end");
        return;
      }
  }
}

// A ray law written as a formula of theta must be finite on the fin's rays: it is sampled at 257
// angles across their span (the laws see theta as deform does: |theta| when symmetric, degrees
// with `degrees`). A sampling, not a proof; a singularity between samples shows as a run's NaN.
void check_ray_formulas(Converter& cv, const std::string& q, const FinRayDeformation& d, const Json& fin) {
  double lo = 0, hi = 0;
  if (fin.contains("angles")) {
    lo = fin["angles"][0].get<double>(), hi = fin["angles"][1].get<double>();
  } else if (fin.contains("chords")) {
    const auto& a = fin["chords"]["angles"];
    lo = hi = a[0].get<double>();
    for (const auto& x : a) lo = std::min(lo, x.get<double>()), hi = std::max(hi, x.get<double>());
  }
  for (const auto& [key, law] : {std::pair{"amplitude", &d.amplitude}, std::pair{"phase", &d.phase}}) {
    if (!law->formula) continue;
    constexpr int samples = 257;
    for (int i = 0; i < samples; ++i) {
      const double ray = lo + (hi - lo) * i / (samples - 1);
      double theta = d.symmetric ? std::abs(ray) : ray;
      if (d.degrees) theta *= 180 / M_PI;
      const double v = (*law->formula)(std::span<const double>(&theta, 1));
      if (!std::isfinite(v)) {
        cv.error(q + "/" + key, "'" + law->formula->text() + "' is " + sample_text(v) + " at theta = " + sample_text(theta) +
                                    (d.degrees ? " deg" : " rad") + ", on the fin's rays (" + sample_text(lo) + " to " +
                                    sample_text(hi) + " rad)");
        break;
      }
    }
  }
}

// Whether the symmetric matrix [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]] is positive
// semi-definite: every principal minor >= 0 (the leading ones alone would pass [[0, 0, 0],
// [0, 1, 2], [0, 2, 1]]), to a round-off tolerance relative to the largest entry.
bool positive_semidefinite(double xx, double yy, double zz, double xy, double xz, double yz) {
  const double scale = std::max({std::fabs(xx), std::fabs(yy), std::fabs(zz), std::fabs(xy), std::fabs(xz),
                                 std::fabs(yz), 1e-300});
  const double tol = 1e-12, t1 = -tol * scale, t2 = t1 * scale, t3 = t2 * scale;
  const double d3 = xx * (yy * zz - yz * yz) - xy * (xy * zz - yz * xz) + xz * (xy * yz - yy * xz);
  return xx >= t1 && yy >= t1 && zz >= t1 && xx * yy - xy * xy >= t2 && xx * zz - xz * xz >= t2 &&
         yy * zz - yz * yz >= t2 && d3 >= t3;
}

// What is wrong with the inertia tensor I = [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] of a body, or "" if
// nothing. A body's tensor is positive semi-definite, and in 3D its principal moments obey the
// triangle inequality (I1 <= I2 + I3): both hold exactly when the second moment
// S = integral of r r^T dm = tr(I)/2 E - I is positive semi-definite. A 2D body is a prism per
// metre of depth, whose Ixx and Iyy carry the unbounded integral of z^2 dm and do not enter the
// planar dynamics, so there only I itself is checked.
std::string inertia_problem(const std::array<double, 6>& I, int dimension) {
  const double xx = I[0], yy = I[1], zz = I[2], xy = I[3], xz = I[4], yz = I[5];
  if (!positive_semidefinite(xx, yy, zz, xy, xz, yz)) return "it must be positive semi-definite";
  const double h = (xx + yy + zz) / 2;
  if (dimension == 3 && !positive_semidefinite(h - xx, h - yy, h - zz, -xy, -xz, -yz))
    return "in 3D the largest principal moment must not exceed the sum of the other two";
  return "";
}

void convert(Case& c, const ParamTable& params) {
  const Document& doc = c.document;
  const Json& root = doc.root;
  c.params = params;
  c.name = root["name"];
  c.description = root.value("description", "");
  c.dimension = root["dimension"];
  c.time.dt = root["time"]["dt"];
  c.time.end = root["time"]["end"];
  if (root["time"].contains("period")) c.time.period = root["time"]["period"].get<double>();
  Converter cv(doc, params, c.time.period.value_or(1.0));
  if (c.time.dt > c.time.end) cv.error("/time/dt", "the time step is longer than the run (time.end)");
  c.time.min_dt = root["time"].contains("min_dt") ? root["time"]["min_dt"].get<double>() : 1e-3 * c.time.dt;
  if (c.time.min_dt > c.time.dt) cv.error("/time/min_dt", "the smallest adaptive step is longer than time.dt");
  c.fluid.density = root["fluid"]["density"];
  c.fluid.viscosity = root["fluid"]["viscosity"];
  c.gravity.enabled = root["gravity"]["enabled"];
  c.gravity.acceleration = cv.vec3("/gravity/acceleration");
  c.gravity.buoyancy = root["gravity"]["buoyancy"];
  if (c.gravity.enabled && c.dimension == 2 && c.gravity.acceleration[2] != 0)
    cv.error("/gravity/acceleration", "a 2D case lives in the XY plane: gravity must have no z component "
                                      "(e.g. [0, -9.81, 0] for a vertical plane)");

  // Bodies.
  std::map<std::string, std::string> body_pointer;
  for (std::size_t i = 0; i < root["bodies"].size(); ++i) {
    const std::string p = "/bodies/" + std::to_string(i);
    Body b;
    b.name = cv.at(p + "/name");
    if (body_pointer.count(b.name)) {
      cv.error(p + "/name", "a body named '" + b.name + "' is already defined");
      continue;
    }
    body_pointer[b.name] = p;
    if (cv.has(p + "/mass")) b.mass = cv.number(p + "/mass");
    b.center_of_mass_given = cv.has(p + "/center_of_mass");
    if (b.center_of_mass_given) b.center_of_mass = cv.vec3(p + "/center_of_mass");
    if (cv.has(p + "/inertia")) {
      std::array<double, 6> I{};
      for (int k = 0; k < 6; ++k) I[k] = cv.at(p + "/inertia")[k].get<double>();
      if (const std::string why = inertia_problem(I, c.dimension); !why.empty())
        cv.error(p + "/inertia", "not a physical inertia tensor: " + why);
      b.inertia = I;
    }
    if (cv.has(p + "/density")) b.density = cv.number(p + "/density");
    if (cv.has(p + "/areal_density")) b.areal_density = cv.number(p + "/areal_density");
    if (cv.has(p + "/volume")) b.volume = cv.number(p + "/volume");
    b.center_of_buoyancy_given = cv.has(p + "/center_of_buoyancy");
    b.center_of_buoyancy = b.center_of_buoyancy_given ? cv.vec3(p + "/center_of_buoyancy") : b.center_of_mass;
    if (cv.has(p + "/shape")) b.shape = cv.at(p + "/shape");
    if (cv.has(p + "/deformation/fin_rays")) {
      const std::string q = p + "/deformation/fin_rays";
      auto ray_law = [&](const std::string& at) {
        RayLawSpec law;
        if (!cv.has(at)) return law;
        const Json& v = cv.at(at);
        if (v.is_number()) {
          law.coefficients = {v.get<double>()};
        } else if (v.is_string()) {
          law.formula = cv.formula(at, {"theta"});
        } else if (v.contains("polynomial") == v.contains("cosine")) {
          cv.error(at, "a ray law is a number, {polynomial: [...]} or {cosine: {offset, amplitude, omega}}");
        } else if (v.contains("polynomial")) {
          law.coefficients.clear();
          for (const auto& c : v["polynomial"]) law.coefficients.push_back(c.get<double>());
        } else {
          law.cosine = true;
          law.offset = v["cosine"]["offset"], law.amplitude = v["cosine"]["amplitude"], law.omega = v["cosine"]["omega"];
        }
        return law;
      };
      FinRayDeformation d;
      d.amplitude = ray_law(q + "/amplitude");
      d.phase = ray_law(q + "/phase");
      d.omega = cv.number(q + "/omega");
      d.degrees = cv.at(q + "/degrees").get<bool>();
      d.symmetric = cv.at(q + "/symmetric").get<bool>();
      if (!b.shape.is_object() || !b.shape.contains("fin"))
        cv.error(q, "fin-ray deformation needs a fin shape (its rays and root direction)");
      else
        check_ray_formulas(cv, q, d, b.shape["fin"]);
      b.deformation = d;
    }
    // Mass properties: as given (mass and inertia), or from the shape with a density, an areal
    // density or a mass to scale to.
    const bool has_shape = b.shape.is_object() && !b.shape.empty();
    // An empty shape reads as none (the body has no surface: no backend sees it), which is
    // seldom what `shape: {}` was written for.
    if (cv.has(p + "/shape") && b.shape.is_object() && b.shape.empty())
      cv.error(p + "/shape", "an empty shape: give one of ellipse, ellipsoid, naca, slender, fin or file, or leave shape out "
                             "(a body without one has no surface, and the fluid does not see it)");
    if (b.inertia && !b.mass) cv.error(p + "/inertia", "an inertia needs a mass beside it");
    if (b.mass && b.inertia) {
      if (b.density || b.areal_density)
        cv.error(p + (b.density ? "/density" : "/areal_density"),
                 "mass and inertia are given: a density would not be used (remove one or the other)");
    } else if (!b.inertia) {
      if (!has_shape)
        cv.error(p, "body '" + b.name + "' needs mass and inertia, or a shape with a density to compute them from");
      else if (!b.mass && !b.density && !b.areal_density)
        cv.error(p, "body '" + b.name + "' has a shape but no density, areal_density or mass to compute its mass properties");
      else if (b.density && b.areal_density)
        cv.error(p + "/areal_density", "give density (solids) or areal_density (zero-thickness sheets), not both");
      if (b.center_of_mass_given)
        cv.error(p + "/center_of_mass", "the centre of mass comes from the shape here; give mass and inertia to set it");
    }
    if (c.gravity.enabled && c.gravity.buoyancy && !b.volume && !b.mass_from_shape())
      cv.error(p, "body '" + b.name + "' needs a volume for buoyancy (gravity.enabled with gravity.buoyancy; "
                  "or set gravity.buoyancy: false)");
    c.bodies.push_back(std::move(b));
  }

  // Reference body.
  c.reference.body = root["reference"]["body"];
  if (!body_pointer.count(c.reference.body)) {
    std::vector<std::string> names;
    for (auto& [n, p] : body_pointer) names.push_back(n);
    std::string guess = closest_match(c.reference.body, names);
    cv.error("/reference/body", "no body named '" + c.reference.body + "'" +
                                    (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
  }
  for (std::size_t d = 0; d < 6; ++d) {
    const std::string p = std::string("/reference/dofs/") + dof_names[d];
    const Json& v = cv.at(p);
    ReferenceDof dof;
    if (v.is_string()) {
      dof.mode = v == "free" ? DofMode::free : DofMode::locked;
    } else if (v.contains("held_until")) {
      dof.mode = DofMode::free;
      dof.held_until = cv.number(p + "/held_until");
      if (!(dof.held_until > 0))
        cv.error(p + "/held_until", "expected a time > 0 (s) until which the DOF is held at its initial value");
    } else {
      dof.mode = DofMode::prescribed;
      dof.motion = cv.time_function(p + "/prescribed");
      check_time_law(cv, p + "/prescribed", dof.motion, c.time.end);
    }
    const bool out_of_plane = d == 2 || d == 3 || d == 4;
    if (c.dimension == 2 && out_of_plane && dof.mode != DofMode::locked)
      cv.error(p, std::string("a 2D case moves in the XY plane: ") + dof_names[d] + " must be locked");
    c.reference.dofs[d] = std::move(dof);
  }
  {
    bool free_rotation = false, prescribed_rotation = false;
    for (std::size_t d = 3; d < 6; ++d) {
      free_rotation = free_rotation || c.reference.dofs[d].mode == DofMode::free;
      prescribed_rotation = prescribed_rotation || c.reference.dofs[d].mode == DofMode::prescribed;
    }
    if (free_rotation && prescribed_rotation)
      cv.error("/reference/dofs", "a prescribed rotation beside a free one has no unique meaning: "
                                  "prescribe or lock all of roll, pitch and yaw, or none");
  }
  const std::string ip = "/reference/initial";
  c.reference.position = cv.vec3(ip + "/position");
  c.reference.orientation = cv.vec3(ip + "/orientation");
  c.reference.velocity = cv.vec3(ip + "/velocity");
  c.reference.angular_velocity = cv.vec3(ip + "/angular_velocity");

  // Joints: each body but the reference is the child of exactly one joint; the tree is connected.
  std::map<std::string, std::string> parent_of;
  std::set<std::string> joint_names;
  for (std::size_t i = 0; i < root["joints"].size(); ++i) {
    const std::string p = "/joints/" + std::to_string(i);
    Joint j;
    j.name = cv.at(p + "/name");
    if (!joint_names.insert(j.name).second) {
      cv.error(p + "/name", "a joint named '" + j.name + "' is already defined");
      continue;
    }
    if (body_pointer.count(j.name))  // series.csv names columns by both: NAME.power would be two columns
      cv.error(p + "/name", "'" + j.name + "' is a body's name; a joint needs its own (series.csv names columns by both: " + j.name + ".power would be two)");
    j.parent = cv.at(p + "/parent");
    j.child = cv.at(p + "/child");
    bool ok = true;
    for (const char* end : {"parent", "child"}) {
      const std::string n = cv.at(p + "/" + end);
      if (!body_pointer.count(n)) {
        std::vector<std::string> names;
        for (auto& [bn, bp] : body_pointer) names.push_back(bn);
        const std::string guess = closest_match(n, names);
        cv.error(p + "/" + end, "no body named '" + n + "'" + (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
        ok = false;
      }
    }
    if (ok && j.parent == j.child) {
      cv.error(p + "/child", "a joint cannot connect body '" + j.child + "' to itself");
      ok = false;
    }
    if (ok && j.child == c.reference.body) {
      cv.error(p + "/child", "'" + j.child + "' is the reference body: it has no parent joint");
      ok = false;
    }
    if (ok && parent_of.count(j.child)) {
      cv.error(p + "/child", "body '" + j.child + "' already has a parent joint (a tree gives each body one)");
      ok = false;
    }
    if (ok) parent_of[j.child] = j.parent;
    j.type = cv.at(p + "/type") == "fixed" ? JointType::fixed : JointType::revolute;
    j.origin = cv.vec3(p + "/origin");
    j.axis = cv.vec3(p + "/axis");
    j.child_origin = cv.vec3(p + "/child_origin");
    j.zero_angle = cv.number(p + "/zero_angle");
    const double norm = std::sqrt(j.axis[0] * j.axis[0] + j.axis[1] * j.axis[1] + j.axis[2] * j.axis[2]);
    if (norm < 1e-12) {
      cv.error(p + "/axis", "the axis has zero length");
    } else {
      for (auto& a : j.axis) a /= norm;
      if (c.dimension == 2 && (std::fabs(j.axis[0]) > 1e-12 || std::fabs(j.axis[1]) > 1e-12))
        cv.error(p + "/axis", "in a 2D case every joint turns about z: axis must be [0, 0, 1] or [0, 0, -1]");
    }
    const bool actuated = cv.has(p + "/actuated"), passive = cv.has(p + "/passive");
    if (j.type == JointType::fixed) {
      if (actuated || passive) cv.error(p + "/type", "a fixed joint is neither actuated nor passive");
    } else if (actuated == passive) {
      cv.error(p, "a revolute joint is either actuated (angle: theta(t)) or passive (stiffness, damping)");
    } else if (actuated) {
      j.drive = JointDrive::actuated;
      const std::string q = p + "/actuated";
      if (cv.has(q + "/angle") == cv.has(q + "/midline")) {
        cv.error(q, "an actuated joint has an angle: theta(t), or a midline wave (not both)");
      } else if (cv.has(q + "/angle")) {
        j.angle = cv.time_function(q + "/angle");
        check_time_law(cv, q + "/angle", j.angle, c.time.end);
      } else {
        const std::string m = q + "/midline";
        MidlineDrive d;
        d.length = cv.number(m + "/length"), d.period = cv.number(m + "/period");
        d.segments = cv.at(m + "/segments").get<int>(), d.hinge = cv.at(m + "/hinge").get<int>();
        d.amplitude = cv.number(m + "/amplitude"), d.offset = cv.number(m + "/offset");
        d.wavelength = cv.number(m + "/wavelength"), d.ramp = cv.number(m + "/ramp");
        if (d.hinge >= d.segments)
          cv.error(m + "/hinge", "a body of " + std::to_string(d.segments) + " segments has hinges 1 to " +
                                     std::to_string(d.segments - 1));
        if (d.offset == -1) cv.error(m + "/offset", "-1 makes the envelope (s/l + offset)/(1 + offset) undefined");
        d.fit = cv.at(m + "/fit").get<std::string>() == "arc_length" ? MidlineFit::arc_length : MidlineFit::slope;
        if (d.fit == MidlineFit::arc_length && d.offset != -1) {
          // A link spans (y_(n+1) - y_n) across the body, the mean of dy/ds over it, which is at
          // most amplitude sqrt(e'^2 + (2 pi e / wavelength)^2) with e = (s/l + c)/(1 + c) (largest
          // at the head or the tail, e being linear): below 1, every link reaches.
          const double de = 1 / (1 + d.offset), e = std::max(std::fabs(d.offset), std::fabs(1 + d.offset)) * std::fabs(de);
          const double k = 2 * std::numbers::pi / d.wavelength, slope = std::fabs(d.amplitude) * std::sqrt(de * de + e * e * k * k);
          if (!(slope < 1)) {
            char text[32];
            std::snprintf(text, sizeof text, "%.3g", slope);
            cv.error(m + "/fit", std::string("arc_length needs the wave's slope below 1, and amplitude, offset and wavelength give it up to ") +
                                     text + " (a link could not reach across): lower the amplitude or lengthen the wave");
          }
        }
        j.midline = d;
      }
    } else {
      j.drive = JointDrive::passive;
      const std::string q = p + "/passive";
      j.stiffness = cv.number(q + "/stiffness");
      j.damping = cv.number(q + "/damping");
      j.torque = cv.time_function(q + "/torque");
      check_time_law(cv, q + "/torque", j.torque, c.time.end);
      j.initial_angle = cv.number(q + "/initial_angle");
      j.initial_rate = cv.number(q + "/initial_rate");
    }
    c.joints.push_back(std::move(j));
  }
  // Connectivity: walking up from every body must reach the reference body.
  if (cv.errors.empty()) {
    for (const auto& b : c.bodies) {
      if (b.name == c.reference.body) continue;
      std::string at = b.name;
      std::set<std::string> visited;
      while (at != c.reference.body) {
        if (!visited.insert(at).second) {
          cv.error(body_pointer[b.name], "body '" + b.name + "' is in a loop of joints that does not reach the reference body");
          break;
        }
        auto it = parent_of.find(at);
        if (it == parent_of.end()) {
          cv.error(body_pointer[b.name] + "/name", "body '" + b.name + "' is not connected to the reference body '" +
                                                       c.reference.body + "' by joints");
          break;
        }
        at = it->second;
      }
    }
  }

  // Backend.
  c.backend = root["backend"];
  c.backend_config = root["backends"].contains(c.backend) ? root["backends"][c.backend] : Json::object();

  c.coupling.scheme = root["coupling"]["scheme"];
  c.coupling.implicit_start = root["coupling"]["implicit_start"];
  c.coupling.tolerance = root["coupling"]["tolerance"];
  c.coupling.max_iterations = root["coupling"]["max_iterations"];
  c.coupling.method = root["coupling"]["method"];
  c.coupling.relaxation = root["coupling"]["relaxation"];
  c.coupling.added_mass = root["coupling"]["added_mass"];
  c.output.series_every = root["output"]["series_every"];
  c.output.fields_every = root["output"]["fields_every"];
  c.output.checkpoint_every = root["output"]["checkpoint_every"];
  c.output.surfaces_every = root["output"]["surfaces_every"];

  // Post-processing.
  if (cv.has("/post/propulsors")) {
    c.post.propulsors_given = true;
    const Json& names = cv.at("/post/propulsors");
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string n = names[i].get<std::string>();
      if (!body_pointer.count(n)) {
        std::vector<std::string> known;
        for (auto& [k, p] : body_pointer) known.push_back(k);
        const std::string guess = closest_match(n, known);
        cv.error("/post/propulsors/" + std::to_string(i),
                 "no body named '" + n + "'" + (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
      }
      c.post.propulsors.push_back(n);
    }
  }
  if (cv.has("/post/length")) c.post.length = cv.number("/post/length");
  if (cv.has("/post/amplitude")) c.post.amplitude = cv.number("/post/amplitude");
  if (cv.has("/post/force_tolerance")) c.post.force_tolerance = cv.number("/post/force_tolerance");
  if (cv.has("/post/speed_tolerance")) c.post.speed_tolerance = cv.number("/post/speed_tolerance");
  if (cv.has("/post/current")) c.post.current = cv.vec3("/post/current");
  if (cv.has("/post/tow")) {
    const std::string axis = cv.at("/post/tow").get<std::string>();
    const int k = axis == "x" ? 0 : axis == "y" ? 1 : 2;
    if (c.reference.dofs[k].mode != DofMode::prescribed)
      cv.error("/post/tow", "reference.dofs." + axis + " is " +
                                (c.reference.dofs[k].mode == DofMode::free ? "free" : "locked") +
                                ": a tow is a prescribed translation of the reference body");
    c.post.tow = k;
  }
  throw_if(cv.errors);
}

// Every name a string of node could use as a param: identifiers in its expressions (and, taken
// alike, in its names and descriptions, which can only make the check below accept more).
void identifiers_in(const Json& node, std::set<std::string>& names) {
  if (node.is_string()) {
    static const std::regex identifier("[A-Za-z_][A-Za-z0-9_]*");
    const std::string& text = node.get_ref<const std::string&>();
    for (auto it = std::sregex_iterator(text.begin(), text.end(), identifier); it != std::sregex_iterator(); ++it)
      names.insert(it->str());
  } else if (node.is_structured()) {
    for (const Json& child : node) identifiers_in(child, names);
  }
}

// An override of a param that no value of the case uses, itself or through another param, changes
// nothing: refused where it is written. (A resolved case, such as fishopt's best.yaml, has its
// expressions evaluated and keeps its params for the record: -s params.gain=1 on it ran the old
// values without a word, and a study varying such a param would search a flat objective.)
void check_overridden_params_are_used(const Document& doc, const std::vector<Override>& overrides,
                                      const std::vector<std::string>& created) {
  if (!doc.root.contains("params") || !doc.root["params"].is_object()) return;
  std::set<std::string> used;
  for (auto it = doc.root.begin(); it != doc.root.end(); ++it)
    if (it.key() != "params") identifiers_in(*it, used);
  const Json& params = doc.root["params"];
  // A param used by a used param is used: from the last param up, each may use those above it.
  std::vector<std::string> order;
  for (auto it = params.begin(); it != params.end(); ++it) order.push_back(it.key());
  for (auto k = order.rbegin(); k != order.rend(); ++k)
    if (used.count(*k)) identifiers_in(params[*k], used);
  for (const Override& o : overrides) {
    if (o.key.rfind("params.", 0) != 0) continue;
    const std::string name = o.key.substr(7);
    const std::string pointer = "/params/" + pointer_token(name);
    if (name.find('.') != std::string::npos || !params.contains(name) || used.count(name) ||
        std::find(created.begin(), created.end(), pointer) != created.end())  // refused below as unknown
      continue;
    throw InputError(doc.key_mark(pointer), o.key,
                     "no value of the case uses param '" + name +
                         "', so the override changes nothing (a resolved case, such as fishopt's best.yaml, "
                         "has its expressions evaluated: override the values themselves)");
  }
}

// A body's mesh file named relative to the case file is written absolute into the document, so
// that the resolved case a run folder keeps (case.resolved.yaml, which --resume, fishpost and a
// study's runs read from elsewhere) names the same file.
void absolute_shape_files(Document& doc) {
  if (!doc.root.contains("bodies") || !doc.root["bodies"].is_array()) return;
  const std::filesystem::path folder = std::filesystem::absolute(std::filesystem::path(doc.main_file())).parent_path();
  for (Json& b : doc.root["bodies"]) {
    if (!b.is_object() || !b.contains("shape") || !b["shape"].is_object() || !b["shape"].contains("file")) continue;
    Json& file = b["shape"]["file"];
    if (!file.is_object() || !file.contains("path") || !file["path"].is_string()) continue;
    const std::filesystem::path path = file["path"].get<std::string>();
    if (path.is_relative()) file["path"] = (folder / path).lexically_normal().string();
  }
}

// Keys written that another choice of the case leaves unused or makes moot are told
// (Case::notices), not refused: switching the choice (-s coupling.scheme=explicit on an implicit
// case, a shorter time.end) should not need them removed. A key at its default says nothing either
// way (a resolved case writes them all).
void note_keys_without_effect(Case& c, const json& schema) {
  const auto seconds = [](double t) { return shown(t) + " s"; };
  for (std::size_t d = 0; d < dof_names.size(); ++d)
    if (c.reference.dofs[d].held_until >= c.time.end)
      c.notices.push_back({c.document.value_mark(std::string("/reference/dofs/") + dof_names[d] + "/held_until"),
                           std::string("reference.dofs.") + dof_names[d] + ".held_until",
                           "held until " + seconds(c.reference.dofs[d].held_until) + ", not before time.end (" +
                               seconds(c.time.end) + "): the DOF is held through the whole run"});
  const json& keys = schema["properties"]["coupling"]["properties"];
  if (c.coupling.scheme != "explicit") {
    if (json(c.coupling.implicit_start) != keys["implicit_start"]["default"])
      c.notices.push_back({c.document.key_mark("/coupling/implicit_start"), "coupling.implicit_start",
                           "explicit coupling's key, unused: coupling.scheme is implicit (every step sub-iterated)"});
    return;
  }
  if (c.coupling.implicit_start > 0) return;  // its first steps use the implicit keys
  const std::pair<const char*, json> written[] = {{"tolerance", c.coupling.tolerance},
                                                  {"max_iterations", c.coupling.max_iterations},
                                                  {"method", c.coupling.method},
                                                  {"relaxation", c.coupling.relaxation}};
  for (const auto& [key, value] : written)
    if (value != keys[key]["default"])
      c.notices.push_back({c.document.key_mark(std::string("/coupling/") + key), std::string("coupling.") + key,
                           "implicit coupling's key, unused: coupling.scheme is explicit with coupling.implicit_start: 0 "
                           "(one exchange a step)"});
}

}  // namespace

Case load_case(Document doc, const LoadOptions& options) {
  std::vector<Diagnostic> errors;
  const std::vector<std::string> created = apply_overrides(doc, options.overrides);
  check_overridden_params_are_used(doc, options.overrides, created);
  if (options.backend) {
    doc.root["backend"] = *options.backend;
    doc.set_mark("/backend", {{"<--backend>", 1, 1}, {"<--backend>", 1, 1}, false});
  }
  const ParamTable params = evaluate_params(doc);
  const json schema = case_schema(options);
  const std::string added_section = add_selected_backend_section(doc, options, schema);
  // A section for a refused plugin has no schema to be read by: why the plugin was refused.
  if (doc.root.contains("backends") && doc.root["backends"].is_object())
    for (auto it = doc.root["backends"].begin(); it != doc.root["backends"].end(); ++it)
      if (const auto r = options.refused_backends.find(it.key()); r != options.refused_backends.end())
        errors.push_back({doc.key_mark("/backends/" + pointer_token(it.key())), "backends." + it.key(), r->second});
  throw_if(errors);
  SchemaWalker walker(schema, params, 1.0);
  walker.walk(doc, errors);
  for (const auto& p : created)
    if (!walker.explicit_members().count(p) &&
        std::none_of(errors.begin(), errors.end(), [&](const Diagnostic& d) { return d.key_path == key_path(p); }))
    {
      // Suggest an existing sibling (params.omgea -> omega).
      const std::string parent = p.substr(0, p.rfind('/'));
      const std::string key = key_path("/" + p.substr(p.rfind('/') + 1));
      std::vector<std::string> siblings;
      const Json& node = doc.root.at(Json::json_pointer(parent));
      for (auto it = node.begin(); it != node.end(); ++it)
        if (it.key() != key) siblings.push_back(it.key());
      const std::string guess = closest_match(key, siblings);
      errors.push_back({doc.key_mark(p), key_path(p),
                        "the override names a key that does not exist in the case (an override "
                        "can only add keys the schema defines)" +
                            (guess.empty() ? std::string() : "; did you mean '" + guess + "'?")});
    }
  hint_missing_section(errors, added_section);
  throw_if(errors);
  fill_dimension_defaults(doc);
  validate_document(doc, schema, walker, errors);
  hint_missing_section(errors, added_section);
  throw_if(errors);

  // The backend must be one that was found.
  const std::string backend = doc.root["backend"];
  if (const auto r = options.refused_backends.find(backend); r != options.refused_backends.end())
    throw InputError(doc.value_mark("/backend"), "backend", r->second);
  if (!options.backend_schemas.count(backend)) {
    std::vector<std::string> names;
    for (const auto& [n, s] : options.backend_schemas) names.push_back(n);
    std::string list;
    for (std::size_t i = 0; i < names.size(); ++i) list += (i ? ", " : "") + names[i];
    throw InputError(doc.value_mark("/backend"), "backend",
                     "unknown backend '" + backend + "'; available: " + (list.empty() ? "(none found)" : list));
  }
  absolute_shape_files(doc);
  Case c;
  c.document = std::move(doc);
  c.source = c.document.main_file();
  convert(c, params);
  note_keys_without_effect(c, schema);
  return c;
}

Case load_case(const std::filesystem::path& file, const LoadOptions& options) {
  return load_case(load_yaml_document(file), options);
}

// ---------------------------------------------------------------------------------------------

namespace {

std::string number_text(double v) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, end);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

bool scalar_list(const Json& v) {
  return v.is_array() && std::all_of(v.begin(), v.end(), [](const Json& x) { return x.is_primitive(); });
}

void emit(YAML::Emitter& out, const Json& v) {
  if (v.is_object()) {
    if (v.empty()) {
      out << YAML::Flow << YAML::BeginMap << YAML::EndMap;
      return;
    }
    out << YAML::BeginMap;
    for (auto it = v.begin(); it != v.end(); ++it) {
      out << YAML::Key << it.key() << YAML::Value;
      emit(out, it.value());
    }
    out << YAML::EndMap;
  } else if (v.is_array()) {
    if (scalar_list(v)) out << YAML::Flow;
    out << YAML::BeginSeq;
    for (const auto& x : v) emit(out, x);
    out << YAML::EndSeq;
  } else if (v.is_string()) {
    out << YAML::DoubleQuoted << v.get<std::string>();
  } else if (v.is_boolean()) {
    out << (v.get<bool>() ? "true" : "false");
  } else if (v.is_number_integer()) {
    out << v.get<std::int64_t>();
  } else if (v.is_number()) {
    out << number_text(v.get<double>());
  } else {
    out << YAML::Null;
  }
}

}  // namespace

std::string to_yaml(const Json& value) {
  YAML::Emitter out;
  out.SetIndent(2);
  emit(out, value);
  return std::string(out.c_str()) + "\n";
}

std::string resolved_yaml(const Case& c) {
  return "# Resolved case (includes merged, overrides applied, defaults filled in) from " +
         c.source.string() + "\n" + to_yaml(c.document.root);
}

}  // namespace fish::cases
