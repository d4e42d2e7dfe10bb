// Tests of the analysis numerics (tools/analysis/): the Riccati solver and LQR against closed
// forms, characteristic polynomials and transfer functions against hand-derived cases, and the
// TWBMR model and PID-LQR design against the numbers of docs/twbmr-model.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>
#include <string>

#include <yaml-cpp/yaml.h>
#include <Eigen/Dense>

#include "tools/analysis/linear_response.h"
#include "tools/analysis/linear_systems.h"
#include "tools/analysis/pid_lqr.h"
#include "tools/analysis/riccati.h"
#include "tools/analysis/twbmr_linear.h"

namespace wiresim::analysis {
namespace {

// |actual - expected| <= rel * |expected|.
#define EXPECT_REL(actual, expected, rel) \
  EXPECT_NEAR((actual), (expected), (rel)*std::abs(static_cast<double>(expected)))

Eigen::MatrixXd M(int rows, int cols, std::initializer_list<double> v) {
  Eigen::MatrixXd m(rows, cols);
  auto it = v.begin();
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = *it++;
  return m;
}

Eigen::VectorXd V(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out(i++) = x;
  return out;
}

// Rank by singular values above 1e-10 of the largest (the matrices here are O(1)-O(1e3)).
int NumericalRank(const Eigen::MatrixXd& m) {
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(m).singularValues();
  int rank = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) rank += s(i) > 1e-10 * s(0);
  return rank;
}

Eigen::MatrixXd Controllability(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const Eigen::Index n = A.rows();
  Eigen::MatrixXd c(n, n * B.cols());
  Eigen::MatrixXd block = B;
  for (Eigen::Index k = 0; k < n; ++k) {
    c.middleCols(k * B.cols(), B.cols()) = block;
    block = A * block;
  }
  return c;
}

// ---------------------------------------------------------------------------------------------
// SolveCare / Lqr

// Scalar CARE 2 a p - p^2 b^2 / r + q = 0; the stabilizing root is
// p = (a r + r sqrt(a^2 + b^2 q / r)) / b^2, evaluated as q / (sqrt(...) - a) when a < 0 to
// avoid cancellation in the reference itself. P spans 1e-3 ... 3e4 over these cases; the worst
// relative error seen is 2.5e-13 (P far from ||H|| in size costs digits: the Schur vectors are
// accurate relative to ||H||), O(1) solutions come out at 1e-15. Tolerance 1e-10 relative.
TEST(RiccatiTest, ScalarClosedForm) {
  for (double a : {-3.0, -0.5, 0.0, 0.7, 5.0}) {
    for (double b : {0.2, 1.0, 4.0}) {
      for (double q : {0.01, 1.0, 100.0}) {
        for (double r : {0.1, 1.0, 10.0}) {
          const double s = std::sqrt(a * a + b * b * q / r);
          const double expected = a < 0 ? q / (s - a) : (a * r + r * s) / (b * b);
          const Eigen::MatrixXd P =
              SolveCare(M(1, 1, {a}), M(1, 1, {b}), M(1, 1, {q}), M(1, 1, {r}));
          EXPECT_REL(P(0, 0), expected, 1e-10) << "a " << a << " b " << b << " q " << q;
        }
      }
    }
  }
}

// Double integrator, Q = I, R = 1: P = [[sqrt 3, 1], [1, sqrt 3]], K = [1, sqrt 3], closed-loop
// poles the roots of s^2 + sqrt(3) s + 1. Tolerance 1e-12 (entries O(1)).
TEST(RiccatiTest, DoubleIntegratorClosedForm) {
  const Eigen::MatrixXd A = M(2, 2, {0, 1, 0, 0}), B = M(2, 1, {0, 1});
  const LqrResult lqr = Lqr(A, B, Eigen::MatrixXd::Identity(2, 2), M(1, 1, {1}));
  const double s3 = std::sqrt(3.0);
  EXPECT_NEAR(lqr.P(0, 0), s3, 1e-12);
  EXPECT_NEAR(lqr.P(0, 1), 1.0, 1e-12);
  EXPECT_NEAR(lqr.P(1, 0), 1.0, 1e-12);
  EXPECT_NEAR(lqr.P(1, 1), s3, 1e-12);
  EXPECT_NEAR(lqr.K(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(lqr.K(0, 1), s3, 1e-12);
  ASSERT_EQ(lqr.closed_loop_poles.size(), 2);
  EXPECT_NEAR(lqr.closed_loop_poles(0).real(), -s3 / 2, 1e-12);
  EXPECT_NEAR(lqr.closed_loop_poles(0).imag(), -0.5, 1e-12);
  EXPECT_NEAR(lqr.closed_loop_poles(1).imag(), 0.5, 1e-12);
}

// A random (generically stabilizable) 5-state, 2-input system: relative residual below 1e-9 (a
// healthy solve leaves ~1e-15), P symmetric positive definite, A - BK Hurwitz. Then the same
// system in badly scaled coordinates (states scaled by 1e-3 ... 1e3), which the balancing must
// cope with: same residual bound.
TEST(RiccatiTest, RandomSystemResidual) {
  std::mt19937 rng(20240611);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto random = [&](int rows, int cols) {
    Eigen::MatrixXd m(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) m(i, j) = normal(rng);
    return m;
  };
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::MatrixXd A = random(5, 5) + 0.5 * Eigen::MatrixXd::Identity(5, 5);
    const Eigen::MatrixXd B = random(5, 2);
    const Eigen::MatrixXd Mq = random(5, 5);
    const Eigen::MatrixXd Q = Mq.transpose() * Mq + 0.1 * Eigen::MatrixXd::Identity(5, 5);
    const Eigen::MatrixXd Mr = random(2, 2);
    const Eigen::MatrixXd R = Mr.transpose() * Mr + Eigen::MatrixXd::Identity(2, 2);
    ASSERT_EQ(NumericalRank(Controllability(A, B)), 5);

    const LqrResult lqr = Lqr(A, B, Q, R);
    EXPECT_LT(CareRelativeResidual(A, B, Q, R, lqr.P), 1e-9) << "trial " << trial;
    EXPECT_LT((lqr.P - lqr.P.transpose()).norm(), 1e-12 * lqr.P.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(lqr.P).eigenvalues().minCoeff(), 0);
    EXPECT_TRUE(IsHurwitz(lqr.closed_loop_poles));
    EXPECT_LT(PoleSetDistance(lqr.closed_loop_poles, Poles(A - B * lqr.K)), 1e-9);

    // x = T xs: As = T^-1 A T, Bs = T^-1 B, Qs = T Q T. The cost is unchanged, so Ps = T P T.
    const Eigen::VectorXd t = V({1e-3, 1e-1, 1, 1e1, 1e3});
    const Eigen::MatrixXd T = t.asDiagonal(), Tinv = t.cwiseInverse().asDiagonal();
    const Eigen::MatrixXd As = Tinv * A * T, Bs = Tinv * B, Qs = T * Q * T;
    const Eigen::MatrixXd Ps = SolveCare(As, Bs, Qs, R);
    EXPECT_LT(CareRelativeResidual(As, Bs, Qs, R, Ps), 1e-9) << "scaled trial " << trial;
    EXPECT_LT((Tinv * Ps * Tinv - lqr.P).norm(), 1e-6 * lqr.P.norm()) << "scaled trial " << trial;
  }
}

// A'P + PA - P B R^-1 B' P + Q in long double, written out term by term: a check independent of
// CareRelativeResidual, relative to the largest term. Eigen's long double products accumulate
// in 64-bit mantissas, so the check itself contributes ~1e-19.
long double LongDoubleCareResidual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                   const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                                   const Eigen::MatrixXd& P) {
  using ML = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  const ML a = A.cast<long double>(), b = B.cast<long double>(), q = Q.cast<long double>();
  const ML p = P.cast<long double>();
  const ML rinv = R.cast<long double>().inverse();
  const ML atp = a.transpose() * p, pa = p * a, pgp = p * b * rinv * b.transpose() * p;
  const long double size = std::max({atp.norm(), pa.norm(), pgp.norm(), q.norm()});
  return (atp + pa - pgp + q).norm() / size;
}

// P comes out exactly symmetric (bit for bit: P(i,j) == P(j,i)), and solves the equation to
// 1e-10 relative by the long double check. The symmetrisation once ran in place through an
// Eigen aliasing expression, which left P(i,j) = 3/4 P_ij + 1/4 P_ji above the diagonal.
TEST(RiccatiTest, SolutionIsExactlySymmetric) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto random = [&](int rows, int cols) {
    Eigen::MatrixXd m(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) m(i, j) = normal(rng);
    return m;
  };
  int asymmetric = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 3 + trial % 6, m = 1 + trial % 2;
    const Eigen::MatrixXd A = random(n, n), B = random(n, m), Mq = random(n, n);
    const Eigen::MatrixXd Q = Mq.transpose() * Mq + 0.1 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(m, m);
    const Eigen::MatrixXd P = SolveCare(A, B, Q, R);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < i; ++j) asymmetric += P(i, j) != P(j, i);
    // A backward-stable solve leaves 1e-16 ... 1e-11 on these (unshifted, some nearly
    // unstabilizable) systems.
    EXPECT_LT(LongDoubleCareResidual(A, B, Q, R, P), 1e-10L) << "trial " << trial;
  }
  EXPECT_EQ(asymmetric, 0);
}

