#include "fish/mbd/model.hpp"

#include <cmath>
#include <map>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace fish::mbd {

int Model::body_index(const std::string& name) const {
  for (int i = 0; i < size(); ++i)
    if (bodies[i].name == name) return i;
  return -1;
}

bool Model::rotation_prescribed(double t) const {
  for (int k = 3; k < 6; ++k)
    if (reference.dofs[k].mode_at(t) == DofMode::free) return false;
  return true;
}

void set_axis_placement(Joint& joint, const Vec3& origin, const Vec3& axis, const Vec3& child_origin,
                        double zero_angle) {
  // ^P T_C(theta) = trans(origin) rot(axis, zero + theta) trans(-child_origin), written as
  // before * rot(z, theta) * after with a joint frame whose z axis is the hinge axis.
  const Mat3 align = align_z_with(axis);
  joint.before.rotation = align * rotation_z(zero_angle).rotation;
  joint.before.translation = origin;
  joint.after.rotation = align.transpose();
  joint.after.translation = -(align.transpose() * child_origin);
}

void set_khalil_placement(Joint& joint, double alpha, double d, double q, double r) {
  // Eq. 3.13: rot(x, alpha) trans(x, d) rot(z, q) trans(z, r); theta adds to q (eq. 3.14), and
  // rot(z, q + theta) trans(z, r) = rot(z, q) trans(z, r) rot(z, theta).
  joint.before = rotation_x(alpha) * translation({d, 0, 0}) * rotation_z(q) * translation({0, 0, r});
  joint.after = Placement::identity();
}

Placement joint_placement(const Joint& joint, double angle) {
  if (joint.kind == JointKind::fixed) return joint.before * joint.after;
  return joint.before * rotation_z(angle) * joint.after;
}

namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument(what); }

// The unit twist of rotation about the joint frame's z axis, seen in the child frame:
// A = (R_a^T (z x p_a), R_a^T z) for the placement (R_a, p_a) of the child in the rotated joint frame.
Vec6 joint_axis(const Joint& j) {
  if (j.kind == JointKind::fixed) return Vec6::Zero();
  const Mat3 Rt = j.after.rotation.transpose();
  return stack(Rt * Vec3::UnitZ().cross(j.after.translation), Rt * Vec3::UnitZ());
}

void check_body(const BodySpec& b) {
  if (!(b.mass > 0) || !std::isfinite(b.mass)) fail("body " + b.name + ": mass must be positive");
  if (!b.inertia.allFinite() || !b.center_of_mass.allFinite()) fail("body " + b.name + ": mass properties are not finite");
  if ((b.inertia - b.inertia.transpose()).norm() > 1e-12 * (1 + b.inertia.norm()))
    fail("body " + b.name + ": inertia tensor is not symmetric");
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(b.inertia);
  if (eig.eigenvalues().minCoeff() < -1e-12 * (1 + b.inertia.norm()))
    fail("body " + b.name + ": inertia tensor is not positive semi-definite");
}

void check_joint(const BodySpec& b) {
  const Joint& j = b.joint;
  const std::string where = "joint " + (j.name.empty() ? "to " + b.name : j.name);
  if (j.kind == JointKind::fixed) return;
  if (j.drive == Drive::actuated && !j.motion) fail(where + ": an actuated joint needs an angle law");
  if (j.drive == Drive::passive && (!(j.stiffness >= 0) || !(j.damping >= 0)))
    fail(where + ": stiffness and damping must be >= 0");
}

}  // namespace

Model build_model(const ModelSpec& spec) {
  if (spec.bodies.empty()) fail("the model has no bodies");
  std::map<std::string, int> index;
  int root = -1;
  for (int i = 0; i < static_cast<int>(spec.bodies.size()); ++i) {
    const BodySpec& b = spec.bodies[i];
    if (!index.emplace(b.name, i).second) fail("body " + b.name + " is defined twice");
    if (b.parent.empty()) {
      if (root >= 0) fail("bodies " + spec.bodies[root].name + " and " + b.name + " both have no parent: one reference body only");
      root = i;
    }
  }
  if (root < 0) fail("no reference body: every body has a parent (the tree has a cycle)");
  for (const BodySpec& b : spec.bodies)
    if (!b.parent.empty() && !index.count(b.parent)) fail("body " + b.name + ": parent " + b.parent + " is not a body");

  // Breadth-first from the root: parents before children.
  std::vector<int> order{root};
  std::vector<int> new_index(spec.bodies.size(), -1);
  new_index[root] = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::string& name = spec.bodies[order[k]].name;
    for (int i = 0; i < static_cast<int>(spec.bodies.size()); ++i)
      if (spec.bodies[i].parent == name) {
        new_index[i] = static_cast<int>(order.size());
        order.push_back(i);
      }
  }
  if (order.size() != spec.bodies.size()) {
    for (std::size_t i = 0; i < spec.bodies.size(); ++i)
      if (new_index[i] < 0) fail("body " + spec.bodies[i].name + " is on a cycle, not in the tree of the reference body");
  }

  Model model;
  model.reference = spec.reference;
  model.gravity = spec.gravity;
  model.fluid_density = spec.fluid_density;
  model.dimension = spec.dimension;
  for (int old : order) {
    const BodySpec& b = spec.bodies[old];
    check_body(b);
    Body body;
    body.name = b.name;
    body.parent = b.parent.empty() ? -1 : new_index[index.at(b.parent)];
    body.mass = b.mass;
    body.center_of_mass = b.center_of_mass;
    body.inertia = b.inertia;
    body.spatial_inertia = spatial_inertia(b.mass, b.center_of_mass, b.inertia);
    body.volume = b.volume;
    body.center_of_buoyancy = b.center_of_buoyancy;
    body.deforming = b.deforming;
    if (body.parent >= 0) {
      check_joint(b);
      body.joint = b.joint;
      body.joint.axis = joint_axis(b.joint);
    }
    model.bodies.push_back(std::move(body));
  }
  for (int k = 1; k < model.size(); ++k) model.bodies[model.bodies[k].parent].children.push_back(k);

  const auto& dofs = model.reference.dofs;
  for (int k = 0; k < 6; ++k)
    if (dofs[k].mode == DofMode::prescribed && !dofs[k].motion)
      fail("reference DOF " + std::to_string(k) + " is prescribed without a law");
  for (int k = 0; k < 6; ++k)
    if (dofs[k].held_until != 0 && (dofs[k].mode != DofMode::free || !(dofs[k].held_until > 0)))
      fail("reference DOF " + std::to_string(k) + ": only a free DOF can be held, until a time > 0");
  bool any_free = false, any_prescribed = false;
  for (int k = 3; k < 6; ++k) {
    any_free = any_free || dofs[k].mode == DofMode::free;
    any_prescribed = any_prescribed || dofs[k].mode == DofMode::prescribed;
  }
  if (any_free && any_prescribed)
    fail("reference rotations: prescribe or lock all three, or leave the prescribed ones free "
         "(a prescribed angle beside a free rotation has no unique meaning)");
  return model;
}

}  // namespace fish::mbd
