#include "fish/fsi/tree_added_mass.hpp"

#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "fish/geometry/potential_flow.hpp"

namespace fish::fsi {

namespace {

// The unskewed vector of a skew-symmetric matrix: vee(skew(v)) = v.
mbd::Vec3 vee(const mbd::Mat3& s) { return {s(2, 1), s(0, 2), s(1, 0)}; }

// Principal axes (columns, a right-handed frame) and moments of a central inertia. 2D: z stays the
// third axis and the in-plane pair comes from the xy block.
void principal(int dimension, const mbd::Mat3& inertia, mbd::Mat3& axes, mbd::Vec3& moments) {
  axes.setIdentity();
  if (dimension == 2) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> e(inertia.topLeftCorner<2, 2>());
    axes.topLeftCorner<2, 2>() = e.eigenvectors();
    moments = {e.eigenvalues()(0), e.eigenvalues()(1), e.eigenvalues().sum()};
  } else {
    Eigen::SelfAdjointEigenSolver<mbd::Mat3> e(inertia);
    axes = e.eigenvectors();
    moments = e.eigenvalues();
  }
  if (axes.determinant() < 0) axes.col(1) = -axes.col(1);
}

}  // namespace

mbd::Mat6 tree_added_mass_excess(const mbd::Model& model, const mbd::Data& data, const std::vector<mbd::Mat6>& body_estimates,
                                 int dimension, double rho) {
  mbd::check_sizes(model, data);
  if (body_estimates.size() != static_cast<std::size_t>(model.size()))
    throw std::invalid_argument("tree_added_mass_excess: " + std::to_string(body_estimates.size()) + " estimates for " +
                                std::to_string(model.size()) + " bodies");
  if (model.size() < 2) return mbd::Mat6::Zero();
  // The tree's spatial inertia and the sum of the bodies' estimates, at the reference origin (eq. 3.21's shift).
  mbd::Mat6 inertia = mbd::Mat6::Zero(), sum = mbd::Mat6::Zero();
  const mbd::Placement to_reference = data.pose[0].inverse();
  for (int k = 0; k < model.size(); ++k) {
    const mbd::Placement p = to_reference * data.pose[k];
    inertia += mbd::inertia_to_parent(p, model.bodies[k].spatial_inertia);
    sum += mbd::inertia_to_parent(p, body_estimates[k]);
  }
  // Mass, centre and central inertia from [[m 1, -m c^], [m c^, I_O]] (eq. 3.19).
  const double mass = inertia(0, 0);
  if (!(mass > 0)) return mbd::Mat6::Zero();
  const mbd::Vec3 centre = vee(inertia.bottomLeftCorner<3, 3>()) / mass;
  const mbd::Mat3 central = inertia.bottomRightCorner<3, 3>() - mass * (centre.dot(centre) * mbd::Mat3::Identity() - centre * centre.transpose());
  mbd::Mat3 axes;
  mbd::Vec3 moments;
  principal(dimension, central, axes, moments);
  std::array<double, 3> semi;
  if (!potential_flow::equivalent_semi_axes(dimension, mass, moments(0), moments(1), moments(2), semi)) return mbd::Mat6::Zero();
  const auto am = dimension == 2 ? potential_flow::ellipse(rho, semi[0], semi[1]) : potential_flow::ellipsoid(rho, semi[0], semi[1], semi[2]);
  mbd::Mat6 at_centre = mbd::Mat6::Zero();
  for (int i = 0; i < 3; ++i) at_centre(i, i) = am.translation[static_cast<std::size_t>(i)], at_centre(3 + i, 3 + i) = am.rotation[static_cast<std::size_t>(i)];
  mbd::Placement ellipse;
  ellipse.rotation = axes;
  ellipse.translation = centre;
  mbd::Mat6 excess = mbd::inertia_to_parent(ellipse, at_centre) - sum;
  excess = 0.5 * (excess + excess.transpose()).eval();
  // Keep the positive part.
  Eigen::SelfAdjointEigenSolver<mbd::Mat6> e(excess);
  const mbd::Vec6 kept = e.eigenvalues().cwiseMax(0.0);
  return e.eigenvectors() * kept.asDiagonal() * e.eigenvectors().transpose();
}

}  // namespace fish::fsi
