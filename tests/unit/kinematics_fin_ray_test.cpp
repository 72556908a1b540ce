// Fin-ray deformation (libs/kinematics/src/fin_ray.cpp), eqs. 4.9-4.10 and 5.1-5.3.
#include "fish/kinematics/fin_ray.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace fish::kinematics {
namespace {

constexpr double pi = std::numbers::pi;

TEST(KinematicsFinRay, RayLawsAreTheThesisPolynomialAndCosine) {
  // Eq. 5.2, dorsal fin of case 2: A = aI th^3 + aII th^2 + aIII th + aIV.
  const RayLaw A = RayLaw::polynomial({0.789, 0.264, 0.699, 0.378});
  const double th = 0.6;
  EXPECT_NEAR(A(th), 0.378 * th * th * th + 0.699 * th * th + 0.264 * th + 0.789, 1e-15);
  // Eq. 5.3, caudal fin of case 2: A = aI + aII cos(th omega_a).
  const RayLaw C = RayLaw::cosine(0.357, 0.092, 6.601);
  EXPECT_NEAR(C(th), 0.357 + 0.092 * std::cos(th * 6.601), 1e-15);
}

// Any function of theta (a case's formula): the law is that function, in the same law as a
// polynomial of the same values.
TEST(KinematicsFinRay, ARayLawMayBeAnyFunctionOfTheta) {
  const RayLaw f = RayLaw::of([](double th) { return 0.2 + 0.3 * th; });
  const RayLaw p = RayLaw::polynomial({0.2, 0.3});
  for (double th : {-0.5, 0.0, 0.25, 1.0}) EXPECT_EQ(f(th), p(th)) << th;
  const FinRayLaw a{f, RayLaw::of([](double th) { return th * th; }), 6.0, false, true};
  const FinRayLaw b{p, RayLaw::polynomial({0, 0, 1}), 6.0, false, true};
  for (double th : {-0.5, 0.3})
    for (double t : {0.0, 0.1, 0.7}) {
      EXPECT_DOUBLE_EQ(a.angle(th, t), b.angle(th, t));
      EXPECT_DOUBLE_EQ(a.rate(th, t), b.rate(th, t));
    }
}

TEST(KinematicsFinRay, CuppingLawInDegrees) {
  // Eq. 4.10 (Hu et al. 2016): A = a1 - a2 theta + a3 theta^2 with theta and A in degrees.
  FinRayLaw law{RayLaw::polynomial({16, -0.4677, 0.0068}), RayLaw::constant(0), 2 * pi, true, false};
  const double theta_deg = 27.5;
  const double A_deg = 16 - 0.4677 * theta_deg + 0.0068 * theta_deg * theta_deg;
  EXPECT_NEAR(law.angle(theta_deg * pi / 180, 0.25), A_deg * pi / 180, 1e-14);  // sin(pi/2) = 1
}

// Each point turns rigidly about the root axis z with its ray's phi: distances to the axis and
// heights are kept, the velocity is phidot z x r, and it matches a finite difference of the
// positions (4th order, h = 1e-4 s: error ~1e-14).
TEST(KinematicsFinRay, DeformIsARotationPerRay) {
  FinRayLaw law{RayLaw::polynomial({0.3, 0.2}), RayLaw::polynomial({0.0, 1.0}), 21.4, false, false};
  const std::vector<double> rest{0.01, 0.001, 0.0, 0.02, -0.0005, 0.01, 0.015, 0.0, -0.012, 0.0, 0.0, 0.0};
  std::vector<double> x(rest.size()), v(rest.size());
  const double t = 0.137;
  law.deform(rest, t, x, v);
  for (std::size_t i = 0; i < rest.size(); i += 3) {
    EXPECT_NEAR(std::hypot(x[i], x[i + 1]), std::hypot(rest[i], rest[i + 1]), 1e-15);
    EXPECT_EQ(x[i + 2], rest[i + 2]);
    if (rest[i] == 0 && rest[i + 1] == 0) continue;  // on the root axis: nothing turns
    const double phi = law.angle(ray_angle(rest[i], rest[i + 2]), t);
    EXPECT_NEAR(std::atan2(x[i + 1], x[i]) - std::atan2(rest[i + 1], rest[i]), phi, 1e-14);
  }
  const double h = 1e-4;
  std::vector<double> xs[4], unused(rest.size());
  const double offsets[4] = {-2, -1, 1, 2};
  for (int k = 0; k < 4; ++k) {
    xs[k].resize(rest.size());
    law.deform(rest, t + offsets[k] * h, xs[k], unused);
  }
  for (std::size_t i = 0; i < rest.size(); ++i)
    EXPECT_NEAR((xs[0][i] - 8 * xs[1][i] + 8 * xs[2][i] - xs[3][i]) / (12 * h), v[i], 1e-11);
}

TEST(KinematicsFinRay, RejectsMismatchedArrays) {
  FinRayLaw law;
  std::vector<double> rest(6), out(3);
  EXPECT_THROW(law.deform(rest, 0, out, out), std::invalid_argument);
}

}  // namespace
}  // namespace fish::kinematics

namespace fish::kinematics {
namespace {

// deform_about with the root along z and each point's own ray angle is deform() (fin frame); about
// another axis it is the same motion turned: distances to the axis are kept, and velocities match
// finite differences (4th order, h = 1e-4 s).
TEST(KinematicsFinRay, DeformAboutAnAxis) {
  FinRayLaw law{RayLaw::polynomial({0.3, 0.2}), RayLaw::polynomial({0.0, 1.0}), 21.4, false, false};
  const std::vector<double> rest{0.01, 0.001, 0.002, 0.02, -0.0005, 0.01, 0.015, 0.0, -0.012};
  std::vector<double> angles;
  for (std::size_t i = 0; i < rest.size(); i += 3) angles.push_back(ray_angle(rest[i], rest[i + 2]));
  std::vector<double> a(rest.size()), av(rest.size()), b(rest.size()), bv(rest.size());
  const double z[3] = {0, 0, 1};
  law.deform(rest, 0.2, a, av);
  law.deform_about(z, angles, rest, 0.2, b, bv);
  for (std::size_t i = 0; i < rest.size(); ++i) {
    EXPECT_NEAR(a[i], b[i], 1e-16);
    EXPECT_NEAR(av[i], bv[i], 1e-15);
  }
  const double k[3] = {0.6, 0, 0.8};
  law.deform_about(k, angles, rest, 0.2, b, bv);
  const double h = 1e-4;
  std::vector<double> p[4], unused(rest.size());
  const double offsets[4] = {-2, -1, 1, 2};
  for (int j = 0; j < 4; ++j) {
    p[j].resize(rest.size());
    law.deform_about(k, angles, rest, 0.2 + offsets[j] * h, p[j], unused);
  }
  for (std::size_t i = 0; i < rest.size(); i += 3) {
    auto along = [&](const std::vector<double>& x) { return x[i] * k[0] + x[i + 1] * k[1] + x[i + 2] * k[2]; };
    EXPECT_NEAR(along(b), along(rest), 1e-16);  // turning about k keeps the component along k
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR((p[0][i + c] - 8 * p[1][i + c] + 8 * p[2][i + c] - p[3][i + c]) / (12 * h), bv[i + c], 1e-11);
  }
  FinRayLaw symmetric = law;
  symmetric.symmetric = true;
  EXPECT_EQ(symmetric.angle(-0.3, 0.1), symmetric.angle(0.3, 0.1));
}

}  // namespace
}  // namespace fish::kinematics