// An unstable mode that the input cannot reach: no stabilizing solution (U11 singular).
TEST(RiccatiTest, NotStabilizableThrows) {
  const Eigen::MatrixXd A = M(2, 2, {1, 0, 0, -1}), B = M(2, 1, {0, 1});
  try {
    SolveCare(A, B, Eigen::MatrixXd::Identity(2, 2), M(1, 1, {1}));
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not stabilizable"), std::string::npos) << e.what();
  }
}

// Uncontrollable oscillator (B = 0): Hamiltonian eigenvalues +-i, on the imaginary axis.
// And an integrator with Q = 0 (undetectable on the axis): a double eigenvalue at 0.
TEST(RiccatiTest, ImaginaryAxisEigenvaluesThrow) {
  const auto expect_axis_error = [](const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                    const Eigen::MatrixXd& Q) {
    try {
      SolveCare(A, B, Q, M(1, 1, {1}));
      FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("imaginary axis"), std::string::npos) << e.what();
    }
  };
  expect_axis_error(M(2, 2, {0, 1, -1, 0}), M(2, 1, {0, 0}), Eigen::MatrixXd::Identity(2, 2));
  expect_axis_error(M(1, 1, {0}), M(1, 1, {1}), M(1, 1, {0}));
}

TEST(RiccatiTest, BadArgumentsThrow) {
  const Eigen::MatrixXd A = M(2, 2, {0, 1, 0, 0}), B = M(2, 1, {0, 1}),
                        Q = Eigen::MatrixXd::Identity(2, 2);
  EXPECT_THROW(SolveCare(A, B, Q, M(1, 1, {0})), std::invalid_argument);             // R not PD
  EXPECT_THROW(SolveCare(A, B, Q, M(1, 1, {-1})), std::invalid_argument);            // R not PD
  EXPECT_THROW(SolveCare(A, B, M(1, 1, {1}), M(1, 1, {1})), std::invalid_argument);  // Q size
  EXPECT_THROW(SolveCare(A, B, M(2, 2, {1, 1, 0, 1}), M(1, 1, {1})), std::invalid_argument);
  EXPECT_THROW(SolveCare(A, M(3, 1, {0, 1, 0}), Q, M(1, 1, {1})), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Characteristic polynomials, transfer functions, formatting

// Companion, triangular and 2 x 2 matrices have polynomials readable off their entries; the
// integer cases come out exact to rounding (1e-12 absolute, coefficients O(10)).
TEST(AnalysisLinearSystems, CharacteristicPolynomialHandCases) {
  const Eigen::VectorXd companion =
      CharacteristicPolynomial(M(3, 3, {-2, -3, -4, 1, 0, 0, 0, 1, 0}));
  EXPECT_LT((companion - V({1, 2, 3, 4})).norm(), 1e-12);

  const Eigen::VectorXd triangular =
      CharacteristicPolynomial(M(3, 3, {1, 5, 7, 0, 2, 9, 0, 0, 3}));  // (s-1)(s-2)(s-3)
  EXPECT_LT((triangular - V({1, -6, 11, -6})).norm(), 1e-12);

  const double a = 1.5, b = -2, c = 0.25, d = 4;  // s^2 - (a + d) s + (a d - b c)
  EXPECT_LT(
      (CharacteristicPolynomial(M(2, 2, {a, b, c, d})) - V({1, -(a + d), a * d - b * c})).norm(),
      1e-14);

  EXPECT_EQ(CharacteristicPolynomial(Eigen::MatrixXd(0, 0)).size(), 1);  // det of 0x0 is 1
}

// A dense random 6 x 6: every eigenvalue is a root (|p(lambda)| small against the size of the
// terms, 1e-10), and the polynomial is invariant under similarity (1e-9 relative).
TEST(AnalysisLinearSystems, CharacteristicPolynomialRandom) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2, 2);
  Eigen::MatrixXd A(6, 6), S(6, 6);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) A(i, j) = u(rng), S(i, j) = u(rng) + (i == j ? 5 : 0);
  const Eigen::VectorXd p = CharacteristicPolynomial(A);
  ASSERT_EQ(p.size(), 7);
  EXPECT_EQ(p(0), 1.0);
  const Eigen::VectorXcd lambda = Poles(A);
  for (Eigen::Index i = 0; i < lambda.size(); ++i) {
    double term_size = 0;
    for (Eigen::Index k = 0; k < p.size(); ++k) {
      term_size += std::abs(p(k)) * std::pow(std::abs(lambda(i)), double(p.size() - 1 - k));
    }
    EXPECT_LT(std::abs(EvaluatePolynomial(p, lambda(i))), 1e-10 * term_size);
  }
  const Eigen::VectorXd similar = CharacteristicPolynomial(S * A * S.inverse());
  EXPECT_LT((similar - p).norm(), 1e-9 * p.norm());
  EXPECT_LT(PoleSetDistance(Roots(p), lambda), 1e-8);
}

