// The implicit coupling's sub-iteration (libs/fsi/src/coupling.cpp) on fixed points with known
// answers: affine maps H(x) = A x + b whose plain (relaxed) iteration diverges, as the loads of a
// light body in a dense fluid do (the added-mass instability: H's slope below -1).
#include "fish/fsi/coupling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

namespace fish::fsi {
namespace {

// Aitken's factor is the secant of the residual: on a scalar affine map the second sub-iteration
// lands on the fixed point (w_1 = -1 / (a - 1), then x_2 = -b / (a - 1) exactly, up to round-off).
TEST(FsiCoupling, AitkenFindsAScalarAffineFixedPointInTwoSubIterations) {
  const double a = -5, b = 3, fixed = b / (1 - a);
  LoadAccelerator aitken(LoadAccelerator::Method::aitken, 0.5);
  aitken.start_step();
  Eigen::VectorXd x(1);
  x << 0.0;
  x = aitken.next(x, (a * x.array() + b).matrix());
  EXPECT_DOUBLE_EQ(x[0], 0.5 * b);  // the first one relaxed: x_0 + w_0 r_0
  x = aitken.next(x, (a * x.array() + b).matrix());
  EXPECT_NEAR(x[0], fixed, 1e-14);
}

// IQN-ILS on an affine map of n unknowns: the secant differences of n + 1 sub-iterations span the
// space, and the least-squares update is then the exact fixed point (for affine maps IQN-ILS is a
// Krylov method, Haelterman et al., SIAM J. Sci. Comput. 38 (2016)). Here n = 4 and the map's
// largest eigenvalue is -6: the relaxed iteration x + 0.5 (H(x) - x) grows by 2.5 a step.
TEST(FsiCoupling, IqnIlsFindsAnAffineFixedPointWithinNPlusOneSubIterations) {
  Eigen::Matrix4d A;
  A << -6, 1, 0, 0.5, 0.2, -2, 0.3, 0, 0, 0.4, 0.5, -0.1, 0.1, 0, 0.2, -1;
  const Eigen::Vector4d b(1, -2, 0.5, 3);
  const Eigen::Vector4d fixed = (Eigen::Matrix4d::Identity() - A).lu().solve(b);
  const auto H = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd { return A * x + b; };

  LoadAccelerator iqn(LoadAccelerator::Method::iqn_ils, 0.5);
  iqn.start_step();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
  int k = 0;
  for (; k < 20 && (H(x) - x).norm() > 1e-10 * b.norm(); ++k) x = iqn.next(x, H(x));
  EXPECT_LE(k, 5);
  EXPECT_LT((x - fixed).norm(), 1e-9 * fixed.norm());

  // The same map by relaxation alone diverges.
  Eigen::VectorXd relaxed = Eigen::VectorXd::Zero(4);
  for (int i = 0; i < 20; ++i) relaxed += 0.5 * (H(relaxed) - relaxed);
  EXPECT_GT((relaxed - fixed).norm(), 1e6 * fixed.norm());
}

// A new step forgets the last one's secants: its first sub-iteration is the relaxed one again.
TEST(FsiCoupling, EachStepStartsFromTheRelaxedSubIteration) {
  for (const auto method : {LoadAccelerator::Method::aitken, LoadAccelerator::Method::iqn_ils}) {
    LoadAccelerator accelerator(method, 0.25);
    accelerator.start_step();
    Eigen::VectorXd x(2), h(2);
    x << 1, 2;
    h << 3, -2;
    accelerator.next(x, h);
    accelerator.next(h, x);
    accelerator.start_step();
    const Eigen::VectorXd first = accelerator.next(x, h);
    EXPECT_DOUBLE_EQ(first[0], 1 + 0.25 * 2);
    EXPECT_DOUBLE_EQ(first[1], 2 + 0.25 * -4);
  }
}

TEST(FsiCoupling, MethodsByName) {
  EXPECT_EQ(LoadAccelerator::parse("iqn-ils"), LoadAccelerator::Method::iqn_ils);
  EXPECT_EQ(LoadAccelerator::parse("aitken"), LoadAccelerator::Method::aitken);
  try {
    LoadAccelerator::parse("newton");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "unknown coupling method 'newton' (aitken, iqn-ils)");
  }
}

}  // namespace
}  // namespace fish::fsi
