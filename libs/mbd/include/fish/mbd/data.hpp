// Per-step quantities of the multibody algorithms, apart from the immutable Model.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "fish/mbd/model.hpp"

namespace fish::mbd {

// The free state R of eq. 3.32: reference-body position and orientation (earth frame), its twist
// eta_0 in its own frame (eq. 3.24), and the joint angles and rates. Entries of actuated joints
// and of B0 (index 0) are not integrated: the laws give them.
struct State {
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();
  Vec6 twist = Vec6::Zero();
  Eigen::VectorXd angle, rate;  // one per body, joint to the parent
};

// The state at t = 0 from the model's initial conditions (reference motion laws applied).
State initial_state(const Model& model);

struct Data {
  explicit Data(const Model& model);

  // Inputs, one per body, in the body frame at the body origin.
  std::vector<Vec6> external;     // F_ext of eq. 3.17 (e.g. the hydrodynamic wrench)
  std::vector<Mat6> added_mass;   // optional added-mass estimate; zero by default

  // First forward recursion.
  std::vector<Placement> placement;   // ^i T_j(theta): body in its parent
  std::vector<Placement> pose;        // ^e T_j, eq. 3.31
  std::vector<Vec6> twist;            // eta_j, eq. 3.25
  std::vector<Vec6> bias_acceleration;  // zeta_j, eq. 3.27
  std::vector<Mat6> inertia;          // M_j (+ added mass), eq. 3.19
  std::vector<Vec6> bias_force;       // beta_j - F_ext,j - gravity, eqs. 3.17-3.18
  // Backward recursion.
  std::vector<Mat6> articulated_inertia;  // M*_j, eqs. 3.20-3.22
  std::vector<Vec6> articulated_force;    // beta*_j
  std::vector<Vec6> inertia_axis;         // M*_j A (passive joints)
  std::vector<double> axis_inertia;       // A^T M*_j A
  std::vector<double> axis_force;         // tau_j - A^T beta*_j
  // Second forward recursion.
  std::vector<Vec6> acceleration;     // eta_j dot, eq. 3.26
  Eigen::VectorXd angle, rate, angular_acceleration, torque;  // per joint (index = child body)
  Vec6 reference_constraint = Vec6::Zero();  // wrench on B0 (its frame) that enforces locked and
                                             // prescribed DOFs: M*_0 eta_0 dot + beta*_0
  double time = 0;
};

// Throws std::invalid_argument when data or state were not made for this model.
void check_sizes(const Model& model, const Data& data);
void check_sizes(const Model& model, const State& state);

}  // namespace fish::mbd