// m x'' + c x' + k x = u, m = 1: G = 1/(s^2 + c s + k) for the position, s/(...) for the
// velocity, and with D = 2 the feedthrough adds 2 den. Exact to 1e-12.
TEST(AnalysisLinearSystems, SsToTfHandCases) {
  const double c = 0.4, k = 3;
  const Eigen::MatrixXd A = M(2, 2, {0, 1, -k, -c});
  const Eigen::MatrixXd B = M(2, 2, {0, 1, 1, 0});  // second input pushes the position directly
  const Eigen::MatrixXd C = M(2, 2, {1, 0, 0, 1});
  const Eigen::MatrixXd D = M(2, 2, {0, 0, 2, 0});  // D(1,0) = 2: input 0 feeds output 1 directly

  const TransferFunction pos = SsToTf(A, B, C, D, 0, 0);
  EXPECT_LT((pos.den - V({1, c, k})).norm(), 1e-12);
  EXPECT_LT((pos.num - V({1})).norm(), 1e-12);
  EXPECT_EQ(pos.RelativeDegree(), 2);

  // Velocity from input 0, plus 2 u: (s + 2 (s^2 + c s + k)) / den.
  const TransferFunction vel = SsToTf(A, B, C, D, 1, 0);
  EXPECT_LT((vel.num - V({2, 1 + 2 * c, 2 * k})).norm(), 1e-12);
  EXPECT_EQ(vel.RelativeDegree(), 0);

  // Input 1 enters x' directly: x/u1 = (s + c)/den, v/u1 = -k/den.
  EXPECT_LT((SsToTf(A, B, C, D, 0, 1).num - V({1, c})).norm(), 1e-12);
  EXPECT_LT((SsToTf(A, B, C, D, 1, 1).num - V({-k})).norm(), 1e-12);

  // No path at all: the zero transfer function, num = [0].
  const TransferFunction none = SsToTf(A, M(2, 1, {0, 0}), M(1, 2, {1, 0}), M(1, 1, {0}), 0, 0);
  EXPECT_EQ(none.num.size(), 1);
  EXPECT_EQ(none.num(0), 0.0);

  EXPECT_THROW(SsToTf(A, B, C, D, 2, 0), std::invalid_argument);
  EXPECT_THROW(SsToTf(A, B, C, D, 0, -1), std::invalid_argument);
  EXPECT_THROW(SsToTf(A, B, M(1, 3, {1, 0, 0}), D, 0, 0), std::invalid_argument);
}

