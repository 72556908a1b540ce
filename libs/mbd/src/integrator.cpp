#include "fish/mbd/integrator.hpp"

namespace fish::mbd {

namespace {

bool integrated(const Joint& j) { return j.kind == JointKind::revolute && j.drive == Drive::passive; }

State advance(const Model& model, const State& s, const StateRate& r, double h) {
  State out = s;
  out.position += h * r.position;
  Eigen::Vector4d q(s.orientation.w(), s.orientation.x(), s.orientation.y(), s.orientation.z());
  q += h * r.orientation;
  out.orientation = Quat(q[0], q[1], q[2], q[3]).normalized();
  out.twist += h * r.twist;
  for (int k = 1; k < model.size(); ++k)
    if (integrated(model.bodies[k].joint)) {
      out.angle[k] += h * r.angle[k];
      out.rate[k] += h * r.rate[k];
    }
  return out;
}

}  // namespace

StateRate state_rate(const Model& model, Data& data, const State& state, double t) {
  hybrid_dynamics(model, data, state, t);
  StateRate r;
  const Mat3& R = data.pose[0].rotation;
  r.position = R * linear(state.twist);
  // q dot = 1/2 q (0, Omega), Omega in the body frame.
  const Quat q = state.orientation.normalized();
  const Quat w(0, state.twist[3], state.twist[4], state.twist[5]);
  const Quat qd = q * w;
  r.orientation = 0.5 * Eigen::Vector4d(qd.w(), qd.x(), qd.y(), qd.z());
  r.twist = data.acceleration[0];
  const auto n = static_cast<Eigen::Index>(model.size());
  r.angle = r.rate = Eigen::VectorXd::Zero(n);
  for (int k = 1; k < model.size(); ++k)
    if (integrated(model.bodies[k].joint)) {
      r.angle[k] = state.rate[k];
      r.rate[k] = data.angular_acceleration[k];
    }
  return r;
}

void rk4_step(const Model& model, Data& data, State& state, double t, double dt, const LoadFunction& loads,
              const StageObserver& observe) {
  check_sizes(model, data);
  check_sizes(model, state);
  // Eq. 3.33: R(t + dt) = R(t) + dt/6 (k1 + 2 k2 + 2 k3 + k4).
  auto rate_at = [&](State s, double ts, double weight) {
    enforce_reference_motion(model, s, ts);
    if (loads) {
      forward_kinematics(model, data, s, ts);
      loads(model, data, s, ts);
    }
    StateRate r = state_rate(model, data, s, ts);
    if (observe) observe(model, data, weight * dt);
    return r;
  };
  enforce_reference_motion(model, state, t);
  const StateRate k1 = rate_at(state, t, 1.0 / 6);
  const StateRate k2 = rate_at(advance(model, state, k1, dt / 2), t + dt / 2, 1.0 / 3);
  const StateRate k3 = rate_at(advance(model, state, k2, dt / 2), t + dt / 2, 1.0 / 3);
  const StateRate k4 = rate_at(advance(model, state, k3, dt), t + dt, 1.0 / 6);
  StateRate sum = k1;
  sum.position += 2 * k2.position + 2 * k3.position + k4.position;
  sum.orientation += 2 * k2.orientation + 2 * k3.orientation + k4.orientation;
  sum.twist += 2 * k2.twist + 2 * k3.twist + k4.twist;
  sum.angle += 2 * k2.angle + 2 * k3.angle + k4.angle;
  sum.rate += 2 * k2.rate + 2 * k3.rate + k4.rate;
  state = advance(model, state, sum, dt / 6);
  enforce_reference_motion(model, state, t + dt);
}

}  // namespace fish::mbd
