// The continuous-time algebraic Riccati equation and the LQR gain built on it.
#pragma once

#include <Eigen/Dense>

namespace wiresim::analysis {

// Solves A'P + PA - P B R^-1 B' P + Q = 0 for the stabilizing solution P (symmetric, and
// A - B R^-1 B' P Hurwitz). A is n x n, B n x m, Q n x n symmetric, R m x m symmetric positive
// definite.
//
// Method: the n-dimensional stable invariant subspace of the Hamiltonian
//   H = [A, -B R^-1 B'; -Q, -A'],
// taken from an ordered complex Schur form H U = U T (Eigen's ComplexSchur, then adjacent
// Givens swaps that bring the stable eigenvalues first, as LAPACK's ztrsen does), after
// diagonal balancing of H by powers of 2 (as LAPACK's dgebal 'S'). With [U11; U21] an
// orthonormal basis of the first n Schur vectors, P = Re(U21 U11^-1), computed by an LU solve
// and then symmetrised. Eigen only: no LAPACK, so `wiresim run` need not load it.
//
// Throws std::invalid_argument on inconsistent dimensions or R not positive definite, and
// std::runtime_error when no stabilizing solution can be computed: the Hamiltonian has
// eigenvalues on (or numerically at) the imaginary axis, which happens when (A, B) has an
// uncontrollable or (Q, A) an unobservable mode there; fewer than n stable eigenvalues were
// selected; U11 is singular (typically (A, B) not stabilizable); or the result fails its own
// residual check.
Eigen::MatrixXd SolveCare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                          const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

// ||A'P + PA - P B R^-1 B' P + Q||_F divided by the sum of the Frobenius norms of its terms, so
// that it measures the error relative to the sizes being cancelled.
double CareRelativeResidual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                            const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                            const Eigen::MatrixXd& P);

struct LqrResult {
  Eigen::MatrixXd K;                   // m x n optimal gain, u = -K x; K = R^-1 B' P
  Eigen::MatrixXd P;                   // the stabilizing Riccati solution
  Eigen::VectorXcd closed_loop_poles;  // eig(A - B K), sorted by real part, then imaginary part
};

// Infinite-horizon LQR for x' = A x + B u minimising the integral of x'Qx + u'Ru.
// Throws as SolveCare does.
LqrResult Lqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
              const Eigen::MatrixXd& R);

}  // namespace wiresim::analysis
