#include "fish/kinematics/midline.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace fish::kinematics {

double CarlingMidline::y(double s, double t) const {
  const double x = s / length;
  return amplitude * length * (x + offset) / (1 + offset) *
         std::sin(2 * std::numbers::pi * (x / wavelength - t / period));
}

double Ramp::value(double t) const {
  if (duration <= 0 || t >= duration) return 1.0;
  if (t <= 0) return 0.0;
  return 0.5 * (1 - std::cos(std::numbers::pi * t / duration));  // eq. 4.6
}

double Ramp::rate(double t) const {
  if (duration <= 0 || t >= duration || t <= 0) return 0.0;
  const double w = std::numbers::pi / duration;
  return 0.5 * w * std::sin(w * t);
}

double Ramp::acceleration(double t) const {
  if (duration <= 0 || t >= duration || t < 0) return 0.0;
  const double w = std::numbers::pi / duration;
  return 0.5 * w * w * std::cos(w * t);
}

namespace {

// theta_hat_n at time t: the differences of the segments' directions (eq. 4.5 for slope).
std::vector<double> raw_angles(const CarlingMidline& m, int segments, double t, ChainFit fit) {
  const double ds = m.length / segments;
  std::vector<double> y(segments + 1), phi(segments);
  for (int n = 0; n <= segments; ++n) y[n] = m.y(n * ds, t);
  for (int n = 0; n < segments; ++n) {
    const double rise = (y[n + 1] - y[n]) / ds;
    if (fit == ChainFit::slope) {
      phi[n] = std::atan(rise);
    } else {
      if (!(std::abs(rise) < 1))
        throw std::domain_error("midline: segment " + std::to_string(n + 1) + "'s ends are " + std::to_string(std::abs(rise)) +
                                " of its length apart across the body at t = " + std::to_string(t) +
                                " s: a segment cannot follow the wave by arc length there");
      phi[n] = std::asin(rise);
    }
  }
  std::vector<double> theta(segments - 1);
  for (int n = 1; n < segments; ++n) theta[n - 1] = phi[n] - phi[n - 1];
  return theta;
}

}  // namespace

HingeMotion hinge_angles(const CarlingMidline& m, int segments, const Ramp& ramp, double t, ChainFit fit) {
  if (segments < 2) throw std::invalid_argument("hinge_angles: at least two segments");
  const double h = m.period * 1e-4;
  const auto a = raw_angles(m, segments, t, fit);
  const auto am2 = raw_angles(m, segments, t - 2 * h, fit), am1 = raw_angles(m, segments, t - h, fit);
  const auto ap1 = raw_angles(m, segments, t + h, fit), ap2 = raw_angles(m, segments, t + 2 * h, fit);
  const double b = ramp.value(t), bd = ramp.rate(t), bdd = ramp.acceleration(t);
  HingeMotion out;
  for (std::size_t n = 0; n < a.size(); ++n) {
    const double d1 = (am2[n] - 8 * am1[n] + 8 * ap1[n] - ap2[n]) / (12 * h);
    const double d2 = (-am2[n] + 16 * am1[n] - 30 * a[n] + 16 * ap1[n] - ap2[n]) / (12 * h * h);
    // theta = beta theta_hat, so thetadot = beta' theta_hat + beta theta_hat', and so on.
    out.angle.push_back(b * a[n]);
    out.rate.push_back(bd * a[n] + b * d1);
    out.acceleration.push_back(bdd * a[n] + 2 * bd * d1 + b * d2);
  }
  return out;
}

}  // namespace fish::kinematics