TEST(AnalysisLinearSystems, Formatting) {
  EXPECT_EQ(FormatPolynomial(V({0.08153343, 0, -11.28042})), "0.08153343 s^2 - 11.28042");
  EXPECT_EQ(FormatPolynomial(V({1, -2, 0, 1})), "s^3 - 2 s^2 + 1");
  EXPECT_EQ(FormatPolynomial(V({-1, 1})), "-s + 1");
  EXPECT_EQ(FormatPolynomial(V({0})), "0");
  EXPECT_EQ(FormatPolynomial(V({2, 0}), 8, "z"), "2 z");
  EXPECT_EQ(FormatComplex({-1.5, 2.25}), "-1.5 + 2.25i");
  EXPECT_EQ(FormatComplex({-1.5, -2.25}), "-1.5 - 2.25i");
  EXPECT_EQ(FormatComplex({3, 0}), "3");
  TransferFunction tf{V({1}), V({1, 1})};
  EXPECT_EQ(FormatTransferFunction(tf), "(1) / (s + 1)");
}

// x' = -x from 1: e^-t at every sample (1e-12, the propagator is exact to rounding).
TEST(AnalysisLinearSystems, FreeResponseAndSettling) {
  const FreeResponse r = SimulateFree(M(1, 1, {-1}), V({1}), 0.01, 5);
  ASSERT_EQ(r.t.size(), 501);
  for (Eigen::Index k = 0; k < r.t.size(); k += 50)
    EXPECT_NEAR(r.x(0, k), std::exp(-r.t(k)), 1e-12);
  const Eigen::VectorXd y = r.x.row(0).transpose();
  EXPECT_NEAR(SettlingTime(r.t, y, 0.0, 0.02), std::log(50.0), 0.011);  // within one sample
  EXPECT_EQ(SettlingTime(r.t, y, 0.0, 2.0), 0.0);
  EXPECT_TRUE(std::isinf(SettlingTime(r.t, y, 0.0, 1e-6)));
}

