#include "fish/mbd/data.hpp"

#include <stdexcept>
#include <string>

#include "fish/mbd/dynamics.hpp"

namespace fish::mbd {

Data::Data(const Model& model) {
  const std::size_t n = model.bodies.size();
  external.assign(n, Vec6::Zero());
  added_mass.assign(n, Mat6::Zero());
  placement.assign(n, Placement{});
  pose.assign(n, Placement{});
  twist.assign(n, Vec6::Zero());
  bias_acceleration.assign(n, Vec6::Zero());
  inertia.assign(n, Mat6::Zero());
  bias_force.assign(n, Vec6::Zero());
  articulated_inertia.assign(n, Mat6::Zero());
  articulated_force.assign(n, Vec6::Zero());
  inertia_axis.assign(n, Vec6::Zero());
  axis_inertia.assign(n, 0.0);
  axis_force.assign(n, 0.0);
  acceleration.assign(n, Vec6::Zero());
  angle = rate = angular_acceleration = torque = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
}

void check_sizes(const Model& model, const Data& data) {
  const std::size_t n = model.bodies.size();
  if (data.external.size() != n || data.added_mass.size() != n || data.twist.size() != n ||
      data.angle.size() != static_cast<Eigen::Index>(n))
    throw std::invalid_argument("mbd: Data was made for a model of " + std::to_string(data.twist.size()) +
                                " bodies, this one has " + std::to_string(n));
}

void check_sizes(const Model& model, const State& state) {
  const auto n = static_cast<Eigen::Index>(model.bodies.size());
  if (state.angle.size() != n || state.rate.size() != n)
    throw std::invalid_argument("mbd: State was made for a model of " + std::to_string(state.angle.size()) +
                                " bodies, this one has " + std::to_string(n));
}

State initial_state(const Model& model) {
  State s;
  const auto n = static_cast<Eigen::Index>(model.bodies.size());
  s.angle = s.rate = Eigen::VectorXd::Zero(n);
  for (int k = 1; k < model.size(); ++k) {
    const Joint& j = model.bodies[k].joint;
    if (j.kind == JointKind::revolute && j.drive == Drive::passive) {
      s.angle[k] = j.initial_angle;
      s.rate[k] = j.initial_rate;
    }
  }
  const Reference& r = model.reference;
  s.position = r.position;
  s.orientation = Quat(rpy_rotation(r.orientation));
  const Mat3 Rt = s.orientation.toRotationMatrix().transpose();
  s.twist = stack(Rt * r.velocity, Rt * r.angular_velocity);
  enforce_reference_motion(model, s, 0.0);
  return s;
}

}  // namespace fish::mbd
