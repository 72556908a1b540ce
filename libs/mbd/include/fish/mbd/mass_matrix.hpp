// A second, independent formulation of the same dynamics, for verification and for coupling
// schemes that need the whole-system matrices: body Jacobians from homogeneous transforms, the
// joint-space mass matrix M(theta) = sum_j J_j^T M_j J_j and the bias from the virtual-power form
// of Newton-Euler, sum_j J_j^T (M_j (J_j nu_dot + J_j_dot nu) + beta_j - F_j) = (f_0, tau).
// O(n^2) to O(n^3); the recursive algorithm (dynamics.hpp) is what runs.
#pragma once

#include <Eigen/Core>

#include "fish/mbd/data.hpp"

namespace fish::mbd {

// Generalised velocities nu = (eta_0, thetadot of each revolute joint in body order).
struct JointSpace {
  Eigen::MatrixXd mass;   // (6 + n) x (6 + n)
  Eigen::VectorXd bias;   // velocity products, gravity and external loads: M nu_dot + bias = Q
  std::vector<int> body;  // body index of generalised coordinate 6 + i
};
// At (state, t); loads are data.external (body frames), gravity from the model. Uses data only
// for its inputs (external, added_mass).
JointSpace joint_space(const Model& model, const Data& data, const State& state, double t);

struct ReferenceSolution {
  Vec6 reference_acceleration = Vec6::Zero();  // eta_0 dot
  Eigen::VectorXd angular_acceleration;        // per body (joint to the parent)
  Eigen::VectorXd torque;                      // per body: actuated = computed, passive = applied
};
// Solves the hybrid problem (actuated thetaddot and passive tau known; the reference body's
// constrained DOFs as in hybrid_dynamics) from the joint-space matrices.
ReferenceSolution solve_joint_space(const Model& model, const Data& data, const State& state, double t);

}  // namespace fish::mbd
