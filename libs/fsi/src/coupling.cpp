#include "fish/fsi/coupling.hpp"

#include <stdexcept>

#include <Eigen/QR>

namespace fish::fsi {

LoadAccelerator::LoadAccelerator(Method method, double relaxation) : method_(method), relaxation_(relaxation) {}

LoadAccelerator::Method LoadAccelerator::parse(const std::string& name) {
  if (name == "iqn-ils") return Method::iqn_ils;
  if (name == "aitken") return Method::aitken;
  throw std::invalid_argument("unknown coupling method '" + name + "' (aitken, iqn-ils)");
}

void LoadAccelerator::start_step() {
  residuals_.clear();
  answers_.clear();
  omega_ = relaxation_;
}

Eigen::VectorXd LoadAccelerator::next(const Eigen::VectorXd& x, const Eigen::VectorXd& h) {
  const Eigen::VectorXd r = h - x;
  Eigen::VectorXd out;
  if (residuals_.empty()) {
    out = x + relaxation_ * r;
  } else if (method_ == Method::aitken) {
    const Eigen::VectorXd dr = r - residuals_.back();
    const double d2 = dr.squaredNorm();
    if (d2 > 0) omega_ = -omega_ * residuals_.back().dot(dr) / d2;
    out = x + omega_ * r;
  } else {
    const auto n = static_cast<Eigen::Index>(residuals_.size());
    Eigen::MatrixXd V(r.size(), n), W(r.size(), n);
    for (Eigen::Index i = 0; i < n; ++i) {
      V.col(i) = r - residuals_[static_cast<std::size_t>(i)];
      W.col(i) = h - answers_[static_cast<std::size_t>(i)];
    }
    const Eigen::VectorXd c = V.colPivHouseholderQr().solve(-r);
    out = h + W * c;
  }
  residuals_.push_back(r);
  answers_.push_back(h);
  return out;
}

}  // namespace fish::fsi