// ---------------------------------------------------------------------------------------------
// The TWBMR linear model (twbmr-model.md, "Linearization")

// The page prints its numbers to 6-8 significant digits; they are held to 1e-6 relative, which
// is more than the 4 digits of the paper's (39) and tight enough to catch any wrong entry.
constexpr double kSpecRel = 1e-6;

TEST(AnalysisTwbmr, AlphaBetaAndStateSpace) {
  const TwbmrParams p;
  EXPECT_REL(TwbmrAlpha(p), 0.0055002, 1e-5);  // printed to 5 digits
  EXPECT_REL(TwbmrBeta(p), 1.2199884, kSpecRel);
  const TwbmrLinear m = TwbmrLinearModel(p);
  Eigen::Matrix4d A_expected;
  A_expected << 0, 1, 0, 0, 0, -0.00973125, 11.148054, 0, 0, 0, 0, 1, 0, -0.02931862, 171.94055, 0;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      if (A_expected(i, j) == 0) {
        EXPECT_EQ(m.A(i, j), 0) << "A(" << i << "," << j << ")";
      } else {
        EXPECT_REL(m.A(i, j), A_expected(i, j), kSpecRel) << "A(" << i << "," << j << ")";
      }
    }
  }
  EXPECT_EQ(m.B(0), 0);
  EXPECT_REL(m.B(1), 0.08153343, kSpecRel);
  EXPECT_EQ(m.B(2), 0);
  EXPECT_REL(m.B(3), 0.24564642, kSpecRel);
}

