#include "fish/mbd/dynamics.hpp"

#include <Eigen/Cholesky>

namespace fish::mbd {

namespace {

bool passive(const Joint& j) { return j.kind == JointKind::revolute && j.drive == Drive::passive; }

// The locked or prescribed value of reference DOF k at t (locked: the initial value).
Motion reference_dof(const Model& model, int k, double t) {
  const ReferenceDof& dof = model.reference.dofs[k];
  if (dof.mode_at(t) == DofMode::prescribed) return dof.motion(t);
  const Reference& r = model.reference;
  return {k < 3 ? r.position[k] : r.orientation[k - 3], 0, 0};
}

// Orientation, earth-frame angular velocity and acceleration of B0 when all three rotations are
// locked or prescribed: R = Rz(yaw) Ry(pitch) Rx(roll), each rate about the axis of the frame it
// turns, omega = yawdot z + pitchdot (Rz y) + rolldot (Rz Ry x).
struct RotationMotion {
  Mat3 rotation;
  Vec3 velocity, acceleration;
};
RotationMotion reference_rotation(const Model& model, double t) {
  const Motion roll = reference_dof(model, 3, t), pitch = reference_dof(model, 4, t),
               yaw = reference_dof(model, 5, t);
  const Mat3 Rz = axis_rotation(Vec3::UnitZ(), yaw.value);
  const Mat3 Rzy = Rz * axis_rotation(Vec3::UnitY(), pitch.value);
  const Vec3 ez = Vec3::UnitZ(), ey = Rz * Vec3::UnitY(), ex = Rzy * Vec3::UnitX();
  const Vec3 w1 = yaw.rate * ez;         // angular velocity of the frame Rz
  const Vec3 w2 = w1 + pitch.rate * ey;  // of the frame Rz Ry
  RotationMotion m;
  m.rotation = Rzy * axis_rotation(Vec3::UnitX(), roll.value);
  m.velocity = w2 + roll.rate * ex;
  m.acceleration = yaw.acceleration * ez + pitch.acceleration * ey + pitch.rate * w1.cross(ey) +
                   roll.acceleration * ex + roll.rate * w2.cross(ex);
  return m;
}

// Eq. 3.23, restricted to the free DOFs. The constrained DOFs fix components of the earth-frame
// acceleration e = (d/dt v_e, d/dt omega_e) of B0, where v_e = R V and omega_e = R Omega, so
// e = B a0 + h with B = diag(R, R), h = (R (Omega x V), 0). Writing a0 = B^T (e - h), the free
// components z of e follow from the free rows of M*_0 a0 + beta*_0 = f_constraint being zero.
// With every DOF free this is a0 = -(M*_0)^-1 beta*_0, eq. 3.23 itself.
Vec6 reference_acceleration(const Model& model, const Data& data, double t) {
  const Mat3& R = data.pose[0].rotation;
  const Vec6& eta = data.twist[0];
  Vec6 h = Vec6::Zero();
  h.head<3>() = R * angular(eta).cross(linear(eta));
  Vec6 target = Vec6::Zero();
  const auto& dofs = model.reference.dofs;
  for (int k = 0; k < 3; ++k)
    if (dofs[k].mode_at(t) == DofMode::prescribed) target[k] = dofs[k].motion(t).acceleration;
  if (model.rotation_prescribed(t)) target.tail<3>() = reference_rotation(model, t).acceleration;
  Mat6 Bt = Mat6::Zero();
  Bt.topLeftCorner<3, 3>() = R.transpose();
  Bt.bottomRightCorner<3, 3>() = R.transpose();

  int free_count = 0;
  for (int k = 0; k < 6; ++k) free_count += dofs[k].mode_at(t) == DofMode::free;
  Vec6 constrained = -h;  // e - h with the free components of e set to zero
  using Reduced = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;  // no heap
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6> N(6, free_count);
  for (int k = 0, f = 0; k < 6; ++k) {
    if (dofs[k].mode_at(t) == DofMode::free) N.col(f++) = Bt.col(k);
    else constrained[k] += target[k];
  }
  const Vec6 particular = Bt * constrained;
  if (free_count == 0) return particular;
  const Mat6& M = data.articulated_inertia[0];
  const Reduced reduced = N.transpose() * M * N;
  const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> rhs = -(N.transpose() * (M * particular + data.articulated_force[0]));
  return particular + N * Eigen::LDLT<Reduced>(reduced).solve(rhs);
}

}  // namespace

void forward_kinematics(const Model& model, Data& data, const State& state, double t) {
  check_sizes(model, data);
  check_sizes(model, state);
  data.time = t;
  data.placement[0] = Placement{};
  data.pose[0] = {state.orientation.normalized().toRotationMatrix(), state.position};
  data.twist[0] = state.twist;
  data.bias_acceleration[0].setZero();
  for (int k = 1; k < model.size(); ++k) {
    const Body& body = model.bodies[k];
    const Joint& j = body.joint;
    double q = 0, qd = 0, qdd = 0;
    if (j.kind == JointKind::revolute) {
      if (j.drive == Drive::actuated) {
        const Motion m = j.motion(t);
        q = m.value, qd = m.rate, qdd = m.acceleration;
      } else {
        q = state.angle[k], qd = state.rate[k];
      }
    }
    data.angle[k] = q, data.rate[k] = qd, data.angular_acceleration[k] = qdd;
    data.placement[k] = joint_placement(j, q);                                // eq. 3.14
    data.pose[k] = data.pose[body.parent] * data.placement[k];                // eq. 3.31
    const Vec6 joint_twist = j.axis * qd;
    data.twist[k] = motion_to_child(data.placement[k], data.twist[body.parent]) + joint_twist;  // eq. 3.25
    // Eq. 3.27 in the standard spatial form zeta_j = eta_j x (A thetadot) (Porez et al. 2014a;
    // Featherstone's c_j): the thesis's component form is this product for A = (0, 0, 0, 0, 0, 1).
    data.bias_acceleration[k] = cross_motion(data.twist[k], joint_twist);
  }
}

Vec6 gravity_wrench(const Model& model, const Data& data, int k) {
  if (model.gravity.isZero()) return Vec6::Zero();
  const Body& b = model.bodies[k];
  const Vec3 g = data.pose[k].rotation.transpose() * model.gravity;
  const Vec3 weight = b.mass * g, buoyancy = -model.fluid_density * b.volume * g;
  return stack(weight + buoyancy, b.center_of_mass.cross(weight) + b.center_of_buoyancy.cross(buoyancy));
}

void hybrid_dynamics(const Model& model, Data& data, const State& state, double t) {
  forward_kinematics(model, data, state, t);
  const int n = model.size();
  for (int k = 0; k < n; ++k) {
    const Mat6& M = model.bodies[k].spatial_inertia;
    const Vec6& eta = data.twist[k];
    data.inertia[k].noalias() = M + data.added_mass[k];
    // Eqs. 3.17-3.18: beta*_j = beta_j - F_ext,j with beta_j = eta_j x* (M_j eta_j); gravity and
    // buoyancy count as external. Added mass enters the inertia only (its velocity terms, if any,
    // are the backend's to include in F_ext).
    data.bias_force[k] = cross_force(eta, M * eta) - data.external[k] - gravity_wrench(model, data, k);
    data.articulated_inertia[k] = data.inertia[k];
    data.articulated_force[k] = data.bias_force[k];
  }

  // Backward recursion, terminal bodies first.
  for (int k = n - 1; k >= 1; --k) {
    const Joint& j = model.bodies[k].joint;
    const Mat6& Ms = data.articulated_inertia[k];
    const Vec6& bs = data.articulated_force[k];
    const Vec6& zeta = data.bias_acceleration[k];
    Mat6 inertia_up;
    Vec6 force_up;
    if (passive(j)) {
      // Eqs. 3.21-3.22, with tau_j from eq. 3.12 plus the prescribed torque.
      const double tau = -j.damping * data.rate[k] - j.stiffness * data.angle[k] + (j.torque ? j.torque(t) : 0.0);
      const Vec6 U = Ms * j.axis;
      const double D = j.axis.dot(U);
      const double u = tau - j.axis.dot(bs);
      data.torque[k] = tau;
      data.inertia_axis[k] = U;
      data.axis_inertia[k] = D;
      data.axis_force[k] = u;
      inertia_up = Ms - U * U.transpose() / D;  // kappa, eq. 3.22
      force_up = bs + inertia_up * zeta + U * (u / D);
    } else {
      // Eq. 3.20 (a fixed joint is an actuated one that never moves).
      inertia_up = Ms;
      force_up = bs + Ms * (zeta + j.axis * data.angular_acceleration[k]);
    }
    const int i = model.bodies[k].parent;
    data.articulated_inertia[i] += inertia_to_parent(data.placement[k], inertia_up);
    data.articulated_force[i] += force_to_parent(data.placement[k], force_up);
  }

  data.acceleration[0] = reference_acceleration(model, data, t);
  data.reference_constraint = data.articulated_inertia[0] * data.acceleration[0] + data.articulated_force[0];

  // Second forward recursion.
  for (int k = 1; k < n; ++k) {
    const Joint& j = model.bodies[k].joint;
    const Vec6 a = motion_to_child(data.placement[k], data.acceleration[model.bodies[k].parent]) +
                   data.bias_acceleration[k];
    if (passive(j)) {
      // Eq. 3.29.
      data.angular_acceleration[k] = (data.axis_force[k] - data.inertia_axis[k].dot(a)) / data.axis_inertia[k];
      data.acceleration[k] = a + j.axis * data.angular_acceleration[k];  // eq. 3.26
    } else {
      data.acceleration[k] = a + j.axis * data.angular_acceleration[k];  // eq. 3.26
      // Eq. 3.28, tau_j = A^T (M*_j eta_j dot + beta*_j). The thesis prints M*_j (Ad eta_i dot);
      // the body's own acceleration eta_j dot (with zeta_j and A thetaddot) is the standard form.
      data.torque[k] = j.kind == JointKind::fixed
                           ? 0.0
                           : j.axis.dot(data.articulated_inertia[k] * data.acceleration[k] + data.articulated_force[k]);
    }
  }
}

void enforce_reference_motion(const Model& model, State& state, double t) {
  const auto& dofs = model.reference.dofs;
  Mat3 R = state.orientation.normalized().toRotationMatrix();
  Vec3 v = R * linear(state.twist), w = R * angular(state.twist);
  for (int k = 0; k < 3; ++k)
    if (dofs[k].mode_at(t) != DofMode::free) {
      const Motion m = reference_dof(model, k, t);
      state.position[k] = m.value;
      v[k] = m.rate;
    }
  if (model.rotation_prescribed(t)) {
    const RotationMotion m = reference_rotation(model, t);
    R = m.rotation;
    state.orientation = Quat(R);
    w = m.velocity;
  } else {
    for (int k = 3; k < 6; ++k)
      if (dofs[k].mode_at(t) == DofMode::locked) w[k - 3] = 0;
  }
  state.twist = stack(R.transpose() * v, R.transpose() * w);
}

Momentum momentum(const Model& model, const Data& data) {
  Momentum total;
  for (int k = 0; k < model.size(); ++k) {
    const Vec6 h = model.bodies[k].spatial_inertia * data.twist[k];
    const Placement& T = data.pose[k];
    const Vec3 l = T.rotation * linear(h);
    total.linear += l;
    total.angular += T.rotation * angular(h) + T.translation.cross(l);
  }
  return total;
}

double kinetic_energy(const Model& model, const Data& data) {
  double e = 0;
  for (int k = 0; k < model.size(); ++k) e += 0.5 * data.twist[k].dot(model.bodies[k].spatial_inertia * data.twist[k]);
  return e;
}

double spring_energy(const Model& model, const Data& data) {
  double e = 0;
  for (int k = 1; k < model.size(); ++k)
    if (passive(model.bodies[k].joint)) e += 0.5 * model.bodies[k].joint.stiffness * data.angle[k] * data.angle[k];
  return e;
}

double total_mass(const Model& model) {
  double m = 0;
  for (const Body& b : model.bodies) m += b.mass;
  return m;
}

Vec3 center_of_mass(const Model& model, const Data& data) {
  Vec3 c = Vec3::Zero();
  for (int k = 0; k < model.size(); ++k) c += model.bodies[k].mass * data.pose[k].apply(model.bodies[k].center_of_mass);
  return c / total_mass(model);
}

ReferencePower reference_power(const Model& model, const Data& data) {
  check_sizes(model, data);
  // Both in B0's frame, (linear, angular); to the earth frame to split the translation by axis.
  const Mat3& R = data.pose[0].rotation;
  const Vec3 force = R * linear(data.reference_constraint), moment = R * angular(data.reference_constraint);
  const Vec6 v = earth_twist(data, 0);
  ReferencePower p;
  p.translation = force.cwiseProduct(linear(v));
  p.rotation = moment.dot(angular(v));
  return p;
}

Vec6 earth_twist(const Data& data, int k) {
  const Mat3& R = data.pose[k].rotation;
  return stack(R * linear(data.twist[k]), R * angular(data.twist[k]));
}

Vec6 earth_to_body_wrench(const Data& data, int k, const Vec3& force, const Vec3& moment) {
  const Mat3& R = data.pose[k].rotation;
  return stack(R.transpose() * force, R.transpose() * moment);
}

}  // namespace fish::mbd
