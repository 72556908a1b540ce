// Implicit coupling: the loads of a step are the fixed point x = H(x) of "MBD step with loads x,
// then the backend's loads for the motion that gives". Each sub-iteration proposes the next loads
// from the last ones (x_k) and the backend's answer (H(x_k)):
//   Aitken: x_{k+1} = x_k + w_k r_k, r_k = H(x_k) - x_k, w_k = -w_{k-1} r_{k-1}.(r_k - r_{k-1}) / |r_k - r_{k-1}|^2
//   IQN-ILS (Degroote, Bathe and Vierendeels 2009): x_{k+1} = H(x_k) + W c, c = argmin |V c + r_k|,
//           V = [r_k - r_i], W = [H(x_k) - H(x_i)] over this step's earlier iterations i.
// The first sub-iteration of each step is relaxed by w_0.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace fish::fsi {

class LoadAccelerator {
 public:
  enum class Method { iqn_ils, aitken };
  LoadAccelerator(Method method, double relaxation);
  static Method parse(const std::string& name);

  void start_step();  // forget this step's history
  // x: the loads used (x_k); h: the backend's loads for them (H(x_k)). Returns x_{k+1}.
  Eigen::VectorXd next(const Eigen::VectorXd& x, const Eigen::VectorXd& h);

 private:
  Method method_;
  double relaxation_, omega_ = 0;
  std::vector<Eigen::VectorXd> residuals_, answers_;
};

}  // namespace fish::fsi
