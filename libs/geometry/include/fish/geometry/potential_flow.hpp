// Potential-flow added mass of an ellipsoid (and, in 2D, an ellipse): the backends' estimates and
// the coupling's whole-tree one (libs/fsi/src/tree_added_mass.cpp).
//
// Lamb, Hydrodynamics (6th ed.), sec. 373: for semi-axes a, b, c along x, y, z,
//   alpha0 = a b c * integral_0^inf dl / ((a^2 + l) D(l)),  D = sqrt((a^2 + l)(b^2 + l)(c^2 + l)),
// and beta0, gamma0 the same with b, c in place of a. Translation along x: m_x = rho V alpha0 / (2 - alpha0).
// Rotation about x: I_x = (rho V / 5) (b^2 - c^2)^2 (gamma0 - beta0) / (2 (b^2 - c^2) + (b^2 + c^2)(beta0 - gamma0)).
// 2D (per unit depth), an ellipse of semi-axes a (x), b (y): m_x = rho pi b^2, m_y = rho pi a^2,
// I_z = rho pi (a^2 - b^2)^2 / 8 (Lamb sec. 72; Newman, Marine Hydrodynamics, sec. 4.13).
#pragma once

#include <array>
#include <cmath>

namespace fish::potential_flow {

// Lamb's alpha0 for semi-axis a (with b, c), by Simpson's rule on l = L x / (1 - x), L = (abc)^(2/3);
// 4,000 intervals: relative error below 1e-9 for aspect ratios up to 100.
inline double lamb_alpha(double a, double b, double c) {
  const double L = std::cbrt(a * a * b * b * c * c);
  const int n = 4000;
  auto f = [&](double x) {
    if (x >= 1) return 0.0;
    const double l = L * x / (1 - x), dl = L / ((1 - x) * (1 - x));
    return dl / ((a * a + l) * std::sqrt((a * a + l) * (b * b + l) * (c * c + l)));
  };
  double s = f(0) + f(1);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * f(static_cast<double>(i) / n);
  return a * b * c * s / (3.0 * n);
}

struct AddedMass {
  std::array<double, 3> translation{0, 0, 0};  // along the body axes
  std::array<double, 3> rotation{0, 0, 0};     // about the body axes, at the centre
};

inline AddedMass ellipsoid(double rho, double a, double b, double c) {
  const double V = 4.0 / 3.0 * M_PI * a * b * c;
  const double al = lamb_alpha(a, b, c), be = lamb_alpha(b, c, a), ga = lamb_alpha(c, a, b);
  AddedMass m;
  m.translation = {rho * V * al / (2 - al), rho * V * be / (2 - be), rho * V * ga / (2 - ga)};
  // Rotation about x involves (b, c; beta0, gamma0), and cyclically.
  auto rot = [&](double p, double q, double kp, double kq) {
    const double d = p * p - q * q;
    if (std::abs(d) < 1e-14 * (p * p + q * q)) return 0.0;  // axisymmetric about this axis
    return rho * V / 5 * d * d * (kq - kp) / (2 * d + (p * p + q * q) * (kp - kq));
  };
  m.rotation = {rot(b, c, be, ga), rot(c, a, ga, al), rot(a, b, al, be)};
  return m;
}

inline AddedMass ellipse(double rho, double a, double b) {
  AddedMass m;
  m.translation = {rho * M_PI * b * b, rho * M_PI * a * a, 0};
  m.rotation = {0, 0, rho * M_PI * (a * a - b * b) * (a * a - b * b) / 8};
  return m;
}

// Semi-axes of the solid ellipsoid (ellipse) with mass m and central moments I (body axes taken
// as principal): 3D a^2 = 5 (Iyy + Izz - Ixx) / 2m, ...; 2D (per depth) a^2 = 4 Iyy / m, b^2 = 4 Ixx / m.
// Returns false when the moments are not those of a solid.
inline bool equivalent_semi_axes(int dimension, double m, double Ixx, double Iyy, double Izz, std::array<double, 3>& out) {
  if (!(m > 0)) return false;
  if (dimension == 2) {
    out = {std::sqrt(4 * Iyy / m), std::sqrt(4 * Ixx / m), 0};
    return Ixx > 0 && Iyy > 0;
  }
  const double a2 = 2.5 * (Iyy + Izz - Ixx) / m, b2 = 2.5 * (Ixx + Izz - Iyy) / m, c2 = 2.5 * (Ixx + Iyy - Izz) / m;
  if (!(a2 > 0 && b2 > 0 && c2 > 0)) return false;
  out = {std::sqrt(a2), std::sqrt(b2), std::sqrt(c2)};
  return true;
}

}  // namespace fish::potential_flow