// Independent of (3)'s printed formulas: solve the coupled pair of twbmr-model.md,
//   [beta, -Mp l; -Mp l, J] [xdd; thdd] = [-c/r^2 xd + 2km/(R r) Va; c/r xd - 2km/R Va + Mp g l th]
// (c = 2 ke km / R, J = Ip + Mp l^2), linearised, for the accelerations. This is what fixes
// A(4,2) = 2 km ke (r beta - Mp l) / (R r^2 alpha). Agreement to 1e-12 relative.
TEST(AnalysisTwbmr, MatchesMassMatrixDerivation) {
  const TwbmrParams p;
  const double beta = TwbmrBeta(p), J = p.Ip + p.Mp * p.l * p.l, c = 2 * p.ke * p.km / p.R;
  Eigen::Matrix2d mass;
  mass << beta, -p.Mp * p.l, -p.Mp * p.l, J;
  // Columns: d/d(xdot), d/d(theta), d/d(Va) of the right-hand sides.
  Eigen::Matrix<double, 2, 3> rhs;
  rhs << -c / (p.r * p.r), 0, 2 * p.km / (p.R * p.r), c / p.r, p.Mp * p.g * p.l, -2 * p.km / p.R;
  const Eigen::Matrix<double, 2, 3> acc = mass.inverse() * rhs;
  EXPECT_NEAR(mass.determinant(), TwbmrAlpha(p), 1e-15);
  const TwbmrLinear m = TwbmrLinearModel(p);
  EXPECT_REL(m.A(1, 1), acc(0, 0), 1e-12);
  EXPECT_REL(m.A(1, 2), acc(0, 1), 1e-12);
  EXPECT_REL(m.B(1), acc(0, 2), 1e-12);
  EXPECT_REL(m.A(3, 1), acc(1, 0), 1e-12);
  EXPECT_REL(m.A(3, 2), acc(1, 1), 1e-12);
  EXPECT_REL(m.B(3), acc(1, 2), 1e-12);
}

// x/Va = (0.08153343 s^2 - 11.280420) / (s^4 + 0.00973125 s^3 - 171.94055 s^2 - 1.3463517 s)
// theta/Va = 0.24564642 s^2 / (same): the s^1 and s^0 numerator terms vanish (set to exact zero
// below the cancellation tolerance) and the constant term of den is 0 to rounding.
TEST(AnalysisTwbmr, TransferFunctions) {
  const TwbmrLinear m = TwbmrLinearModel();
  const TransferFunction gx = SsToTf(m.A, m.B, m.C, m.D, 0, 0);
  const TransferFunction ga = SsToTf(m.A, m.B, m.C, m.D, 1, 0);
  ASSERT_EQ(gx.den.size(), 5);
  EXPECT_EQ(gx.den(0), 1.0);
  EXPECT_REL(gx.den(1), 0.00973125, kSpecRel);
  EXPECT_REL(gx.den(2), -171.94055, kSpecRel);
  EXPECT_REL(gx.den(3), -1.3463517, kSpecRel);
  EXPECT_NEAR(gx.den(4), 0.0, 1e-12);
  ASSERT_EQ(gx.num.size(), 3);  // relative degree 2: C B = 0 for x
  EXPECT_REL(gx.num(0), 0.08153343, kSpecRel);
  EXPECT_NEAR(gx.num(1), 0.0, 1e-12);
  EXPECT_REL(gx.num(2), -11.280420, kSpecRel);
  ASSERT_EQ(ga.num.size(), 3);
  EXPECT_REL(ga.num(0), 0.24564642, kSpecRel);
  EXPECT_EQ(ga.num(1), 0.0);
  EXPECT_EQ(ga.num(2), 0.0);
  EXPECT_LT((ga.den - gx.den).norm(), 1e-15);
}

// Open-loop poles 0, -0.00783, -13.11356, +13.11166 rad/s (to the printed digits).
TEST(AnalysisTwbmr, OpenLoopPoles) {
  const Eigen::VectorXcd p = Poles(TwbmrLinearModel().A);
  ASSERT_EQ(p.size(), 4);
  EXPECT_NEAR(p(0).real(), -13.11356, 5e-6);
  EXPECT_NEAR(p(1).real(), -0.00783, 5e-6);
  EXPECT_NEAR(p(2).real(), 0.0, 1e-12);
  EXPECT_NEAR(p(3).real(), 13.11166, 5e-6);
  EXPECT_EQ(p.imag().cwiseAbs().maxCoeff(), 0.0);
}

// ---------------------------------------------------------------------------------------------
// PID-LQR (paper section 4)

