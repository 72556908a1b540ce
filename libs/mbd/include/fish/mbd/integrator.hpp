// Time integration of the free state (eqs. 3.24 and 3.33): classical fourth-order Runge-Kutta.
#pragma once

#include <functional>

#include "fish/mbd/dynamics.hpp"

namespace fish::mbd {

// The time derivative of the free state at (state, t), from hybrid_dynamics.
struct StateRate {
  Vec3 position = Vec3::Zero();       // earth-frame velocity of the B0 origin
  Eigen::Vector4d orientation = Eigen::Vector4d::Zero();  // quaternion rate (w, x, y, z)
  Vec6 twist = Vec6::Zero();          // eta_0 dot
  Eigen::VectorXd angle, rate;        // passive joints; zero elsewhere
};
StateRate state_rate(const Model& model, Data& data, const State& state, double t);

// Called before each stage of a step to set data.external (and data.added_mass) for the stage's
// state and time; without it the loads in data are held over the step.
using LoadFunction = std::function<void(const Model&, Data&, const State&, double t)>;

// Called after each stage's hybrid_dynamics with the stage's share of the step, dt times its RK4
// weight (dt/6, dt/3, dt/3, dt/6): the sum of weight times a quantity of the stages is that
// quantity's integral over the step, as the step itself integrates it (the impulse of a load
// that depends on the stages' accelerations, say).
using StageObserver = std::function<void(const Model&, const Data&, double weight)>;

// One RK4 step from t to t + dt. The quaternion is renormalised, and locked and prescribed
// reference DOFs are set from their laws, at every stage and at the end. Four evaluations of
// hybrid_dynamics; data is left holding the last stage's, so call hybrid_dynamics at
// (state, t + dt) for outputs (torques, accelerations, poses) of the new state.
void rk4_step(const Model& model, Data& data, State& state, double t, double dt,
              const LoadFunction& loads = {}, const StageObserver& observe = {});

}  // namespace fish::mbd
