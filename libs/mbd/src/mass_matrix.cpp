#include "fish/mbd/mass_matrix.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "fish/mbd/dynamics.hpp"

namespace fish::mbd {

namespace {

using Mat4 = Eigen::Matrix4d;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

Mat4 homogeneous(const Placement& p) {
  Mat4 T = Mat4::Identity();
  T.topLeftCorner<3, 3>() = p.rotation;
  T.topRightCorner<3, 1>() = p.translation;
  return T;
}

Mat4 rot_z(double a) {
  Mat4 T = Mat4::Identity();
  T(0, 0) = std::cos(a), T(0, 1) = -std::sin(a), T(1, 0) = std::sin(a), T(1, 1) = std::cos(a);
  return T;
}

// The adjoint of ^B T_A, mapping a twist (linear first) at A in A's axes to B: [[R, p^ R], [0, R]].
Mat6 adjoint(const Mat4& T) {
  const Mat3 R = T.topLeftCorner<3, 3>();
  const Vec3 p = T.topRightCorner<3, 1>();
  Mat3 P;
  P << 0, -p.z(), p.y(), p.z(), 0, -p.x(), -p.y(), p.x(), 0;
  Mat6 A = Mat6::Zero();
  A.topLeftCorner<3, 3>() = R;
  A.topRightCorner<3, 3>() = P * R;
  A.bottomRightCorner<3, 3>() = R;
  return A;
}

struct Coordinates {
  std::vector<int> body;    // body of generalised coordinate 6 + i
  std::vector<int> column;  // per body: its coordinate, or -1
};

Coordinates coordinates(const Model& model) {
  Coordinates c;
  c.column.assign(model.bodies.size(), -1);
  for (int k = 1; k < model.size(); ++k)
    if (model.bodies[k].joint.kind == JointKind::revolute) {
      c.column[k] = 6 + static_cast<int>(c.body.size());
      c.body.push_back(k);
    }
  return c;
}

// Body Jacobians J_j (eta_j = J_j nu) at the joint angles q, from products of 4x4 transforms.
std::vector<Jacobian> jacobians(const Model& model, const Coordinates& c, const Eigen::VectorXd& q) {
  const int n = model.size(), dof = 6 + static_cast<int>(c.body.size());
  std::vector<Mat4> base_to_body(n), base_to_joint(n);  // ^0 T_j and ^0 T_J'(j) (rotated joint frame)
  base_to_body[0] = Mat4::Identity();
  for (int k = 1; k < n; ++k) {
    const Joint& j = model.bodies[k].joint;
    const Mat4 Tp = base_to_body[model.bodies[k].parent];
    base_to_joint[k] = Tp * homogeneous(j.before) * (j.kind == JointKind::revolute ? rot_z(q[k]) : Mat4::Identity());
    base_to_body[k] = base_to_joint[k] * homogeneous(j.after);
  }
  Vec6 ez = Vec6::Zero();
  ez[5] = 1;
  std::vector<Jacobian> J(n, Jacobian::Zero(6, dof));
  for (int k = 0; k < n; ++k) {
    const Mat4 body_from_base = base_to_body[k].inverse();
    J[k].leftCols<6>() = adjoint(body_from_base);
    for (int a = k; a > 0; a = model.bodies[a].parent)
      if (c.column[a] >= 0) J[k].col(c.column[a]) = adjoint(body_from_base * base_to_joint[a]) * ez;
  }
  return J;
}

Eigen::VectorXd joint_angles(const Model& model, const State& state, double t) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.size());
  for (int k = 1; k < model.size(); ++k) {
    const Joint& j = model.bodies[k].joint;
    if (j.kind == JointKind::revolute) q[k] = j.drive == Drive::actuated ? j.motion(t).value : state.angle[k];
  }
  return q;
}

