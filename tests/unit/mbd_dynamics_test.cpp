// The hybrid recursive algorithm (libs/mbd/src/dynamics.cpp) against an independent joint-space
// formulation, conservation laws and analytic solutions. Each tolerance is written beside its test.
#include "fish/mbd/dynamics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fish/mbd/integrator.hpp"
#include "fish/mbd/mass_matrix.hpp"
#include "mbd_random_model.hpp"

namespace fish::mbd {
namespace {

using testing::Mix;
using testing::random_tree;
using testing::RandomTree;

double relative(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double scale = b.norm();
  return scale > 0 ? (a - b).norm() / scale : (a - b).norm();
}

// A random state: base twist, passive angles and rates, loads and added mass.
void randomize(const Model& model, Data& data, State& state, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  state.position = Vec3(u(rng), u(rng), u(rng));
  state.orientation = Quat(Eigen::AngleAxisd(3 * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized()));
  for (int i = 0; i < 6; ++i) state.twist[i] = u(rng);
  for (int k = 1; k < model.size(); ++k) state.angle[k] = u(rng), state.rate[k] = 2 * u(rng);
  for (int k = 0; k < model.size(); ++k) {
    for (int i = 0; i < 6; ++i) data.external[k][i] = u(rng);
    Mat6 A = Mat6::Random();
    data.added_mass[k] = 0.1 * A * A.transpose();
  }
}

struct JointSpaceCase {
  int bodies;
  bool gravity;
  int reference;  // 0 free, 1 some locked, 2 all prescribed, 3 translations prescribed + rotations free
};

void set_reference(ModelSpec& spec, int kind) {
  auto sine = [](double a, double w, double p) {
    return [=](double t) {
      return Motion{a * std::sin(w * t + p), a * w * std::cos(w * t + p), -a * w * w * std::sin(w * t + p)};
    };
  };
  auto& dofs = spec.reference.dofs;
  if (kind == 1) dofs[2].mode = dofs[3].mode = dofs[4].mode = DofMode::locked;
  if (kind == 2)
    for (int k = 0; k < 6; ++k) dofs[k] = {DofMode::prescribed, sine(0.3 + 0.1 * k, 1.0 + k, 0.2 * k)};
  if (kind == 3)
    for (int k = 0; k < 3; ++k) dofs[k] = {DofMode::prescribed, sine(0.5, 2.0 + k, 0.1)};
  spec.reference.orientation = Vec3(0.1, -0.2, 0.3);
}

// A random tree with the reference kind of set_reference (and, with gravity, gravity and buoyancy)
// in a random state with random loads and added mass, its dynamics evaluated at t = 0.7.
struct Evaluated {
  ModelSpec spec;
  Model model;
  Data data;
  State state;
};
Evaluated evaluated_random_tree(int bodies, bool gravity, int reference, unsigned seed) {
  RandomTree o;
  o.bodies = bodies;
  o.seed = seed;
  ModelSpec spec = random_tree(o);
  set_reference(spec, reference);
  if (gravity) {
    spec.gravity = Vec3(0.3, -1.0, -9.81);
    spec.fluid_density = 1000;
    for (auto& b : spec.bodies) b.volume = 0.5 * b.mass / 1000, b.center_of_buoyancy = Vec3(0.1, 0, 0);
  }
  Model model = build_model(spec);
  Data data(model);
  State state = initial_state(model);
  randomize(model, data, state, seed);
  enforce_reference_motion(model, state, 0.7);
  hybrid_dynamics(model, data, state, 0.7);
  return {std::move(spec), std::move(model), std::move(data), std::move(state)};
}

// The recursive O(n) algorithm and the joint-space formulation M nu_dot + bias = Q agree on the
// reference-body acceleration, passive joint accelerations and actuated torques to 1e-9 relative
// (issue 4). The joint-space side differentiates J by 4th-order central differences with 1e-3 rad
// steps (error ~1e-12) and, for constrained rotations, the earth velocity likewise, so 1e-9 has a
// margin of about 100 over its own error.
TEST(MbdDynamics, RecursiveMatchesJointSpaceOnRandomTrees) {
  int count = 0;
  double worst = 0;
  for (int bodies : {2, 3, 5, 8, 13, 20})
    for (bool gravity : {false, true})
      for (int reference : {0, 1, 2, 3}) {
        const unsigned seed = static_cast<unsigned>(100 * bodies + 10 * gravity + reference);
        const Evaluated e = evaluated_random_tree(bodies, gravity, reference, seed);
        const Model& model = e.model;
        const Data& data = e.data;
        const State& state = e.state;
        const ReferenceSolution ref = solve_joint_space(model, data, state, 0.7);
        SCOPED_TRACE("bodies " + std::to_string(bodies) + " gravity " + std::to_string(gravity) +
                     " reference " + std::to_string(reference));
        worst = std::max(worst, relative(data.acceleration[0], ref.reference_acceleration));
        EXPECT_LE(relative(data.acceleration[0], ref.reference_acceleration), 1e-9);
        Eigen::VectorXd passive_rec = Eigen::VectorXd::Zero(model.size()), passive_ref = passive_rec;
        Eigen::VectorXd torque_rec = passive_rec, torque_ref = passive_rec;
        for (int k = 1; k < model.size(); ++k) {
          const Joint& j = model.bodies[k].joint;
          if (j.kind != JointKind::revolute) continue;
          if (j.drive == Drive::passive) passive_rec[k] = data.angular_acceleration[k], passive_ref[k] = ref.angular_acceleration[k];
          else torque_rec[k] = data.torque[k], torque_ref[k] = ref.torque[k];
        }
        EXPECT_LE(relative(passive_rec, passive_ref), 1e-9);
        EXPECT_LE(relative(torque_rec, torque_ref), 1e-9);
        worst = std::max({worst, relative(passive_rec, passive_ref), relative(torque_rec, torque_ref)});
        ++count;
      }
  EXPECT_EQ(count, 48);
  std::printf("recursive vs joint-space: worst relative difference %.2e\n", worst);
}

// The power balance (work-energy theorem) at an instant: the rate of change of the kinetic energy,
// sum_k eta_k . (M_k + M_a,k) eta_k dot (the gyroscopic terms do no work), equals the loads' and
// gravity's power, sum_k eta_k . (F_ext,k + G_k), plus the joints' torque x rate plus
// reference_power, the drive of B0's prescribed DOFs (per earth axis of the translation and for the
// rotation: a free or locked DOF's share zero). On random trees with random states, loads
// and added mass: every reference kind of the joint-space test (free, some locked, all prescribed,
// translations prescribed), with and without gravity. reference_power must be zero where no DOF
// is prescribed. Tolerance 1e-10 of the largest term: the recursion's round-off on terms of order
// 10 (measured 2026-12-24: 2e-15).
TEST(MbdDynamics, TheReferenceDrivesPowerClosesTheEnergyBalance) {
  int count = 0;
  double worst = 0;
  for (int bodies : {1, 2, 5, 13})
    for (bool gravity : {false, true})
      for (int reference : {0, 1, 2, 3}) {
        const Evaluated e = evaluated_random_tree(bodies, gravity, reference, static_cast<unsigned>(7 + 100 * bodies + 10 * gravity + reference));
        const Model& model = e.model;
        const Data& data = e.data;
        const ModelSpec& spec = e.spec;
        double kinetic_rate = 0, loads = 0, joints = 0, largest = 0;
        for (int k = 0; k < model.size(); ++k) {
          const Vec6& eta = data.twist[k];
          const double inertial = eta.dot(data.inertia[k] * data.acceleration[k]);
          const double load = eta.dot(data.external[k] + gravity_wrench(model, data, k));
          kinetic_rate += inertial, loads += load;
          largest = std::max({largest, std::abs(inertial), std::abs(load)});
          if (k > 0 && model.bodies[k].joint.kind == JointKind::revolute) {
            joints += data.torque[k] * data.rate[k];
            largest = std::max(largest, std::abs(data.torque[k] * data.rate[k]));
          }
        }
        const ReferencePower split = reference_power(model, data);
        const double drive = split.total();
        SCOPED_TRACE("bodies " + std::to_string(bodies) + " gravity " + std::to_string(gravity) + " reference " +
                     std::to_string(reference));
        const double miss = std::abs(kinetic_rate - (loads + joints + drive));
        worst = std::max(worst, miss / largest);
        EXPECT_LE(miss, 1e-10 * largest) << "dKE/dt " << kinetic_rate << ", loads " << loads << ", joints " << joints
                                         << ", drive " << drive;
        if (reference == 0 || reference == 1) {
          EXPECT_LE(std::abs(drive), 1e-10 * largest);
        } else {
          EXPECT_GT(std::abs(drive), 1e-3 * largest);  // the drive does work: the check above is not empty
        }
        // Per part: a free or locked DOF's share is zero (kind 3: translations prescribed, rotations
        // free), and every prescribed one's part of it.
        for (int a = 0; a < 3; ++a)
          if (spec.reference.dofs[a].mode != DofMode::prescribed) {
            EXPECT_LE(std::abs(split.translation[a]), 1e-10 * largest);
          }
        if (reference != 2) {
          EXPECT_LE(std::abs(split.rotation), 1e-10 * largest);
        } else {
          EXPECT_GT(std::abs(split.rotation), 1e-3 * largest);
        }
        ++count;
      }
  EXPECT_EQ(count, 32);
  std::printf("power balance: worst miss %.2e of the largest term\n", worst);
}

// Free-floating trees with actuated joints, at rest at t = 0, no loads: the total linear and angular
// momentum stay zero and the centre of mass stays put (issue 4: <= 1e-9 relative to sum m|v| over
// 1,000 steps; the scale is its largest value over the run, since it is zero at the start). dt = 1e-3 s against joint frequencies below 6 rad/s: the RK4 error is ~1e-12.
TEST(MbdDynamics, FreeTreeConservesZeroMomentumAndCentreOfMass) {
  for (int bodies : {2, 4, 7, 12, 20}) {
    RandomTree o;
    o.bodies = bodies;
    o.mix = Mix::actuated;
    o.at_rest = true;
    o.seed = static_cast<unsigned>(bodies);
    const Model model = build_model(random_tree(o));
    Data data(model);
    State state = initial_state(model);
    forward_kinematics(model, data, state, 0);
    const Vec3 c0 = center_of_mass(model, data);
    double worst_linear = 0, worst_angular = 0, worst_com = 0, max_linear = 0, max_angular = 0;
    const double dt = 1e-3;
    for (int n = 0; n < 1000; ++n) {
      rk4_step(model, data, state, n * dt, dt);
      hybrid_dynamics(model, data, state, (n + 1) * dt);
      const Momentum p = momentum(model, data);
      double scale_linear = 0, scale_angular = 0;
      for (int k = 0; k < model.size(); ++k) {
        const Vec6 h = model.bodies[k].spatial_inertia * data.twist[k];
        const Vec3 l = data.pose[k].rotation * linear(h);
        scale_linear += l.norm();
        scale_angular += (data.pose[k].rotation * angular(h) + data.pose[k].translation.cross(l)).norm();
      }
      worst_linear = std::max(worst_linear, p.linear.norm());
      worst_angular = std::max(worst_angular, p.angular.norm());
      max_linear = std::max(max_linear, scale_linear);
      max_angular = std::max(max_angular, scale_angular);
      worst_com = std::max(worst_com, (center_of_mass(model, data) - c0).norm());
    }
    SCOPED_TRACE("bodies " + std::to_string(bodies));
    std::printf("bodies %d: |L| %.2e of %.2e, |H| %.2e of %.2e, com %.2e\n", bodies, worst_linear, max_linear, worst_angular, max_angular, worst_com);
    EXPECT_LE(worst_linear, 1e-9 * max_linear);
    EXPECT_LE(worst_angular, 1e-9 * max_angular);
    EXPECT_LE(worst_com, 1e-9);  // bodies are O(1 m) apart
  }
}

double total_energy(const Model& model, Data& data, const State& state, double t) {
  forward_kinematics(model, data, state, t);
  return kinetic_energy(model, data) + spring_energy(model, data);
}

// Passive undamped chains conserve energy: drift <= 1e-7 relative over 10^4 RK4 steps (issue 4),
// at dt = 1e-3 s, about 1/1000 of the fastest natural period of these chains.
TEST(MbdDynamics, PassiveUndampedChainConservesEnergy) {
  for (int bodies : {2, 5, 10}) {
    RandomTree o;
    o.bodies = bodies;
    o.mix = Mix::passive;
    o.damping = false;
    o.fixed_joints = false;
    o.seed = static_cast<unsigned>(40 + bodies);
    ModelSpec spec = random_tree(o);
    for (int k = 1; k < bodies; ++k) spec.bodies[k].parent = spec.bodies[k - 1].name;  // a chain
    const Model model = build_model(spec);
    Data data(model);
    State state = initial_state(model);
    const double e0 = total_energy(model, data, state, 0);
    double worst = 0;
    for (int n = 0; n < 10000; ++n) {
      rk4_step(model, data, state, n * 1e-3, 1e-3);
      worst = std::max(worst, std::abs(total_energy(model, data, state, (n + 1) * 1e-3) - e0) / e0);
    }
    SCOPED_TRACE("bodies " + std::to_string(bodies));
    std::printf("passive chain of %d: energy drift %.2e over 10^4 steps\n", bodies, worst);
    EXPECT_LE(worst, 1e-7);
  }
}

// With damping the energy never increases. Per step the test allows 1e-12 E0 for round-off and
// RK4 error (the undamped drift above is below 1e-12 per step).
TEST(MbdDynamics, DampedChainEnergyNeverIncreases) {
  RandomTree o;
  o.bodies = 6;
  o.mix = Mix::passive;
  o.fixed_joints = false;
  o.seed = 77;
  const Model model = build_model(random_tree(o));
  Data data(model);
  State state = initial_state(model);
  const double e0 = total_energy(model, data, state, 0);
  double previous = e0, worst_increase = 0;
  for (int n = 0; n < 5000; ++n) {
    rk4_step(model, data, state, n * 1e-3, 1e-3);
    const double e = total_energy(model, data, state, (n + 1) * 1e-3);
    worst_increase = std::max(worst_increase, (e - previous) / e0);
    previous = e;
  }
  EXPECT_LE(worst_increase, 1e-12);
  EXPECT_LT(previous, 0.9 * e0);  // and it does decay
}

}  // namespace
}  // namespace fish::mbd

