#include "tools/analysis/riccati.h"

#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "tools/analysis/linear_systems.h"

#include <Eigen/Eigenvalues>

namespace wiresim::analysis {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// An eigenvalue counts as on the imaginary axis when |Re| <= kAxisTol * ||H||_1 (balanced H).
// A simple eigenvalue exactly on the axis moves by about eps * ||H||, a defective double one
// (a typical uncontrollable integrator) by about sqrt(eps) * ||H|| = 1.5e-8 ||H||; the tolerance
// sits above both. Genuine closed-loop poles are many orders of magnitude further out.
constexpr double kAxisTol = 1e-7;
// U11 (of an orthonormal basis) has reciprocal condition 1/sqrt(1 + ||P||^2)-ish: below this,
// P would exceed 1e12 and carry no correct digits, and U11 is treated as singular.
constexpr double kSingularRcond = 1e-12;
// The residual check only catches gross failure; a healthy solve leaves about 1e-15.
constexpr double kResidualTol = 1e-6;

// std::to_string prints fixed-point, which shows 1e-17 as 0.000000.
std::string Sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// Diagonal balancing by powers of 2 (Parlett and Reinsch, as LAPACK's dgebal with job 'S'):
// H is replaced by D^-1 H D, with D returned, until every row and column have comparable
// off-diagonal norms. Exact in floating point, so it changes no eigenvalue, only their
// sensitivity.
Eigen::VectorXd Balance(Eigen::MatrixXd& H) {
  const Eigen::Index n = H.rows();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  for (bool converged = false; !converged;) {
    converged = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double c = H.col(i).cwiseAbs().sum() - std::abs(H(i, i));
      const double r = H.row(i).cwiseAbs().sum() - std::abs(H(i, i));
      if (c == 0 || r == 0) continue;
      double f = 1;
      const double s = c + r;
      double cc = c, rr = r;
      while (cc < rr / 2) cc *= 2, rr /= 2, f *= 2;
      while (cc >= rr * 2) cc /= 2, rr *= 2, f /= 2;
      if (cc + rr < 0.95 * s) {  // worth it
        converged = false;
        d(i) *= f;
        H.row(i) /= f;
        H.col(i) *= f;
      }
    }
  }
  return d;
}

// Swaps the adjacent diagonal entries k, k+1 of the upper triangular T by a unitary similarity
// (LAPACK's ztrexc for one step): the rotation whose first column is the eigenvector of the
// 2 x 2 block for T(k+1,k+1). Q accumulates the transformation.
void SwapAdjacent(Eigen::MatrixXcd& T, Eigen::MatrixXcd& Q, Eigen::Index k) {
  const std::complex<double> t11 = T(k, k), t22 = T(k + 1, k + 1);
  Eigen::JacobiRotation<std::complex<double>> g;
  g.makeGivens(T(k, k + 1), t22 - t11);  // G^* [t12; t22 - t11] = [r; 0]
  T.applyOnTheLeft(k, k + 1, g.adjoint());
  T.applyOnTheRight(k, k + 1, g);
  Q.applyOnTheRight(k, k + 1, g);
  T(k, k) = t22;
  T(k + 1, k + 1) = t11;
  T(k + 1, k) = 0;
}

// Reorders the Schur form H = Q T Q^* so that the eigenvalues with negative real part come
// first (a stable bubble sort of adjacent swaps); returns how many there are.
int OrderStableFirst(Eigen::MatrixXcd& T, Eigen::MatrixXcd& Q) {
  const Eigen::Index n = T.rows();
  int stable = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (T(i, i).real() >= 0) continue;
    for (Eigen::Index k = i - 1; k >= stable; --k) SwapAdjacent(T, Q, k);
    ++stable;
  }
  return stable;
}

void CheckDimensions(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& R) {
  const Eigen::Index n = A.rows(), m = B.cols();
  auto fail = [](const std::string& what) { throw std::invalid_argument("SolveCare: " + what); };
  if (n == 0 || A.cols() != n) fail("A must be square and non-empty");
  if (B.rows() != n || m == 0) fail("B must have as many rows as A and at least one column");
  if (Q.rows() != n || Q.cols() != n) fail("Q must be n x n, the size of A");
  if (R.rows() != m || R.cols() != m) fail("R must be m x m, m the number of columns of B");
  if (!A.allFinite() || !B.allFinite() || !Q.allFinite() || !R.allFinite()) {
    fail("A, B, Q and R must be finite");
  }
  if ((Q - Q.transpose()).norm() > 1e-12 * std::max(1.0, Q.norm())) fail("Q must be symmetric");
  if ((R - R.transpose()).norm() > 1e-12 * std::max(1.0, R.norm())) fail("R must be symmetric");
}

}  // namespace