Eigen::VectorXd joint_rates(const Model& model, const Coordinates& c, const State& state, double t) {
  Eigen::VectorXd nu(6 + c.body.size());
  nu.head<6>() = state.twist;
  for (std::size_t i = 0; i < c.body.size(); ++i) {
    const Joint& j = model.bodies[c.body[i]].joint;
    nu[6 + static_cast<Eigen::Index>(i)] = j.drive == Drive::actuated ? j.motion(t).rate : state.rate[c.body[i]];
  }
  return nu;
}

}  // namespace

JointSpace joint_space(const Model& model, const Data& data, const State& state, double t) {
  check_sizes(model, data);
  check_sizes(model, state);
  const Coordinates c = coordinates(model);
  const Eigen::VectorXd q = joint_angles(model, state, t);
  const Eigen::VectorXd nu = joint_rates(model, c, state, t);
  const int dof = static_cast<int>(nu.size());
  const std::vector<Jacobian> J = jacobians(model, c, q);

  // J_dot nu = d/ds J(q + s qdot) nu at s = 0, by the fourth-order central difference
  // (f(-2h) - 8 f(-h) + 8 f(h) - f(2h)) / 12h; h = 1e-3 / max|qdot| keeps the angle steps at
  // 1e-3 rad: truncation ~ h^4 f^(5) ~ 1e-12, round-off ~ 1e-16 / 1e-3.
  Eigen::VectorXd qdot = Eigen::VectorXd::Zero(model.size());
  for (std::size_t i = 0; i < c.body.size(); ++i) qdot[c.body[i]] = nu[6 + static_cast<Eigen::Index>(i)];
  const double speed = qdot.cwiseAbs().maxCoeff();
  std::vector<Vec6> Jdot_nu(model.size(), Vec6::Zero());
  if (speed > 0) {
    const double h = 1e-3 / speed;
    const auto Jm2 = jacobians(model, c, q - 2 * h * qdot), Jm1 = jacobians(model, c, q - h * qdot);
    const auto Jp1 = jacobians(model, c, q + h * qdot), Jp2 = jacobians(model, c, q + 2 * h * qdot);
    for (int k = 0; k < model.size(); ++k)
      Jdot_nu[k] = (Jm2[k] - 8 * Jm1[k] + 8 * Jp1[k] - Jp2[k]) * nu / (12 * h);
  }

  // Gravity needs the body orientations in the earth frame: R_j = R_0 * (rotation of ^0 T_j).
  Data poses(model);
  poses.added_mass = data.added_mass;
  forward_kinematics(model, poses, state, t);

  JointSpace js;
  js.body = c.body;
  js.mass = Eigen::MatrixXd::Zero(dof, dof);
  js.bias = Eigen::VectorXd::Zero(dof);
  for (int k = 0; k < model.size(); ++k) {
    const Mat6& Mb = model.bodies[k].spatial_inertia;
    const Mat6 M = Mb + data.added_mass[k];
    const Vec6 eta = J[k] * nu;
    const Vec3 w = angular(eta), v = linear(eta);
    const Vec6 h = Mb * eta;
    // eta x* (M eta), written out: (w x h_lin, w x h_ang + v x h_lin).
    Vec6 beta;
    beta << w.cross(linear(h)), w.cross(angular(h)) + v.cross(linear(h));
    js.mass += J[k].transpose() * M * J[k];
    js.bias += J[k].transpose() * (M * Jdot_nu[k] + beta - data.external[k] - gravity_wrench(model, poses, k));
  }
  return js;
}

