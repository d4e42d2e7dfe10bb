#include "blocks/linear_realization.h"

#include <cmath>
#include <string>

#include "engine/value.h"

namespace wiresim {
namespace {

// Parlett-Reinsch balancing by powers of two (exact in floating point): x = S z with S diagonal,
// so that the rows and columns of [S^-1 A S, S^-1 B; C S, D] have comparable norms. A companion
// matrix of a high-order polynomial (PadeDelay of order 10) has coefficients spread over twelve
// decades; its raw canonical states do too, and the solver's absolute tolerance then means nothing
// for the small ones. Balanced, the states have comparable magnitudes. The transfer function is
// unchanged: A' = S^-1 A S, B' = S^-1 B, C' = C S.
void Balance(LinearRealization& sys) {
  const Eigen::Index n = sys.A.rows();
  constexpr double kRadix = 2, kRadix2 = kRadix * kRadix;
  for (bool done = false; !done;) {
    done = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = 0, r = 0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j == i) continue;
        c += std::abs(sys.A(j, i));
        r += std::abs(sys.A(i, j));
      }
      // The input and output couplings count too, so that a state is neither tiny (a large C
      // amplifying its error) nor huge.
      c += sys.C.col(i).cwiseAbs().sum();
      r += sys.B.row(i).cwiseAbs().sum();
      if (c == 0 || r == 0) continue;
      const double s = c + r;
      double f = 1, g = r / kRadix;
      while (c < g) {
        f *= kRadix;
        c *= kRadix2;
      }
      g = r * kRadix;
      while (c > g) {
        f /= kRadix;
        c /= kRadix2;
      }
      if ((c + r) / f < 0.95 * s) {
        done = false;
        sys.A.row(i) /= f;
        sys.A.col(i) *= f;
        sys.B.row(i) /= f;
        sys.C.col(i) *= f;
      }
    }
  }
}

// Reads matrix parameter `name`, which must have `rows` rows and `cols` columns (-1: any). A
// flat list reads as one row, or as one column when only that fits; a scalar is 1x1.
Eigen::MatrixXd ReadShaped(const BlockParams& p, const std::string& name, int rows, int cols,
                           const std::string& rule) {
  const Value& v = p.Numeric(name);
  Eigen::MatrixXd m = v.matrix();
  if (v.is_vector()) {
    Eigen::MatrixXd row = m.transpose();
    bool row_fits = (rows < 0 || rows == 1) && (cols < 0 || cols == row.cols());
    m = row_fits ? row : m;
  }
  bool fits = (rows < 0 || m.rows() == rows) && (cols < 0 || m.cols() == cols);
  if (!fits) {
    std::string want = (rows < 0 ? std::string("?") : std::to_string(rows)) + "x" +
                       (cols < 0 ? std::string("?") : std::to_string(cols));
    throw ParamError(name, "expected a " + want + " matrix (" + rule + "), got " + v.ShapeName());
  }
  return m;
}

}  // namespace

// A single-input single-output transfer function num(s)/den(s), coefficients in descending
// powers of s, as a (balanced) controllable canonical realisation with deg den states:
//
//   den normalised so that den[0] = 1: s^n + a1 s^(n-1) + ... + an
//   num padded to n+1 coefficients b0 ... bn;  D = b0,  c_i = b_i - b0 a_i
//   A = [-a1 -a2 ... -an; I 0],  B = e1,  C = [c1 ... cn]
//
// Throws ParamError(num_param / den_param) for an improper or malformed function.
LinearRealization RealizeTransferFunction(Eigen::VectorXd num, const Eigen::VectorXd& den,
                                          const std::string& num_param,
                                          const std::string& den_param) {
  if (den.size() == 0) throw ParamError(den_param, "the denominator has no coefficients");
  // An empty list is a typing slip, not a zero transfer function (that is written [0]).
  if (num.size() == 0)
    throw ParamError(num_param, "the numerator has no coefficients (write [0] for zero)");
  if (den[0] == 0)
    throw ParamError(den_param, "the leading coefficient of the denominator (of s^" +
                                    std::to_string(den.size() - 1) + ") must not be zero");
  // Leading zeros of the numerator do not raise its degree.
  Eigen::Index lead = 0;
  while (lead < num.size() && num[lead] == 0) ++lead;
  num = num.tail(num.size() - lead).eval();
  const Eigen::Index n = den.size() - 1;
  const Eigen::Index deg_num = num.size() - 1;  // -1 for a zero numerator
  if (deg_num > n)
    throw ParamError(num_param, "the transfer function is improper: the numerator has degree " +
                                    std::to_string(deg_num) + " but the denominator degree " +
                                    std::to_string(n) + " (a proper one has deg num <= deg den)");
  Eigen::VectorXd a = den / den[0];
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n + 1);
  if (num.size() > 0) b.tail(num.size()) = num / den[0];

  LinearRealization sys;
  sys.A = Eigen::MatrixXd::Zero(n, n);
  sys.B = Eigen::MatrixXd::Zero(n, 1);
  sys.C = Eigen::MatrixXd::Zero(1, n);
  sys.D = Eigen::MatrixXd::Constant(1, 1, b[0]);
  for (Eigen::Index i = 0; i < n; ++i) {
    sys.A(0, i) = -a[i + 1];
    if (i > 0) sys.A(i, i - 1) = 1;
    sys.C(0, i) = b[i + 1] - b[0] * a[i + 1];
  }
  if (n > 0) sys.B(0, 0) = 1;
  Balance(sys);
  return sys;
}

std::vector<ParamSpec> StateSpaceParams() {
  auto matrix = [](const char* name, const char* description) {
    return ParamSpec{
        .name = name, .kind = ParamKind::kMatrix, .required = true, .description = description};
  };
  return {matrix("A", "state matrix, n x n"),
          matrix("B", "input matrix, n x m"),
          matrix("C", "output matrix, p x n"),
          matrix("D", "feedthrough matrix, p x m (0: zeros)"),
          {.name = "initial",
           .kind = ParamKind::kNumeric,
           .default_value = "0",
           .description = "the initial state: n values, or a scalar for every state"}};
}

LinearRealization ReadStateSpace(const BlockParams& p) {
  LinearRealization sys;
  const Value& a = p.Numeric("A");
  if (a.rows() != a.cols() || a.is_vector())
    throw ParamError("A", "expected a square n x n matrix, got " + a.ShapeName());
  const int n = a.rows();
  sys.A = a.matrix();
  sys.B = ReadShaped(
      p, "B", n, -1,
      "n x m: one row per state, A being " + std::to_string(n) + "x" + std::to_string(n));
  const int m = static_cast<int>(sys.B.cols());
  sys.C = ReadShaped(p, "C", -1, n, "p x n: one column per state");
  const int rows = static_cast<int>(sys.C.rows());
  const Value& d = p.Numeric("D");
  if (d.is_scalar() && d.scalar() == 0) {
    sys.D = Eigen::MatrixXd::Zero(rows, m);  // D: 0 means no feedthrough, whatever the shape
  } else {
    sys.D =
        ReadShaped(p, "D", rows, m,
                   "p x m: one row per output (rows of C), one column per input (columns of B)");
  }
  return sys;
}

Eigen::VectorXd StateSpaceInitial(const BlockParams& p, int n) {
  const Value& v = p.Numeric("initial");
  if (v.is_scalar()) return Eigen::VectorXd::Constant(n, v.scalar());
  if (v.is_matrix() || v.size() != n)
    throw ParamError("initial", "expected " + std::to_string(n) +
                                    " initial states (one per row of A), got " + v.ShapeName());
  return v.vector();
}

}  // namespace wiresim