namespace fish::mbd {
namespace {

// Record the actuated torques of a run, replay them as prescribed torques on passive joints with
// K = R = 0, and the trajectory matches (issue 4: <= 1e-8 over 1 s). The replayed torque is the
// recorded one at the step ends, interpolated by 4-point Lagrange (error ~ dt^4 tau'''' ~ 1e-11).
TEST(MbdDynamics, ActuatedTorquesReplayedOnPassiveJointsGiveTheSameTrajectory) {
  RandomTree o;
  o.bodies = 6;
  o.mix = Mix::actuated;
  o.seed = 5;
  ModelSpec spec = random_tree(o);
  const Model actuated = build_model(spec);
  const double dt = 1e-3;
  const int steps = 1000;
  Data data(actuated);
  State state = initial_state(actuated);
  std::vector<State> trajectory{state};
  std::vector<Eigen::VectorXd> torques;
  for (int n = 0; n <= steps + 2; ++n) {
    hybrid_dynamics(actuated, data, state, n * dt);
    torques.push_back(data.torque);
    if (n < steps + 2) {
      rk4_step(actuated, data, state, n * dt, dt);
      trajectory.push_back(state);
    }
  }
  auto torque_at = [&, dt](int body, double t) {
    // 4-point Lagrange on the samples around t (clamped at the start).
    const int i = std::clamp(static_cast<int>(std::floor(t / dt)) - 1, 0, static_cast<int>(torques.size()) - 4);
    double v = 0;
    for (int a = 0; a < 4; ++a) {
      double w = 1;
      for (int b = 0; b < 4; ++b)
        if (b != a) w *= (t - (i + b) * dt) / ((a - b) * dt);
      v += w * torques[i + a][body];
    }
    return v;
  };
  ModelSpec replay_spec = spec;
  for (std::size_t k = 1; k < replay_spec.bodies.size(); ++k) {
    Joint& j = replay_spec.bodies[k].joint;
    if (j.kind != JointKind::revolute) continue;
    const Motion m0 = j.motion(0);
    j.drive = Drive::passive;
    j.stiffness = j.damping = 0;
    j.initial_angle = m0.value, j.initial_rate = m0.rate;
    const int body = actuated.body_index(replay_spec.bodies[k].name);
    j.torque = [&torque_at, body](double t) { return torque_at(body, t); };
  }
  const Model passive = build_model(replay_spec);
  Data pdata(passive);
  State pstate = initial_state(passive);
  double worst = 0;
  for (int n = 0; n < steps; ++n) {
    rk4_step(passive, pdata, pstate, n * dt, dt);
    const State& ref = trajectory[n + 1];
    worst = std::max({worst, (pstate.position - ref.position).norm(),
                      (pstate.orientation.coeffs() - ref.orientation.coeffs()).norm(), (pstate.twist - ref.twist).norm()});
    for (int k = 1; k < passive.size(); ++k) {
      const int a = actuated.body_index(passive.bodies[k].name);
      if (passive.bodies[k].joint.kind != JointKind::revolute) continue;
      const Motion m = actuated.bodies[a].joint.motion((n + 1) * dt);
      worst = std::max({worst, std::abs(pstate.angle[k] - m.value), std::abs(pstate.rate[k] - m.rate)});
    }
  }
  std::printf("torque replay: largest state difference %.2e over 1 s\n", worst);
  EXPECT_LE(worst, 1e-8);
}

// A body hanging from a passive hinge on a locked base: small-angle period 2 pi sqrt(I_O / (m g l))
// with gravity, 2 pi sqrt(I_O / K) with a spring. Amplitude 1e-3 rad, so the large-amplitude
// correction (1 + theta0^2/16) is 6e-8; dt = T/2000; the period from interpolated zero crossings
// of theta over 5 periods. Tolerance 1e-6 relative.
BodySpec rigid_body(const std::string& name, const std::string& parent, double mass, const Vec3& com, const Mat3& inertia) {
  BodySpec b;
  b.name = name, b.parent = parent, b.mass = mass, b.center_of_mass = com, b.inertia = inertia;
  return b;
}

double measured_period(const Model& model, double dt, int steps) {
  Data data(model);
  State state = initial_state(model);
  std::vector<double> crossings;
  double previous = state.angle[1];
  for (int n = 0; n < steps; ++n) {
    rk4_step(model, data, state, n * dt, dt);
    const double now = state.angle[1];
    if (previous < 0 && now >= 0) crossings.push_back(n * dt + dt * (-previous) / (now - previous));
    previous = now;
  }
  return (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}

ModelSpec pendulum_spec(double stiffness, const Vec3& gravity) {
  ModelSpec spec;
  for (int k = 0; k < 6; ++k) spec.reference.dofs[k].mode = DofMode::locked;
  spec.gravity = gravity;
  const BodySpec base = rigid_body("base", "", 1, Vec3::Zero(), Mat3::Identity());
  BodySpec bob = rigid_body("bob", "base", 2, Vec3(0, -0.5, 0), 0.01 * Mat3::Identity());
  bob.joint.drive = Drive::passive;
  bob.joint.stiffness = stiffness;
  bob.joint.initial_angle = -1e-3;
  set_axis_placement(bob.joint, Vec3(0.1, 0.2, 0), Vec3::UnitZ(), Vec3::Zero(), 0);
  spec.bodies = {base, bob};
  return spec;
}

TEST(MbdDynamics, SmallAnglePendulumPeriod) {
  const double m = 2, l = 0.5, I = 0.01 + m * l * l, g = 9.81;
  const double T_gravity = 2 * std::numbers::pi * std::sqrt(I / (m * g * l));
  const double p_gravity = measured_period(build_model(pendulum_spec(0, Vec3(0, -g, 0))), T_gravity / 2000, 11000);
  EXPECT_NEAR(p_gravity / T_gravity, 1.0, 1e-6);
  const double K = 3.0, T_spring = 2 * std::numbers::pi * std::sqrt(I / K);
  const double p_spring = measured_period(build_model(pendulum_spec(K, Vec3::Zero())), T_spring / 2000, 11000);
  EXPECT_NEAR(p_spring / T_spring, 1.0, 1e-6);
  std::printf("pendulum period / analytic - 1: gravity %.2e, spring %.2e\n", p_gravity / T_gravity - 1, p_spring / T_spring - 1);
}

// A planar (2D) model, z, roll and pitch locked, hinges about z: after 2,000 steps every body is
// still in the plane to round-off (1e-14 m and rad).
TEST(MbdDynamics, PlanarModelStaysPlanar) {
  RandomTree o;
  o.bodies = 7;
  o.seed = 9;
  ModelSpec spec = random_tree(o);
  spec.dimension = 2;
  for (int k : {2, 3, 4}) spec.reference.dofs[k].mode = DofMode::locked;
  spec.reference.velocity = Vec3(0.2, -0.1, 0);
  spec.reference.angular_velocity = Vec3(0, 0, 0.4);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t k = 1; k < spec.bodies.size(); ++k) {
    BodySpec& b = spec.bodies[k];
    b.center_of_mass.z() = 0;
    b.inertia(0, 2) = b.inertia(2, 0) = b.inertia(1, 2) = b.inertia(2, 1) = 0;  // planar mass distribution
    set_axis_placement(b.joint, Vec3(u(rng), u(rng), 0), Vec3::UnitZ(), Vec3(u(rng), u(rng), 0), u(rng));
  }
  spec.bodies[0].center_of_mass.z() = 0;
  spec.bodies[0].inertia(0, 2) = spec.bodies[0].inertia(2, 0) = spec.bodies[0].inertia(1, 2) = spec.bodies[0].inertia(2, 1) = 0;
  const Model model = build_model(spec);
  Data data(model);
  State state = initial_state(model);
  for (int n = 0; n < 2000; ++n) rk4_step(model, data, state, n * 1e-3, 1e-3);
  forward_kinematics(model, data, state, 2.0);
  double off_plane = 0;
  for (int k = 0; k < model.size(); ++k) {
    const Vec6 v = earth_twist(data, k);
    const Mat3& R = data.pose[k].rotation;
    off_plane = std::max({off_plane, std::abs(data.pose[k].translation.z()), std::abs(R(2, 0)), std::abs(R(2, 1)),
                          std::abs(R(0, 2)), std::abs(R(1, 2)), std::abs(v[2]), std::abs(v[3]), std::abs(v[4])});
  }
  EXPECT_LE(off_plane, 1e-14);
  EXPECT_GT((state.position - spec.reference.position).norm(), 0.1);  // it did move in the plane
}

// A reference body with all six DOFs prescribed follows its laws exactly (to round-off), whatever
// its branches do; the acceleration reported is the laws' (1e-12 m/s^2).
TEST(MbdDynamics, PrescribedReferenceBodyFollowsItsLaws) {
  RandomTree o;
  o.bodies = 4;
  o.seed = 21;
  ModelSpec spec = random_tree(o);
  set_reference(spec, 2);
  const Model model = build_model(spec);
  Data data(model);
  State state = initial_state(model);
  const double dt = 1e-3;
  for (int n = 0; n < 500; ++n) rk4_step(model, data, state, n * dt, dt);
  const double t = 500 * dt;
  hybrid_dynamics(model, data, state, t);
  for (int k = 0; k < 3; ++k) {
    const Motion m = model.reference.dofs[k].motion(t);
    EXPECT_NEAR(state.position[k], m.value, 1e-14);
    EXPECT_NEAR((data.pose[0].rotation * linear(state.twist))[k], m.rate, 1e-14);
  }
  const Vec3 rpy = rpy_angles(data.pose[0].rotation);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(rpy[k], model.reference.dofs[3 + k].motion(t).value, 1e-13);
  const Vec3 earth_acceleration = data.pose[0].rotation * (linear(data.acceleration[0]) +
                                                           angular(state.twist).cross(linear(state.twist)));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(earth_acceleration[k], model.reference.dofs[k].motion(t).acceleration, 1e-12);
}

// Algorithms check that the data and state were made for the model.
TEST(MbdDynamics, RejectsDataOfAnotherModel) {
  RandomTree o;
  o.bodies = 3;
  const Model small = build_model(random_tree(o));
  o.bodies = 4;
  const Model big = build_model(random_tree(o));
  Data data(small);
  const State state = initial_state(big);
  EXPECT_THROW(hybrid_dynamics(big, data, state, 0), std::invalid_argument);
  Data big_data(big);
  EXPECT_THROW(hybrid_dynamics(big, big_data, initial_state(small), 0), std::invalid_argument);
}

}  // namespace
}  // namespace fish::mbd
