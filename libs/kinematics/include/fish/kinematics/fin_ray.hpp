// Fin-ray deformation of a fin surface (thesis eqs. 4.9-4.10 and 5.1-5.3): every ray at angle
// theta in the fin plane rotates about the fin's root axis by phi(theta, t) = A(theta) sin(omega t +
// psi(theta)).
//
// Fin frame (the fin body's frame): the rays start at the origin and lie in the x-z plane, the root
// axis is z, theta = atan2(z, x) is a ray's angle from x. A point (x, y, z) of the rest surface
// (y = thickness offset) turns about z by the phi of its ray. The fin's mass properties stay those
// of the rest shape (the MBD model treats the body as rigid).
#pragma once

#include <functional>
#include <span>
#include <vector>

namespace fish::kinematics {

// A(theta) or psi(theta): a polynomial in theta, a + b cos(theta * omega) (eq. 5.3), or any
// function of theta (a case's formula).
struct RayLaw {
  enum class Kind { polynomial, cosine, function } kind = Kind::polynomial;
  std::vector<double> coefficients;  // polynomial: c0 + c1 theta + c2 theta^2 + ... (ascending)
  double offset = 0, amplitude = 0, omega = 0;  // cosine: offset + amplitude cos(theta * omega)
  std::function<double(double)> function;       // function

  static RayLaw constant(double value) { return {Kind::polynomial, {value}, 0, 0, 0, {}}; }
  // Eq. 5.2 writes aI th^3 + aII th^2 + aIII th + aIV: pass {aIV, aIII, aII, aI}.
  static RayLaw polynomial(std::vector<double> ascending) { return {Kind::polynomial, std::move(ascending), 0, 0, 0, {}}; }
  static RayLaw cosine(double offset, double amplitude, double omega) {
    return {Kind::cosine, {}, offset, amplitude, omega, {}};
  }
  static RayLaw of(std::function<double(double)> f) { return {Kind::function, {}, 0, 0, 0, std::move(f)}; }
  double operator()(double theta) const;
};

struct FinRayLaw {
  RayLaw amplitude;           // A(theta), in `unit`
  RayLaw phase;               // psi(theta), rad
  double omega = 0;           // rad/s
  bool degrees = false;       // theta and A in degrees (eq. 4.10 as in Hu et al. 2016)
  bool symmetric = false;     // the laws see |theta|

  // phi(theta, t) and its time derivative, rad and rad/s; theta in rad.
  double angle(double theta, double t) const;
  double rate(double theta, double t) const;

  // Deformed positions and velocities (fin frame) of rest-shape points (x, y, z triples).
  void deform(std::span<const double> rest, double t, std::span<double> position, std::span<double> velocity) const;

  // The same for points in a body frame: each point turns about the unit axis `root` through the
  // origin by the phi of its own ray angle (angles[i], one per point, as fishmesh's fin meshes
  // give them).
  void deform_about(const double root[3], std::span<const double> angles, std::span<const double> rest, double t,
                    std::span<double> position, std::span<double> velocity) const;
};

// The ray angle of a point of the fin frame: atan2(z, x); 0 at the origin.
double ray_angle(double x, double z);

}  // namespace fish::kinematics