ReferenceSolution solve_joint_space(const Model& model, const Data& data, const State& state, double t) {
  const JointSpace js = joint_space(model, data, state, t);
  const int dof = static_cast<int>(js.mass.rows());
  const int n = model.size();

  // The reference body: earth-frame acceleration components e = B a0 + h (see dynamics.cpp); the
  // free components are unknowns, the others are known.
  Data poses(model);
  forward_kinematics(model, poses, state, t);
  const Mat3 R = poses.pose[0].rotation;
  Mat6 Bt = Mat6::Zero();
  Bt.topLeftCorner<3, 3>() = R.transpose();
  Bt.bottomRightCorner<3, 3>() = R.transpose();
  Vec6 h = Vec6::Zero();
  h.head<3>() = R * angular(state.twist).cross(linear(state.twist));
  // Known earth accelerations from the laws: a finite-difference-free route, the same laws.
  Vec6 e_known = Vec6::Zero();
  const auto& dofs = model.reference.dofs;
  {
    // The constrained earth acceleration: differentiate the earth velocity the laws impose.
    // For translations it is the law's acceleration; for constrained rotations use the
    // enforcement at t +- dt, 4th-order central differences: with dt = 2e-4 s and rates below
    // 10 rad/s the truncation is ~ dt^4 w^5 / 30 ~ 1e-12, round-off ~ 1e-16 / dt ~ 1e-12.
    const double dt = 2e-4;
    auto earth_velocity = [&](double ts) {
      State s = state;
      enforce_reference_motion(model, s, ts);
      const Mat3 Rs = s.orientation.toRotationMatrix();
      return stack(Rs * linear(s.twist), Rs * angular(s.twist));
    };
    const Vec6 de = (earth_velocity(t - 2 * dt) - 8 * earth_velocity(t - dt) + 8 * earth_velocity(t + dt) -
                     earth_velocity(t + 2 * dt)) / (12 * dt);
    for (int k = 0; k < 6; ++k)
      if (dofs[k].mode_at(t) != DofMode::free) e_known[k] = k < 3 && dofs[k].mode_at(t) == DofMode::prescribed
                                                          ? dofs[k].motion(t).acceleration
                                                          : de[k];
  }

  // nu_dot = known + P x; x = (free earth accelerations, passive thetaddot).
  std::vector<int> unknown_joint;
  Eigen::VectorXd known = Eigen::VectorXd::Zero(dof);
  known.head<6>() = Bt * (e_known - h);
  for (int i = 0; i < dof - 6; ++i) {
    const Joint& j = model.bodies[js.body[i]].joint;
    if (j.drive == Drive::actuated) known[6 + i] = j.motion(t).acceleration;
    else unknown_joint.push_back(i);
  }
  int free_count = 0;
  for (int k = 0; k < 6; ++k) free_count += dofs[k].mode_at(t) == DofMode::free;
  const int m = free_count + static_cast<int>(unknown_joint.size());
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(dof, m);
  for (int k = 0, f = 0; k < 6; ++k)
    if (dofs[k].mode_at(t) == DofMode::free) {
      // Free earth component k changes a0 by B^T e_k; the free rows of h stay in known via -h.
      P.block<6, 1>(0, f++) = Bt.col(k);
    }
  for (std::size_t i = 0; i < unknown_joint.size(); ++i) P(6 + unknown_joint[i], free_count + static_cast<int>(i)) = 1;
  Eigen::VectorXd Q = Eigen::VectorXd::Zero(dof);
  for (int u : unknown_joint) {
    const Joint& j = model.bodies[js.body[u]].joint;
    const int k = js.body[u];
    Q[6 + u] = -j.damping * state.rate[k] - j.stiffness * state.angle[k] + (j.torque ? j.torque(t) : 0.0);
  }
  Eigen::VectorXd nu_dot = known;
  if (m > 0) {
    const Eigen::MatrixXd A = P.transpose() * js.mass * P;
    const Eigen::VectorXd b = P.transpose() * (Q - js.bias - js.mass * known);
    nu_dot += P * A.ldlt().solve(b);
  }
  const Eigen::VectorXd generalized_force = js.mass * nu_dot + js.bias;

  ReferenceSolution out;
  out.reference_acceleration = nu_dot.head<6>();
  out.angular_acceleration = out.torque = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < dof - 6; ++i) {
    out.angular_acceleration[js.body[i]] = nu_dot[6 + i];
    out.torque[js.body[i]] = generalized_force[6 + i];
  }
  return out;
}

}  // namespace fish::mbd