// Table 1's gains destabilise the model in every sign reading of (36): each loop's sign flipped
// independently. As printed (u = -D_x (x - x_d) - D_a theta) one real pole sits at +11.24; with
// both errors taken as reference minus measurement the poles are +16.02 and +4.561, the numbers
// twbmr-model.md quotes (to its 3 digits: 0.05 and 0.005).
TEST(LqrPidTest, Table1GainsAreUnstable) {
  const TwbmrLinear m = TwbmrLinearModel();
  const PidGains t1 = PaperTable1Gains();
  for (double sx : {1.0, -1.0}) {
    for (double sa : {1.0, -1.0}) {
      PidGains g = t1;
      g.Kpx *= sx, g.Kix *= sx, g.Kdx *= sx;
      g.Kp_theta *= sa, g.Ki_theta *= sa, g.Kd_theta *= sa;
      EXPECT_FALSE(IsHurwitz(ParallelPidClosedLoopPoles(m, g))) << "signs " << sx << " " << sa;
    }
  }
  const Eigen::VectorXcd as_printed = ParallelPidClosedLoopPoles(m, t1);
  EXPECT_NEAR(as_printed(4).real(), 11.2422, 5e-4);
  EXPECT_LT(as_printed(3).real(), 0);
  const Eigen::VectorXcd reversed = ParallelPidClosedLoopPoles(m, Negated(t1));
  EXPECT_NEAR(reversed(4).real(), 16.0, 0.05);
  EXPECT_NEAR(reversed(3).real(), 4.56, 0.005);
  EXPECT_LT(reversed(2).real(), 0);
}

// The state-space closed loop and the paper's characteristic equation (43) (from the transfer
// functions) give the same poles: for Table 1 and for the LQR design. 1e-7 absolute on poles of
// size <= 16 (polynomial roots lose some digits to the coefficients' spread).
TEST(LqrPidTest, CharacteristicEquationMatchesStateSpace) {
  const TwbmrLinear m = TwbmrLinearModel();
  for (const PidGains& g : {PaperTable1Gains(), DesignPidLqr(DefaultPidLqrOptions()).gains}) {
    const Eigen::VectorXd p43 = ParallelPidCharacteristicPolynomial(m, g);
    ASSERT_EQ(p43.size(), 6);
    EXPECT_LT(PoleSetDistance(Roots(p43), ParallelPidClosedLoopPoles(m, g)), 1e-7);
  }
}

// The integral of theta is not controllable: with it appended the 6-state system has a
// controllability matrix of rank 5, while [x, xdot, theta, thetadot, int x] is controllable.
TEST(LqrPidTest, IntegralOfThetaUncontrollable) {
  const TwbmrLinear m = TwbmrLinearModel();
  const AugmentedPlant aug = AugmentWithPositionIntegral(m);
  EXPECT_EQ(NumericalRank(Controllability(aug.A, aug.B)), 5);
  Eigen::MatrixXd A6 = Eigen::MatrixXd::Zero(6, 6), B6 = Eigen::MatrixXd::Zero(6, 1);
  A6.topLeftCorner(5, 5) = aug.A;
  A6(5, 2) = 1;  // eta' = theta
  B6.topRows(5) = aug.B;
  EXPECT_EQ(NumericalRank(Controllability(A6, B6)), 5);
}

// The default design: all five poles in the open left half-plane, the K -> PID mapping as
// documented, and the parallel PID loop (built from A, B and the gains only) with the same poles
// as eig(Aaug - Baug K) to 1e-9 (poles O(10)). Step: settles (2 %) within 10 s, overshoot under
// 5 %, peak voltage under 20 V.
TEST(LqrPidTest, DefaultDesign) {
  const LqrDesignOptions o = DefaultPidLqrOptions();
  const PidLqrDesign d = DesignPidLqr(o);
  ASSERT_EQ(d.lqr.closed_loop_poles.size(), 5);
  EXPECT_TRUE(IsHurwitz(d.lqr.closed_loop_poles));
  EXPECT_LT(d.lqr.closed_loop_poles.real().maxCoeff(), 0);
  EXPECT_EQ(d.gains.Kpx, d.lqr.K(0, 0));
  EXPECT_EQ(d.gains.Kdx, d.lqr.K(0, 1));
  EXPECT_EQ(d.gains.Kp_theta, d.lqr.K(0, 2));
  EXPECT_EQ(d.gains.Kd_theta, d.lqr.K(0, 3));
  EXPECT_EQ(d.gains.Kix, d.lqr.K(0, 4));
  EXPECT_EQ(d.gains.Ki_theta, 0.0);
  // Above the 171.94 / 0.2456 = 700 V/rad that gravity demands.
  EXPECT_GT(d.gains.Kp_theta, 700);

  EXPECT_LT(PoleSetDistance(d.pid_poles, d.lqr.closed_loop_poles), 1e-9);
  EXPECT_LT(d.max_pole_mismatch, 1e-9);

  EXPECT_LT(d.step.settling_time_s, 10);
  EXPECT_LT(d.step.overshoot_m, 0.05);
  EXPECT_LT(d.step.peak_voltage, 20);
  EXPECT_LT(CareRelativeResidual(d.plant.A, d.plant.B, d.Q, d.R, d.lqr.P), 1e-9);
}

