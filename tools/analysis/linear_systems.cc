#include "tools/analysis/linear_systems.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <Eigen/Eigenvalues>

namespace wiresim::analysis {
namespace {

// Polynomials in ascending powers inside this file (index = power), descending at the API.
using Ascending = std::vector<double>;

Eigen::VectorXd ToDescending(const Ascending& a) {
  Eigen::VectorXd d(static_cast<Eigen::Index>(a.size()));
  for (std::size_t k = 0; k < a.size(); ++k) d(static_cast<Eigen::Index>(a.size() - 1 - k)) = a[k];
  return d;
}

void SortPoles(Eigen::VectorXcd& z) {
  std::sort(z.data(), z.data() + z.size(), [](std::complex<double> a, std::complex<double> b) {
    if (a.real() != b.real()) return a.real() < b.real();
    return a.imag() < b.imag();
  });
}

}  // namespace

Eigen::VectorXd CharacteristicPolynomial(const Eigen::MatrixXd& A) {
  if (A.rows() != A.cols()) throw std::invalid_argument("CharacteristicPolynomial: A not square");
  const Eigen::Index n = A.rows();
  if (n == 0) return Eigen::VectorXd::Ones(1);
  // An orthogonal similarity to upper Hessenberg form keeps the eigenvalues and is
  // backward stable; below n = 3 the matrix is Hessenberg already and is used as given.
  Eigen::MatrixXd H = A;
  if (n >= 3) H = Eigen::HessenbergDecomposition<Eigen::MatrixXd>(A).matrixH();

  // La Budde: p_k = det(sI - H[0..k)) from the expansion along the last column,
  //   p_k = (s - h_{k-1,k-1}) p_{k-1}
  //         - sum_{m=1}^{k-1} h_{k-1-m,k-1} (h_{k-1,k-2} ... h_{k-m,k-m-1}) p_{k-1-m}.
  std::vector<Ascending> p(n + 1);
  p[0] = {1.0};
  for (Eigen::Index k = 1; k <= n; ++k) {
    Ascending& pk = p[k];
    pk.assign(k + 1, 0.0);
    const Ascending& prev = p[k - 1];
    for (Eigen::Index j = 0; j < k; ++j) {
      pk[j + 1] += prev[j];
      pk[j] -= H(k - 1, k - 1) * prev[j];
    }
    double subdiag_product = 1.0;
    for (Eigen::Index m = 1; m <= k - 1; ++m) {
      subdiag_product *= H(k - m, k - m - 1);
      const double c = H(k - 1 - m, k - 1) * subdiag_product;
      if (c == 0.0) continue;
      const Ascending& q = p[k - 1 - m];
      for (std::size_t j = 0; j < q.size(); ++j) pk[j] -= c * q[j];
    }
  }
  return ToDescending(p[n]);
}

Eigen::VectorXcd Poles(const Eigen::MatrixXd& A) {
  if (A.rows() != A.cols()) throw std::invalid_argument("Poles: A not square");
  if (A.rows() == 0) return Eigen::VectorXcd(0);
  Eigen::VectorXcd z = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
  SortPoles(z);
  return z;
}

bool IsHurwitz(const Eigen::VectorXcd& poles) {
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    if (!(poles(i).real() < 0)) return false;
  }
  return true;
}

Eigen::VectorXcd Roots(const Eigen::VectorXd& p) {
  Eigen::Index lead = 0;
  while (lead < p.size() && p(lead) == 0.0) ++lead;
  const Eigen::Index deg = p.size() - lead - 1;
  if (deg <= 0) return Eigen::VectorXcd(0);
  // Companion matrix: first row -p(1..)/p(0), ones on the subdiagonal.
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(deg, deg);
  for (Eigen::Index j = 0; j < deg; ++j) C(0, j) = -p(lead + 1 + j) / p(lead);
  for (Eigen::Index i = 1; i < deg; ++i) C(i, i - 1) = 1.0;
  return Poles(C);
}

double PoleSetDistance(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  std::vector<bool> used(b.size(), false);
  double worst = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    Eigen::Index best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < b.size(); ++j) {
      if (used[j]) continue;
      const double d = std::abs(a(i) - b(j));
      if (d < best_d) best_d = d, best = j;
    }
    used[best] = true;
    worst = std::max(worst, best_d);
  }
  return worst;
}

std::complex<double> EvaluatePolynomial(const Eigen::VectorXd& p, std::complex<double> s) {
  std::complex<double> v = 0.0;
  for (Eigen::Index k = 0; k < p.size(); ++k) v = v * s + p(k);  // Horner
  return v;
}

TransferFunction SsToTf(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        const Eigen::MatrixXd& C, const Eigen::MatrixXd& D, int output, int input) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || B.rows() != n || C.cols() != n || D.rows() != C.rows() ||
      D.cols() != B.cols()) {
    throw std::invalid_argument("SsToTf: inconsistent dimensions of A, B, C, D");
  }
  if (input < 0 || input >= B.cols() || output < 0 || output >= C.rows()) {
    throw std::invalid_argument("SsToTf: input or output index out of range");
  }
  TransferFunction tf;
  tf.den = CharacteristicPolynomial(A);
  const Eigen::VectorXd perturbed = CharacteristicPolynomial(A - B.col(input) * C.row(output));
  const double d = D(output, input);
  Eigen::VectorXd num = perturbed - tf.den + d * tf.den;

  const double scale = std::max({perturbed.cwiseAbs().maxCoeff(), tf.den.cwiseAbs().maxCoeff(),
                                 std::abs(d) * tf.den.cwiseAbs().maxCoeff()});
  for (Eigen::Index k = 0; k < num.size(); ++k) {
    if (std::abs(num(k)) <= kTfZeroTol * scale) num(k) = 0.0;
  }
  Eigen::Index lead = 0;
  while (lead < num.size() - 1 && num(lead) == 0.0) ++lead;
  tf.num = num.tail(num.size() - lead);
  return tf;
}

std::string FormatComplex(std::complex<double> z, int digits) {
  std::ostringstream os;
  os << std::setprecision(digits);
  const double re = z.real() == 0.0 ? 0.0 : z.real();  // no "-0"
  if (std::abs(z.imag()) <= 1e-12 * std::abs(z)) {
    os << re;
  } else {
    os << re << (z.imag() < 0 ? " - " : " + ") << std::abs(z.imag()) << "i";
  }
  return os.str();
}

std::string FormatPolynomial(const Eigen::VectorXd& p, int digits, const std::string& var) {
  std::ostringstream os;
  os << std::setprecision(digits);
  bool first = true;
  const Eigen::Index deg = p.size() - 1;
  for (Eigen::Index k = 0; k <= deg; ++k) {
    const double c = p(k);
    if (c == 0.0) continue;
    const Eigen::Index power = deg - k;
    if (first) {
      if (c < 0) os << "-";
    } else {
      os << (c < 0 ? " - " : " + ");
    }
    const double mag = std::abs(c);
    if (mag != 1.0 || power == 0) {
      os << mag;
      if (power > 0) os << " ";
    }
    if (power >= 1) os << var;
    if (power >= 2) os << "^" << power;
    first = false;
  }
  if (first) os << "0";
  return os.str();
}

std::string FormatTransferFunction(const TransferFunction& tf, int digits) {
  // Appended piecewise: "(" + std::string&& trips GCC 12's -Wrestrict false positive.
  std::string out = "(";
  out += FormatPolynomial(tf.num, digits);
  out += ") / (";
  out += FormatPolynomial(tf.den, digits);
  out += ")";
  return out;
}

}  // namespace wiresim::analysis
