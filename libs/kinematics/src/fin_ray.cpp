#include "fish/kinematics/fin_ray.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace fish::kinematics {

double RayLaw::operator()(double theta) const {
  if (kind == Kind::cosine) return offset + amplitude * std::cos(theta * omega);
  if (kind == Kind::function) return function(theta);
  double v = 0;  // Horner, highest power first
  for (auto it = coefficients.rbegin(); it != coefficients.rend(); ++it) v = v * theta + *it;
  return v;
}

double ray_angle(double x, double z) { return (x == 0 && z == 0) ? 0.0 : std::atan2(z, x); }

namespace {
constexpr double deg = std::numbers::pi / 180.0;
}

double FinRayLaw::angle(double theta, double t) const {
  // Eq. 5.1 (and 4.9 with psi = 0): phi = A(theta) sin(omega t + psi(theta)).
  if (symmetric) theta = std::abs(theta);
  const double th = degrees ? theta / deg : theta;
  const double a = degrees ? amplitude(th) * deg : amplitude(th);
  return a * std::sin(omega * t + phase(th));
}

double FinRayLaw::rate(double theta, double t) const {
  if (symmetric) theta = std::abs(theta);
  const double th = degrees ? theta / deg : theta;
  const double a = degrees ? amplitude(th) * deg : amplitude(th);
  return a * omega * std::cos(omega * t + phase(th));
}

void FinRayLaw::deform(std::span<const double> rest, double t, std::span<double> position,
                       std::span<double> velocity) const {
  if (rest.size() % 3 != 0 || position.size() != rest.size() || velocity.size() != rest.size())
    throw std::invalid_argument("FinRayLaw::deform: arrays must hold the same number of (x, y, z) triples");
  for (std::size_t i = 0; i < rest.size(); i += 3) {
    const double x = rest[i], y = rest[i + 1], z = rest[i + 2];
    const double theta = ray_angle(x, z);
    const double phi = angle(theta, t), phidot = rate(theta, t);
    const double c = std::cos(phi), s = std::sin(phi);
    const double xr = c * x - s * y, yr = s * x + c * y;  // rotation about the root axis z
    position[i] = xr, position[i + 1] = yr, position[i + 2] = z;
    velocity[i] = -phidot * yr, velocity[i + 1] = phidot * xr, velocity[i + 2] = 0;  // phidot z x r
  }
}

void FinRayLaw::deform_about(const double root[3], std::span<const double> angles, std::span<const double> rest,
                             double t, std::span<double> position, std::span<double> velocity) const {
  if (rest.size() % 3 != 0 || position.size() != rest.size() || velocity.size() != rest.size() ||
      angles.size() * 3 != rest.size())
    throw std::invalid_argument("FinRayLaw::deform_about: one ray angle and (x, y, z) triple per point expected");
  const double k[3] = {root[0], root[1], root[2]};
  // Points of one ray share its angle: the law and the sine are evaluated once per run of equal
  // ray angles (meshes list a ray's points together).
  double ray = std::numeric_limits<double>::quiet_NaN(), phidot = 0, c = 1, s = 0;
  for (std::size_t i = 0; i < rest.size(); i += 3) {
    if (angles[i / 3] != ray) {
      ray = angles[i / 3];
      const double phi = angle(ray, t);
      phidot = rate(ray, t), c = std::cos(phi), s = std::sin(phi);
    }
    const double* r = &rest[i];
    // Rodrigues: r' = r cos + (k x r) sin + k (k.r)(1 - cos).
    const double kxr[3] = {k[1] * r[2] - k[2] * r[1], k[2] * r[0] - k[0] * r[2], k[0] * r[1] - k[1] * r[0]};
    const double kr = k[0] * r[0] + k[1] * r[1] + k[2] * r[2];
    double p[3];
    for (int a = 0; a < 3; ++a) p[a] = r[a] * c + kxr[a] * s + k[a] * kr * (1 - c);
    const double kxp[3] = {k[1] * p[2] - k[2] * p[1], k[2] * p[0] - k[0] * p[2], k[0] * p[1] - k[1] * p[0]};
    for (int a = 0; a < 3; ++a) position[i + a] = p[a], velocity[i + a] = phidot * kxp[a];
  }
}

}  // namespace fish::kinematics
