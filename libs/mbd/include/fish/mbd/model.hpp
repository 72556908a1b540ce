// The multibody model (thesis Sec. 3.3.1, Fig. 3.4): a tree of bodies hanging from one reference
// body B0, each connected to its parent by one virtual joint H_j. A Model is built once (build_model)
// and never changes; everything computed per step lives in Data (data.hpp).
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "fish/mbd/spatial.hpp"

namespace fish::mbd {

// theta, thetadot, thetaddot of a joint (or a reference DOF) at one time.
struct Motion {
  double value = 0, rate = 0, acceleration = 0;
};
using MotionLaw = std::function<Motion(double t)>;
using ScalarLaw = std::function<double(double t)>;

enum class JointKind { revolute, fixed };
// b_j of eq. 3.11: actuated (theta(t) imposed) or passive (tau imposed, eq. 3.12).
enum class Drive { actuated, passive };

struct Joint {
  std::string name;
  JointKind kind = JointKind::revolute;
  Drive drive = Drive::actuated;
  // ^P T_C(theta) = before * rot(z, theta) * after: `before` places the joint frame (its z axis is
  // the hinge axis) in the parent frame; `after` places the child frame in the rotated joint frame.
  // Khalil's form (eq. 3.13-3.14) is before = rot(x, alpha) trans(x, d) rot(z, q) trans(z, r), after = 1.
  Placement before, after;
  Vec6 axis = Vec6::Zero();   // A of eqs. 3.25-3.29: the unit joint twist in the child frame
  MotionLaw motion;           // actuated: theta(t) and its derivatives
  double stiffness = 0;       // passive: K of eq. 3.12, N m/rad
  double damping = 0;         // passive: R of eq. 3.12, N m s/rad
  ScalarLaw torque;           // passive: a prescribed torque added to eq. 3.12 (may be empty)
  double initial_angle = 0;   // passive
  double initial_rate = 0;    // passive
};

struct Body {
  std::string name;
  int parent = -1;                 // index of the parent body; -1 for the reference body B0
  std::vector<int> children;
  double mass = 0;                 // kg (2D: kg per metre of depth)
  Vec3 center_of_mass = Vec3::Zero();       // body frame
  Mat3 inertia = Mat3::Zero();              // about the centre of mass, body frame
  Mat6 spatial_inertia = Mat6::Zero();      // M_j of eq. 3.19, at the body-frame origin
  double volume = 0;                        // displaced volume for buoyancy (2D: area), m^3
  Vec3 center_of_buoyancy = Vec3::Zero();   // body frame
  bool deforming = false;          // its surface deforms; its mass properties are the rest shape's
  Joint joint;                     // the joint to the parent (unused for B0)
};

enum class DofMode { free, locked, prescribed };

// The reference body's six degrees of freedom: earth-frame x, y, z of its origin and roll, pitch,
// yaw (R = Rz(yaw) Ry(pitch) Rx(roll)). A locked DOF keeps its initial value. A free DOF with
// held_until > 0 is locked while t <= held_until and free after (a swimmer held while its stroke
// ramps in, thesis Sec. 4.1.2: "only the body shape is modified" in the first period).
struct ReferenceDof {
  DofMode mode = DofMode::free;
  MotionLaw motion;       // prescribed
  double held_until = 0;  // free: locked up to and including this time, s (0: never)
  DofMode mode_at(double t) const {
    return mode == DofMode::free && held_until > 0 && t <= held_until ? DofMode::locked : mode;
  }
};

struct Reference {
  std::array<ReferenceDof, 6> dofs;
  Vec3 position = Vec3::Zero();          // initial, earth frame
  Vec3 orientation = Vec3::Zero();       // initial roll, pitch, yaw
  Vec3 velocity = Vec3::Zero();          // initial, earth frame (velocity of the B0 origin)
  Vec3 angular_velocity = Vec3::Zero();  // initial, earth frame
};

struct Model {
  std::vector<Body> bodies;     // topological order: bodies[0] is B0, parents come first
  Reference reference;
  Vec3 gravity = Vec3::Zero();  // earth frame, m/s^2; zero = no gravity and no buoyancy
  double fluid_density = 0;     // for buoyancy
  int dimension = 3;

  int size() const { return static_cast<int>(bodies.size()); }
  int body_index(const std::string& name) const;  // -1 when absent
  bool rotation_prescribed(double t) const;        // all three rotations locked or prescribed at t
};

// What build_model takes: bodies in any order, each naming its parent (empty for B0).
struct BodySpec {
  std::string name, parent;
  double mass = 0;
  Vec3 center_of_mass = Vec3::Zero();
  Mat3 inertia = Mat3::Zero();
  double volume = 0;
  Vec3 center_of_buoyancy = Vec3::Zero();
  bool deforming = false;
  Joint joint;  // ignored for B0
};

struct ModelSpec {
  std::vector<BodySpec> bodies;
  Reference reference;
  Vec3 gravity = Vec3::Zero();
  double fluid_density = 0;
  int dimension = 3;
};

// Orders the tree (parents first, B0 = the body without parent), computes the joint axes and the
// spatial inertias, and checks it: one root, no cycles, positive mass, inertia positive
// semi-definite, laws present. Throws std::invalid_argument naming the body or joint.
Model build_model(const ModelSpec& spec);

// The user-facing joint form: the joint point at `origin` in the parent frame and at `child_origin`
// in the child frame, rotation about `axis` (parent frame), the child frame turned by zero_angle
// about the axis at theta = 0. Fills joint.before and joint.after.
void set_axis_placement(Joint& joint, const Vec3& origin, const Vec3& axis, const Vec3& child_origin,
                        double zero_angle);
// Khalil's modified Denavit-Hartenberg parameters (eq. 3.13): child frame = joint frame.
void set_khalil_placement(Joint& joint, double alpha, double d, double q, double r);

// ^P T_C(theta) of eq. 3.14.
Placement joint_placement(const Joint& joint, double angle);

}  // namespace fish::mbd
