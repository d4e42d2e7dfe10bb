// Linear time-invariant systems: characteristic polynomials, poles, SISO transfer functions.
// Polynomials are Eigen vectors of coefficients in descending powers: p(0) s^deg + ... + p(deg).
#pragma once

#include <complex>
#include <string>

#include <Eigen/Dense>

namespace wiresim::analysis {

// det(sI - A): monic, degree n, n + 1 coefficients. Computed by La Budde's recurrence on the
// Hessenberg form of A (real arithmetic, backward-stable reduction; exact for matrices already
// in Hessenberg form with exactly representable products), not by expanding eigenvalues.
Eigen::VectorXd CharacteristicPolynomial(const Eigen::MatrixXd& A);

// Eigenvalues of A, sorted by real part, then by imaginary part (deterministic output).
Eigen::VectorXcd Poles(const Eigen::MatrixXd& A);

// True when every pole has a strictly negative real part (an empty set counts as stable).
bool IsHurwitz(const Eigen::VectorXcd& poles);

// The roots of polynomial p (descending), through the eigenvalues of its companion matrix,
// sorted as Poles(). Leading zero coefficients are ignored.
Eigen::VectorXcd Roots(const Eigen::VectorXd& p);

// Distance between two pole sets of equal size: each pole of `a` is paired with the nearest
// still unpaired pole of `b`, and the largest pair distance is returned (+infinity when the
// sizes differ). Sorting alone can pair poles wrongly when real parts tie to rounding.
double PoleSetDistance(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b);

// Value of polynomial p (descending) at s.
std::complex<double> EvaluatePolynomial(const Eigen::VectorXd& p, std::complex<double> s);

struct TransferFunction {
  Eigen::VectorXd num;  // descending; leading (numerically) zero coefficients trimmed
  Eigen::VectorXd den;  // descending, monic, degree n = number of states (not cancelled)
  // den.size() - num.size(): the relative degree (excess of poles over zeros); 0 when D != 0.
  // For an identically zero transfer function num is [0] and this is n.
  int RelativeDegree() const { return static_cast<int>(den.size() - num.size()); }
};

// The SISO transfer function y_output(s) / u_input(s) of x' = Ax + Bu, y = Cx + Du (0-based
// indices). Uses the determinant identity det(sI - A + b c) = det(sI - A) + c adj(sI - A) b:
//   num = charpoly(A - B_i C_j) - charpoly(A) + D_ji charpoly(A),  den = charpoly(A).
// No pole-zero cancellation is done: den is always the full degree-n characteristic polynomial.
// The subtraction cancels the leading coefficient exactly and leaves rounding of the order of
// eps times the coefficients being subtracted elsewhere; any coefficient below kTfZeroTol times
// the largest of those is set to exactly zero, and then leading zeros are trimmed, so that num's
// length reflects the true number of zeros (e.g. C B = 0 gives relative degree >= 2).
// Throws std::invalid_argument on inconsistent dimensions or out-of-range indices.
TransferFunction SsToTf(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        const Eigen::MatrixXd& C, const Eigen::MatrixXd& D, int output, int input);
inline constexpr double kTfZeroTol = 1e-11;

// "0.08153343 s^2 - 11.28042": `digits` significant digits, zero terms omitted (a zero
// polynomial prints "0"), powers of `var` written var^k, var and constant as is.
std::string FormatPolynomial(const Eigen::VectorXd& p, int digits = 8,
                             const std::string& var = "s");

// "(num) / (den)" of FormatPolynomial.
std::string FormatTransferFunction(const TransferFunction& tf, int digits = 8);

// "-13.11356", "-1.5 + 2.25i", "-1.5 - 2.25i" with `digits` significant digits; an imaginary
// part below 1e-12 of the modulus prints as a real number.
std::string FormatComplex(std::complex<double> z, int digits = 8);

}  // namespace wiresim::analysis