// Other weights (including an aggressive integral) still give a stable loop whose parallel-PID
// poles equal the LQR poles: the mapping does not depend on the weights.
TEST(LqrPidTest, ParallelPidEqualsLqrForOtherWeights) {
  const TwbmrLinear m = TwbmrLinearModel();
  for (const Eigen::VectorXd& q : {V({100, 1, 100, 1, 10}), V({1, 0, 0, 0, 1}),
                                   V({1000, 1000, 1000, 100, 300}), V({100, 0, 100, 1, 30})}) {
    const Eigen::MatrixXd Q = q.asDiagonal();
    for (double r : {0.1, 1.0, 10.0}) {
      const PidLqrDesign d = DesignPidLqr(m, Q, M(1, 1, {r}));
      EXPECT_TRUE(IsHurwitz(d.lqr.closed_loop_poles));
      EXPECT_LT(d.max_pole_mismatch,
                1e-9 * std::max(1.0, d.lqr.closed_loop_poles.cwiseAbs().maxCoeff()));
    }
  }
}

// The YAML parses and carries the design's own numbers.
TEST(LqrPidTest, ReportYaml) {
  const LqrDesignOptions o = DefaultPidLqrOptions();
  const PidLqrDesign d = DesignPidLqr(o);
  const YAML::Node y = YAML::Load(LqrReportYaml(o));
  EXPECT_EQ(y["weights"]["Q_diagonal"].size(), 5u);
  EXPECT_DOUBLE_EQ(y["weights"]["R"].as<double>(), o.r);
  ASSERT_EQ(y["K"].size(), 5u);
  // Printed with 17 significant digits: every number reads back as the same double.
  EXPECT_EQ(y["pid"]["Kpx"].as<double>(), d.gains.Kpx);
  EXPECT_EQ(y["pid"]["Kix"].as<double>(), d.gains.Kix);
  EXPECT_EQ(y["pid"]["Kdx"].as<double>(), d.gains.Kdx);
  EXPECT_EQ(y["pid"]["Kp_theta"].as<double>(), d.gains.Kp_theta);
  EXPECT_EQ(y["pid"]["Ki_theta"].as<double>(), 0.0);
  EXPECT_EQ(y["pid"]["Kd_theta"].as<double>(), d.gains.Kd_theta);
  // P, row by row, symmetric as printed, and K = R^-1 B' P from the printed P.
  ASSERT_EQ(y["P"].size(), 5u);
  Eigen::MatrixXd P(5, 5);
  for (int i = 0; i < 5; ++i) {
    ASSERT_EQ(y["P"][i].size(), 5u);
    for (int j = 0; j < 5; ++j) P(i, j) = y["P"][i][j].as<double>();
  }
  EXPECT_EQ(P, d.lqr.P);
  EXPECT_EQ(P, P.transpose());
  const Eigen::MatrixXd K = (d.plant.B.transpose() * P) / o.r;
  for (int j = 0; j < 5; ++j) EXPECT_REL(y["K"][j].as<double>(), K(0, j), 1e-14) << j;
  ASSERT_EQ(y["closed_loop_poles"].size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_LT(y["closed_loop_poles"][i]["re"].as<double>(), 0);
  EXPECT_FALSE(y["paper_table1"]["stable"].as<bool>());
  EXPECT_GT(y["paper_table1"]["closed_loop_poles"][4]["re"].as<double>(), 0);
}

}  // namespace
}  // namespace wiresim::analysis
