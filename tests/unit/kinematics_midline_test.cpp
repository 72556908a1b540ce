// Midline -> hinge angles (libs/kinematics/src/midline.cpp), eqs. 4.5-4.6 and cases.md section 2.
#include "fish/kinematics/midline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace fish::kinematics {
namespace {

TEST(KinematicsMidline, CarlingAmplitudeEnvelope) {
  const CarlingMidline m;
  // Tail amplitude 0.125 l, head amplitude 0.125 l * 0.03125 / 1.03125.
  double tail = 0, head = 0;
  for (int i = 0; i < 1000; ++i) {
    const double t = i * m.period / 1000;
    tail = std::max(tail, std::abs(m.y(m.length, t)));
    head = std::max(head, std::abs(m.y(0, t)));
  }
  EXPECT_NEAR(tail, 0.125 * 0.08, 1e-7);
  EXPECT_NEAR(head, 0.125 * 0.08 * 0.03125 / 1.03125, 1e-9);
}

TEST(KinematicsMidline, HingeAnglesFollowEquation45) {
  const CarlingMidline m;
  const int segments = 8;
  const double t = 0.77, ds = m.length / segments;
  const HingeMotion h = hinge_angles(m, segments, Ramp{}, t);
  ASSERT_EQ(h.angle.size(), 7u);
  for (int n = 1; n < segments; ++n) {
    const double expected = std::atan((m.y((n + 1) * ds, t) - m.y(n * ds, t)) / ds) -
                            std::atan((m.y(n * ds, t) - m.y((n - 1) * ds, t)) / ds);
    EXPECT_NEAR(h.angle[n - 1], expected, 1e-15);
  }
}

// The rates and accelerations are derivatives of the angles: checked against a finite difference
// of hinge_angles itself with a larger step (h = T/1000, 4th order: error ~ (2 pi / 1000)^4 ~ 2e-9
// relative), ramp included.
TEST(KinematicsMidline, RatesAreDerivativesOfTheAngles) {
  const CarlingMidline m;
  const Ramp ramp{1.2};
  for (double t : {0.3, 0.9, 1.5}) {
    const double h = m.period / 1000;
    const HingeMotion c = hinge_angles(m, 8, ramp, t);
    const HingeMotion a = hinge_angles(m, 8, ramp, t - 2 * h), b = hinge_angles(m, 8, ramp, t - h);
    const HingeMotion d = hinge_angles(m, 8, ramp, t + h), e = hinge_angles(m, 8, ramp, t + 2 * h);
    for (std::size_t n = 0; n < c.angle.size(); ++n) {
      const double rate = (a.angle[n] - 8 * b.angle[n] + 8 * d.angle[n] - e.angle[n]) / (12 * h);
      const double acc = (a.rate[n] - 8 * b.rate[n] + 8 * d.rate[n] - e.rate[n]) / (12 * h);
      EXPECT_NEAR(c.rate[n], rate, 1e-6 * (1 + std::abs(rate)));
      EXPECT_NEAR(c.acceleration[n], acc, 1e-5 * (1 + std::abs(acc)));
    }
  }
}

TEST(KinematicsMidline, RampOfEquation46) {
  const Ramp r{1.2};
  EXPECT_EQ(r.value(0), 0.0);
  EXPECT_NEAR(r.value(0.6), 0.5, 1e-15);
  EXPECT_EQ(r.value(1.2), 1.0);
  EXPECT_EQ(r.value(5), 1.0);
  EXPECT_NEAR(r.rate(0.6), 0.5 * std::numbers::pi / 1.2, 1e-15);
  EXPECT_EQ(Ramp{}.value(0.1), 1.0);
  EXPECT_THROW(hinge_angles(CarlingMidline{}, 1, r, 0), std::invalid_argument);
}

}  // namespace
}  // namespace fish::kinematics
