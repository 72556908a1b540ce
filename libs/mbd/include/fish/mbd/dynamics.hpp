// The hybrid recursive Newton-Euler algorithm of thesis Sec. 3.3.3 and 3.4 (after Khalil and
// Porez et al. 2014): O(n) in the number of bodies, any mix of actuated and passive joints, the
// reference body free, locked or prescribed DOF by DOF.
#pragma once

#include "fish/mbd/data.hpp"

namespace fish::mbd {

// Joint values at t: actuated from their laws, passive from the state (first part of the 1st
// forward recursion), then placements, poses, twists and bias accelerations (eqs. 3.13-3.16,
// 3.25, 3.27, 3.31). Fills data.placement, pose, twist, bias_acceleration, angle, rate.
void forward_kinematics(const Model& model, Data& data, const State& state, double t);

// Everything: forward kinematics, inertias and bias forces (3.17-3.19), the backward recursion
// (3.20-3.22), the reference-body acceleration on its free DOFs (3.23), and the second forward
// recursion (3.26, 3.28, 3.29): accelerations of every body, passive joint accelerations and
// actuated joint torques. data.external and data.added_mass are inputs.
void hybrid_dynamics(const Model& model, Data& data, const State& state, double t);

// The wrench of gravity and buoyancy on each body (body frame, at its origin); zero when the
// model has no gravity.
Vec6 gravity_wrench(const Model& model, const Data& data, int body);

// The reference-body state of the locked and prescribed DOFs at t: position components, the
// orientation when all rotations are constrained, and the earth-frame velocity components.
void enforce_reference_motion(const Model& model, State& state, double t);

// Totals over the system, earth frame (after forward_kinematics).
struct Momentum {
  Vec3 linear = Vec3::Zero();   // kg m/s
  Vec3 angular = Vec3::Zero();  // about the earth origin, kg m^2/s
};
Momentum momentum(const Model& model, const Data& data);
double kinetic_energy(const Model& model, const Data& data);   // J
double spring_energy(const Model& model, const Data& data);    // 1/2 K theta^2 of passive joints
double total_mass(const Model& model);
Vec3 center_of_mass(const Model& model, const Data& data);     // earth frame
// The power of data.reference_constraint, the wrench that holds the reference body's locked and
// prescribed DOFs (after hybrid_dynamics): what the drive of a prescribed motion puts into the
// system, per earth axis of the translation (the constraint's force component times the velocity
// component) and for the rotation (its moment about the origin dotted with the angular velocity).
// Zero where the DOFs are free or locked (a locked DOF does not move, a free one feels no such
// wrench). With the joints' torque x rate and the loads' power the total makes up the rate of
// change of the kinetic energy (mbd_dynamics_test).
struct ReferencePower {
  Vec3 translation = Vec3::Zero();  // x, y, z, W
  double rotation = 0;              // W
  double total() const { return translation.sum() + rotation; }
};
ReferencePower reference_power(const Model& model, const Data& data);
// The earth-frame twist of a body: velocity of its origin and angular velocity.
Vec6 earth_twist(const Data& data, int body);
// A wrench given in the earth frame (moment about the body origin) in the body frame.
Vec6 earth_to_body_wrench(const Data& data, int body, const Vec3& force, const Vec3& moment);

}  // namespace fish::mbd
