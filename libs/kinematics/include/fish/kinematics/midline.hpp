// Midline kinematics of a slender body cut into N rigid segments (thesis Sec. 4.1.2): a lateral
// midline y(s, t), the hinge angles that follow it (eq. 4.5, or an inextensible fit) and the
// start-up ramp (eq. 4.6).
#pragma once

#include <vector>

namespace fish::kinematics {

// y(s, t) = amplitude * l * (s/l + c) / (1 + c) * sin(2 pi (s/l / wavelength - t / period)), with
// amplitude 0.125 and c = 0.03125 the Carling et al. (1998) eel (cases.md section 2: the form of
// eq. 4.4 as printed has no length scale; this is the one Carling et al. and IBAMR's eel2d use).
struct CarlingMidline {
  double length = 0.08;        // l, m
  double period = 1.2;         // T, s
  double amplitude = 0.125;    // tail amplitude / l
  double offset = 0.03125;     // c
  double wavelength = 1.0;     // / l
  double y(double s, double t) const;
};

// The start-up ramp of eq. 4.6: (1 - cos(pi t / duration)) / 2 for t <= duration, 1 after; and
// its first and second time derivatives.
struct Ramp {
  double duration = 0;  // 0: no ramp
  double value(double t) const;
  double rate(double t) const;
  double acceleration(double t) const;
};

// How a chain of rigid segments of length ds follows the midline, from y_n = y(n ds, t):
// - slope (eq. 4.5): segment n turned to atan((y_{n+1} - y_n)/ds), the direction of the chord
//   between the midline's points at s = n ds and (n + 1) ds. A segment then spans only
//   ds sin(atan(...)), less than y_{n+1} - y_n, across the body, and the chain falls short of the
//   wave's amplitude (the Carling eel's tail by up to 0.17 of it over a period, in the wave's frame).
// - arc_length: segment n turned to asin((y_{n+1} - y_n)/ds), so that with s the length along the
//   chain its joints lie at exactly y(n ds, t) across the body (an inextensible midline). Needs
//   |y_{n+1} - y_n| < ds (the case checks a bound on the wave's slope when it is read).
enum class ChainFit { slope, arc_length };

// Hinge angles of a chain of `segments` equal segments along the midline:
// theta_n = phi_n - phi_(n-1), n = 1 .. segments - 1, phi_n segment n's direction by the fit
// (eq. 4.5 for slope); scaled by the ramp (eq. 4.6). Returns theta, thetadot and thetaddot per
// hinge (head to tail); derivatives of the midline by 4th-order central differences in t with
// h = period * 1e-4 (error ~ (2 pi h / T)^4 ~ 1e-13 relative). arc_length with a segment whose
// ends are ds or more apart across the body throws std::domain_error.
struct HingeMotion {
  std::vector<double> angle, rate, acceleration;
};
HingeMotion hinge_angles(const CarlingMidline& midline, int segments, const Ramp& ramp, double t,
                         ChainFit fit = ChainFit::slope);

}  // namespace fish::kinematics
