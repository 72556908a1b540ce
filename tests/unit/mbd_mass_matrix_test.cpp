// The joint-space formulation (libs/mbd/src/mass_matrix.cpp), the recursive algorithm's check
// (tests/unit/mbd_dynamics_test.cpp compares their accelerations): its mass matrix on its own. On
// random trees in random states, M(theta) = sum_j J_j^T M_j J_j is symmetric and positive definite,
// and 1/2 nu^T M nu is the kinetic energy that the bodies' twists from the forward recursion give,
// sum_j 1/2 eta_j^T M_j eta_j: two routes to the same number (J_j from homogeneous transforms, eta_j
// from the recursion of eq. 3.25), equal to round-off (1e-12 of the energy).
#include "fish/mbd/mass_matrix.hpp"

#include <gtest/gtest.h>

#include <random>

#include <Eigen/Cholesky>

#include "fish/mbd/dynamics.hpp"
#include "mbd_random_model.hpp"

namespace fish::mbd {
namespace {

TEST(MbdMassMatrix, SymmetricPositiveDefiniteAndTheTreesKineticEnergy) {
  int count = 0;
  for (int bodies : {1, 2, 3, 5, 8, 13})
    for (unsigned seed = 1; seed <= 4; ++seed) {
      testing::RandomTree o;
      o.bodies = bodies;
      o.seed = 1000 * seed + static_cast<unsigned>(bodies);
      const Model model = build_model(testing::random_tree(o));
      Data data(model);
      State state = initial_state(model);
      std::mt19937 rng(o.seed);
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      state.orientation = Quat(Eigen::AngleAxisd(3 * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized()));
      for (int i = 0; i < 6; ++i) state.twist[i] = u(rng);
      for (int k = 1; k < model.size(); ++k) state.angle[k] = u(rng), state.rate[k] = 2 * u(rng);
      const double t = 0.7;
      forward_kinematics(model, data, state, t);
      const JointSpace js = joint_space(model, data, state, t);
      SCOPED_TRACE("bodies " + std::to_string(bodies) + " seed " + std::to_string(o.seed));

      const Eigen::Index n = js.mass.rows();
      ASSERT_EQ(n, 6 + static_cast<Eigen::Index>(js.body.size()));
      EXPECT_LE((js.mass - js.mass.transpose()).norm(), 1e-13 * js.mass.norm());
      EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(js.mass).info(), Eigen::Success);

      Eigen::VectorXd nu(n);
      nu.head<6>() = data.twist[0];
      for (std::size_t i = 0; i < js.body.size(); ++i) nu[6 + static_cast<Eigen::Index>(i)] = data.rate[js.body[i]];
      const double energy = kinetic_energy(model, data);
      EXPECT_GT(energy, 0);
      EXPECT_NEAR(0.5 * nu.dot(js.mass * nu), energy, 1e-12 * energy);
      if (bodies == 1) {  // a lone body: its own spatial inertia
        EXPECT_LE((js.mass - model.bodies[0].spatial_inertia).norm(), 1e-15 * js.mass.norm());
      }
      ++count;
    }
  EXPECT_EQ(count, 24);
}

}  // namespace
}  // namespace fish::mbd
