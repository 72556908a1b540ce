// Midline -> hinge angles (libs/kinematics/src/midline.cpp), eqs. 4.5-4.6 and cases.md section 2.
#include "fish/kinematics/midline.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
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

// fit: arc_length turns each link to asin((y_{n+1} - y_n)/ds): the chain built from the first
// link's direction and the hinge angles puts its joints at exactly y(n ds) across the body (to
// round-off), where eq. 4.5's chain falls short towards the tail; the link's reach along the body
// is sqrt(ds^2 - (y_{n+1} - y_n)^2).
TEST(KinematicsMidline, ArcLengthPutsTheJointsOnTheWave) {
  const CarlingMidline m;
  const int segments = 8;
  const double ds = m.length / segments;
  double shortfall = 0;  // the slope chain's largest miss at the tail, over the period
  for (int i = 0; i < 24; ++i) {
    const double t = i * m.period / 24;
    for (const ChainFit fit : {ChainFit::arc_length, ChainFit::slope}) {
      const HingeMotion h = hinge_angles(m, segments, Ramp{}, t, fit);
      const double rise = (m.y(ds, t) - m.y(0, t)) / ds;
      double phi = fit == ChainFit::arc_length ? std::asin(rise) : std::atan(rise), y = m.y(0, t);
      for (int n = 0; n < segments; ++n) {
        if (n > 0) phi += h.angle[static_cast<std::size_t>(n - 1)];
        y += ds * std::sin(phi);
        if (fit == ChainFit::arc_length) {
          EXPECT_NEAR(y, m.y((n + 1) * ds, t), 1e-15) << "joint " << n + 1 << " at t = " << t;
        }
      }
      if (fit == ChainFit::slope) shortfall = std::max(shortfall, std::abs(m.y(m.length, t)) - std::abs(y));
    }
  }
  // eq. 4.5's links span only ds sin(atan(rise)) < ds rise across the body: the tail's joint
  // falls short of the wave by up to 0.168 of the amplitude over the period (computed alike in
  // double precision outside the code); the bound says it is a tenth or more.
  EXPECT_GT(shortfall, 0.1 * 0.125 * m.length);
}

// A wave steeper than the links can follow by arc length is refused, saying which link and when.
TEST(KinematicsMidline, ArcLengthRefusesAWaveTheLinksCannotReach) {
  CarlingMidline m;
  m.amplitude = 0.3;  // |dy/ds| up to about 1.9 at the tail
  try {
    for (int i = 0; i < 24; ++i) hinge_angles(m, 8, Ramp{}, i * m.period / 24, ChainFit::arc_length);
    FAIL() << "no link was refused";
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("segment "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("at t = "), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(hinge_angles(m, 8, Ramp{}, 0.3, ChainFit::slope));
}

// The rates and accelerations are derivatives of the angles: checked against a finite difference
// of hinge_angles itself with a larger step (h = T/1000, 4th order: error ~ (2 pi / 1000)^4 ~ 2e-9
// relative), ramp included.
TEST(KinematicsMidline, RatesAreDerivativesOfTheAngles) {
  const CarlingMidline m;
  const Ramp ramp{1.2};
  for (const ChainFit fit : {ChainFit::slope, ChainFit::arc_length}) {
    for (double t : {0.3, 0.9, 1.5}) {
      const double h = m.period / 1000;
      const HingeMotion c = hinge_angles(m, 8, ramp, t, fit);
      const HingeMotion a = hinge_angles(m, 8, ramp, t - 2 * h, fit), b = hinge_angles(m, 8, ramp, t - h, fit);
      const HingeMotion d = hinge_angles(m, 8, ramp, t + h, fit), e = hinge_angles(m, 8, ramp, t + 2 * h, fit);
      for (std::size_t n = 0; n < c.angle.size(); ++n) {
        const double rate = (a.angle[n] - 8 * b.angle[n] + 8 * d.angle[n] - e.angle[n]) / (12 * h);
        const double acc = (a.rate[n] - 8 * b.rate[n] + 8 * d.rate[n] - e.rate[n]) / (12 * h);
        EXPECT_NEAR(c.rate[n], rate, 1e-6 * (1 + std::abs(rate)));
        EXPECT_NEAR(c.acceleration[n], acc, 1e-5 * (1 + std::abs(acc)));
      }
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