Eigen::MatrixXd SolveCare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                          const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  CheckDimensions(A, B, Q, R);
  const int n = static_cast<int>(A.rows());
  const int n2 = 2 * n;

  Eigen::LLT<Eigen::MatrixXd> r_llt(R);
  if (r_llt.info() != Eigen::Success) {
    throw std::invalid_argument("SolveCare: R must be positive definite");
  }
  // G = B R^-1 B', through the Cholesky factor rather than an inverse.
  const Eigen::MatrixXd Rinv_Bt = r_llt.solve(B.transpose());
  Eigen::MatrixXd G = B * Rinv_Bt;
  G = 0.5 * (G + G.transpose());

  Eigen::MatrixXd H(n2, n2);
  H << A, -G, -0.5 * (Q + Q.transpose()), -A.transpose();

  // Balance: H_b = D^-1 H D with D diagonal (scaling only, no permutation, so the stable
  // subspace of H is D times that of H_b). This evens out badly scaled states and weights.
  const Eigen::VectorXd scale = Balance(H);
  const double h_norm = std::max(H.cwiseAbs().colwise().sum().maxCoeff(), kEps);

  // Complex Schur form H_b = U T U^* (Eigen's QR algorithm), reordered with the
  // left-half-plane eigenvalues leading. The stable subspace of a real matrix is closed under
  // conjugation, so P comes out real to rounding.
  Eigen::ComplexSchur<Eigen::MatrixXd> schur(H);
  if (schur.info() != Eigen::Success) {
    throw std::runtime_error(
        "SolveCare: the QR algorithm failed to compute the Hamiltonian's eigenvalues");
  }
  Eigen::MatrixXcd T = schur.matrixT();
  Eigen::MatrixXcd U = schur.matrixU();
  double min_abs_re = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n2; ++i) min_abs_re = std::min(min_abs_re, std::abs(T(i, i).real()));
  if (min_abs_re <= kAxisTol * h_norm) {
    throw std::runtime_error(
        "SolveCare: the Hamiltonian has eigenvalues on the imaginary axis (smallest |Re| " +
        Sci(min_abs_re) + " against ||H|| " + Sci(h_norm) +
        "): (A, B) is not stabilizable or (Q, A) not detectable on the axis; no stabilizing "
        "solution exists");
  }
  const int sdim = OrderStableFirst(T, U);
  if (sdim != n) {
    throw std::runtime_error("SolveCare: " + std::to_string(sdim) +
                             " stable Hamiltonian eigenvalues where " + std::to_string(n) +
                             " are needed; no stabilizing solution");
  }

  // Stable subspace of the unbalanced H, then an orthonormal basis of it, so that the
  // conditioning of U11 measures the size of P and nothing else.
  Eigen::MatrixXcd V = scale.cast<std::complex<double>>().asDiagonal() * U.leftCols(n);
  Eigen::HouseholderQR<Eigen::MatrixXcd> qr(V);
  V = qr.householderQ() * Eigen::MatrixXcd::Identity(n2, n);
  const Eigen::MatrixXcd U11 = V.topRows(n);
  const Eigen::MatrixXcd U21 = V.bottomRows(n);

  // P U11 = U21, i.e. U11^T P^T = U21^T.
  Eigen::PartialPivLU<Eigen::MatrixXcd> lu(U11.transpose());
  const double rcond = lu.rcond();
  if (!(rcond > kSingularRcond)) {
    throw std::runtime_error("SolveCare: U11 of the stable subspace is singular (rcond " +
                             Sci(rcond) + "): (A, B) is not stabilizable, no stabilizing solution");
  }
  const Eigen::MatrixXd P_solved = lu.solve(U21.transpose()).transpose().real();
  // Into a new matrix: assigned to P_solved itself, the expression would read entries it has
  // already overwritten (Eigen does not guard transpose aliasing inside a sum), leaving
  // P(i,j) = 3/4 P_ij + 1/4 P_ji. a + b == b + a in floating point, so P is exactly symmetric.
  const Eigen::MatrixXd P = 0.5 * (P_solved + P_solved.transpose());

  const double residual = CareRelativeResidual(A, B, Q, R, P);
  if (!(residual <= kResidualTol)) {
    throw std::runtime_error(
        "SolveCare: the computed solution fails the residual check "
        "(relative residual " +
        Sci(residual) + ")");
  }
  return P;
}

double CareRelativeResidual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                            const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                            const Eigen::MatrixXd& P) {
  const Eigen::MatrixXd AtP = A.transpose() * P;
  const Eigen::MatrixXd PA = P * A;
  const Eigen::MatrixXd PB = P * B;
  const Eigen::MatrixXd PGP = PB * R.llt().solve(PB.transpose());
  const double res = (AtP + PA - PGP + Q).norm();
  const double size = AtP.norm() + PA.norm() + PGP.norm() + Q.norm();
  return size > 0 ? res / size : res;
}

LqrResult Lqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
              const Eigen::MatrixXd& R) {
  LqrResult out;
  out.P = SolveCare(A, B, Q, R);
  out.K = R.llt().solve(B.transpose() * out.P);
  out.closed_loop_poles = Poles(A - B * out.K);
  return out;
}

}  // namespace wiresim::analysis
