// Random multibody trees for the MBD tests (a helper, not a test file).
#pragma once

#include <random>
#include <string>

#include "fish/mbd/model.hpp"

namespace fish::mbd::testing {

enum class Mix { actuated, passive, mixed };

struct RandomTree {
  int bodies = 5;
  Mix mix = Mix::mixed;
  bool fixed_joints = true;   // make some joints fixed
  bool damping = true;
  bool at_rest = false;       // actuated laws with zero rate at t = 0
  unsigned seed = 1;
};

// Bodies of random mass (0.5-2), centre of mass and inertia (a random SPD tensor); joints at
// random points with random axes; actuated laws are sums of sines; passive joints get random
// K, R and initial angle and rate.
inline ModelSpec random_tree(const RandomTree& o) {
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto vec = [&] { return Vec3(u(rng), u(rng), u(rng)); };
  ModelSpec spec;
  for (int k = 0; k < o.bodies; ++k) {
    BodySpec b;
    b.name = "B" + std::to_string(k);
    if (k > 0) b.parent = "B" + std::to_string(std::uniform_int_distribution<int>(0, k - 1)(rng));
    b.mass = 1.25 + 0.75 * u(rng);
    b.center_of_mass = 0.3 * vec();
    Mat3 A = Mat3::Random();
    b.inertia = 0.05 * (A * A.transpose() + 0.2 * Mat3::Identity());
    if (k > 0) {
      Joint& j = b.joint;
      j.name = "J" + std::to_string(k);
      const double pick = u(rng);
      if (o.fixed_joints && pick > 0.8) {
        j.kind = JointKind::fixed;
      } else {
        bool passive = o.mix == Mix::passive || (o.mix == Mix::mixed && pick > 0.1);
        if (o.mix == Mix::mixed && k == 1) passive = false;
        j.drive = passive ? Drive::passive : Drive::actuated;
      }
      set_axis_placement(j, 0.5 * vec(), vec().normalized(), 0.5 * vec(), u(rng));
      const double a1 = 0.5 * u(rng), a2 = 0.3 * u(rng), w1 = 2 + u(rng), w2 = 5 + u(rng), ph = 3 * u(rng);
      if (o.at_rest) {
        // theta = a1 (1 - cos w1 t) + a2 (1 - cos w2 t): starts at rest.
        j.motion = [=](double t) {
          return Motion{a1 * (1 - std::cos(w1 * t)) + a2 * (1 - std::cos(w2 * t)),
                        a1 * w1 * std::sin(w1 * t) + a2 * w2 * std::sin(w2 * t),
                        a1 * w1 * w1 * std::cos(w1 * t) + a2 * w2 * w2 * std::cos(w2 * t)};
        };
      } else
      j.motion = [=](double t) {
        return Motion{a1 * std::sin(w1 * t + ph) + a2 * std::sin(w2 * t),
                      a1 * w1 * std::cos(w1 * t + ph) + a2 * w2 * std::cos(w2 * t),
                      -a1 * w1 * w1 * std::sin(w1 * t + ph) - a2 * w2 * w2 * std::sin(w2 * t)};
      };
      j.stiffness = 1 + u(rng);
      j.damping = o.damping ? 0.1 * (1 + u(rng)) : 0.0;
      j.initial_angle = 0.3 * u(rng);
      j.initial_rate = 0.5 * u(rng);
    }
    spec.bodies.push_back(b);
  }
  return spec;
}

}  // namespace fish::mbd::testing
