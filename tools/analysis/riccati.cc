#include "tools/analysis/riccati.h"

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/analysis/linear_systems.h"

// LAPACK, Fortran calling convention: everything by pointer, LOGICAL is a 4-byte int, and each
// CHARACTER argument carries a hidden length appended after the visible arguments (gfortran).
extern "C" {
using LapackSelect2 = int (*)(const double* wr, const double* wi);
void dgees_(const char* jobvs, const char* sort, LapackSelect2 select, const int* n, double* a,
            const int* lda, int* sdim, double* wr, double* wi, double* vs, const int* ldvs,
            double* work, const int* lwork, int* bwork, int* info, std::size_t jobvs_len,
            std::size_t sort_len);
void dgebal_(const char* job, const int* n, double* a, const int* lda, int* ilo, int* ihi,
             double* scale, int* info, std::size_t job_len);
}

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

// dgees' SELECT: true for the eigenvalues to be ordered first, the open left half-plane.
int SelectStable(const double* wr, const double* /*wi*/) { return *wr < 0.0 ? 1 : 0; }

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
  int ilo = 0, ihi = 0, info = 0;
  std::vector<double> scale(n2);
  dgebal_("S", &n2, H.data(), &n2, &ilo, &ihi, scale.data(), &info, 1);
  if (info != 0) throw std::runtime_error("SolveCare: dgebal failed, info " + std::to_string(info));
  const double h_norm = std::max(H.cwiseAbs().colwise().sum().maxCoeff(), kEps);

  // Ordered real Schur form: H_b U = U T with the left-half-plane eigenvalues leading.
  int sdim = 0;
  std::vector<double> wr(n2), wi(n2);
  Eigen::MatrixXd U(n2, n2);
  std::vector<int> bwork(n2);
  int lwork = -1;
  double work_query = 0;
  dgees_("V", "S", &SelectStable, &n2, H.data(), &n2, &sdim, wr.data(), wi.data(), U.data(), &n2,
         &work_query, &lwork, bwork.data(), &info, 1, 1);
  lwork = std::max(static_cast<int>(work_query), 3 * n2);
  std::vector<double> work(lwork);
  dgees_("V", "S", &SelectStable, &n2, H.data(), &n2, &sdim, wr.data(), wi.data(), U.data(), &n2,
         work.data(), &lwork, bwork.data(), &info, 1, 1);
  if (info > 0 && info <= n2) {
    throw std::runtime_error(
        "SolveCare: the QR algorithm failed to compute the Hamiltonian's "
        "eigenvalues (dgees info " +
        std::to_string(info) + ")");
  }
  if (info == n2 + 1) {
    throw std::runtime_error(
        "SolveCare: the Hamiltonian's eigenvalues could not be reordered "
        "(too close to each other); no reliable stable subspace");
  }
  if (info != 0 && info != n2 + 2) {
    throw std::runtime_error("SolveCare: dgees failed, info " + std::to_string(info));
  }

  double min_abs_re = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n2; ++i) min_abs_re = std::min(min_abs_re, std::abs(wr[i]));
  if (min_abs_re <= kAxisTol * h_norm) {
    throw std::runtime_error(
        "SolveCare: the Hamiltonian has eigenvalues on the imaginary axis (smallest |Re| " +
        Sci(min_abs_re) + " against ||H|| " + Sci(h_norm) +
        "): (A, B) is not stabilizable or (Q, A) not detectable on the axis; no stabilizing "
        "solution exists");
  }
  // info n2+2: rounding moved a reordered eigenvalue across the axis, so the leading block is
  // not the stable one any more; treat like a wrong count.
  if (info == n2 + 2 || sdim != n) {
    throw std::runtime_error("SolveCare: " + std::to_string(sdim) +
                             " stable Hamiltonian eigenvalues selected where " + std::to_string(n) +
                             " are needed; no stabilizing solution");
  }

  // Stable subspace of the unbalanced H, then an orthonormal basis of it, so that the
  // conditioning of U11 measures the size of P and nothing else.
  Eigen::MatrixXd V =
      Eigen::Map<const Eigen::VectorXd>(scale.data(), n2).asDiagonal() * U.leftCols(n);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(V);
  V = qr.householderQ() * Eigen::MatrixXd::Identity(n2, n);
  const Eigen::MatrixXd U11 = V.topRows(n);
  const Eigen::MatrixXd U21 = V.bottomRows(n);

  // P U11 = U21, i.e. U11' P' = U21'.
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(U11.transpose());
  const double rcond = lu.rcond();
  if (!(rcond > kSingularRcond)) {
    throw std::runtime_error("SolveCare: U11 of the stable subspace is singular (rcond " +
                             Sci(rcond) + "): (A, B) is not stabilizable, no stabilizing solution");
  }
  const Eigen::MatrixXd P_solved = lu.solve(U21.transpose()).transpose();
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
