#include "tools/analysis/linear_response.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <unsupported/Eigen/MatrixFunctions>

namespace wiresim::analysis {

FreeResponse SimulateFree(const Eigen::MatrixXd& A, const Eigen::VectorXd& x0, double dt,
                          double t_end) {
  if (!(dt > 0) || !(t_end >= 0)) {
    throw std::invalid_argument("SimulateFree: need dt > 0 and t_end >= 0");
  }
  if (A.rows() != A.cols() || A.rows() != x0.size()) {
    throw std::invalid_argument("SimulateFree: A must be square with the size of x0");
  }
  const auto steps = static_cast<Eigen::Index>(std::llround(t_end / dt));
  const Eigen::MatrixXd Phi = (A * dt).exp();
  FreeResponse out;
  out.t.resize(steps + 1);
  out.x.resize(x0.size(), steps + 1);
  out.t(0) = 0;
  out.x.col(0) = x0;
  for (Eigen::Index k = 1; k <= steps; ++k) {
    out.t(k) = static_cast<double>(k) * dt;  // not accumulated: no drift in the time grid
    out.x.col(k) = Phi * out.x.col(k - 1);
  }
  return out;
}

double SettlingTime(const Eigen::VectorXd& t, const Eigen::VectorXd& y, double final, double band) {
  if (t.size() != y.size()) throw std::invalid_argument("SettlingTime: t and y differ in size");
  for (Eigen::Index k = y.size() - 1; k >= 0; --k) {
    if (std::abs(y(k) - final) > band) {
      return k == y.size() - 1 ? std::numeric_limits<double>::infinity() : t(k);
    }
  }
  return 0.0;
}

}  // namespace wiresim::analysis
