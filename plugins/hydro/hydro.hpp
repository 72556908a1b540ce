// The hydro backend's pieces: a body's motion in the earth frame, the loads a model returns, and
// the three models. Every model computes its reactive (added-mass) force as minus the rate of
// change of the fluid impulse it carries, (P(t + dt) - P(t)) / dt between the accepted state and
// the trial: over a periodic motion these telescope to a zero mean exactly, and a body at rest
// (relative to the current) carries none. Velocities are relative to the uniform current.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fish/backend.h"

namespace fish::hydro {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// A body's motion as the backend gets it, with the velocity relative to the current.
struct Motion {
  Mat3 R = Mat3::Identity();    // body to earth
  Vec3 origin = Vec3::Zero();   // earth
  Vec3 velocity = Vec3::Zero(); // of the body origin, minus the current
  Vec3 omega = Vec3::Zero();
  const double* vertices = nullptr;    // deforming bodies: earth positions ...
  const double* vertex_velocities = nullptr;  // ... and velocities (not yet minus the current)
  Vec3 current = Vec3::Zero();
  Vec3 at(const Vec3& r_earth) const { return velocity + omega.cross(r_earth); }  // relative velocity at origin + r
};

Motion motion_of(const fish_body_motion& m, const Vec3& current);

struct Coefficients {
  double drag = -1;  // unset: the model's own default
  double friction = 0.01, angular_drag = 1.0, blade_scale = 1.0;
  bool added_mass = true;
  double rotational_chord = 0;  // blade: rotational circulation with this chord (0: off) ...
  double pitch_axis = 0.25;     // ... about this pitch axis (fraction of the chord from the leading edge)
};

// Force and moment about the body origin, earth frame; optional point forces for output.
struct Load {
  Vec3 force = Vec3::Zero(), moment = Vec3::Zero();
  double power = 0;              // the body's power into the fluid, -sum f.V (V relative to the current)
  double deformation_power = 0;  // the part through its deformation, -sum f.(V - V_rigid)
  void add(const Vec3& f, const Vec3& r_earth) { force += f, moment += r_earth.cross(f); }
  Load& operator+=(const Load& o) {
    force += o.force, moment += o.moment, power += o.power, deformation_power += o.deformation_power;
    return *this;
  }
};

struct PointForce {
  Vec3 position, force;
};

// The body's rest mesh (body frame) and mass properties, from the backend's model.
struct BodyGeometry {
  std::string name;
  int dimension = 3;
  double mass = 0;
  Vec3 center_of_mass = Vec3::Zero();
  Mat3 inertia = Mat3::Zero();          // about the centre of mass, body axes
  std::vector<Vec3> vertices;           // body frame
  std::vector<std::vector<int>> elements;  // triangles (3D) or segments (2D)
  bool deforming = false;
  bool tail = false;                    // no body is attached to it
};

// A body's model: the impulse state it keeps, its loads, its added-mass estimate.
class Model {
 public:
  virtual ~Model() = default;
  virtual const char* name() const = 0;
  // Loads for the trial motion; dt = 0: no reactive force (the initial state), impulse recorded.
  virtual Load solve(const Motion& m, double dt, std::vector<PointForce>* points) = 0;
  virtual void accept() = 0;
  // 6x6 added mass at the body origin, body frame, (force, moment) x (linear, angular).
  virtual Mat6 added_mass() const = 0;
  // The accepted impulse state, for checkpoints (exact doubles).
  virtual std::vector<double> state() const = 0;
  virtual void set_state(const std::vector<double>& s) = 0;
};

// A model whose state is one impulse vector per element (strip or panel), earth frame.
class ElementImpulses : public Model {
 public:
  void accept() override { impulse_ = trial_; }
  std::vector<double> state() const override {
    std::vector<double> s;
    for (const Vec3& p : impulse_) s.insert(s.end(), {p.x(), p.y(), p.z()});
    return s;
  }
  void set_state(const std::vector<double>& s) override {
    if (s.size() != 3 * impulse_.size()) throw std::invalid_argument(std::string(name()) + " state: wrong length");
    for (std::size_t i = 0; i < impulse_.size(); ++i) impulse_[i] = Vec3(s[3 * i], s[3 * i + 1], s[3 * i + 2]);
    trial_ = impulse_;
  }

 protected:
  void resize(std::size_t n) { impulse_.assign(n, Vec3::Zero()), trial_ = impulse_; }
  std::vector<Vec3> impulse_, trial_;  // accepted, trial
};

// Ellipsoid (3D) or ellipse (2D) of the body's mass properties. Throws std::invalid_argument for
// a body whose inertia is not that of a solid.
std::unique_ptr<Model> make_ellipsoid(const BodyGeometry& g, double rho, const Coefficients& c);
// Strips along the body's x axis (3D).
std::unique_ptr<Model> make_slender(const BodyGeometry& g, double rho, const Coefficients& c, int stations);
// Panels of the body's mesh (3D triangles, 2D segments).
std::unique_ptr<Model> make_blade(const BodyGeometry& g, double rho, const Coefficients& c);

// The model a body gets from its shape when the case leaves it to "auto".
std::string automatic_model(const BodyGeometry& g);

// The 6x6 of a point added mass M (3x3, earth-free: body axes) at body position r: linear-first
// spatial transform to the body origin.
Mat6 shifted(const Mat3& M, const Vec3& r);

}  // namespace fish::hydro
