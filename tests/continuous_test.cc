// Tests of the Continuous family (blocks/continuous.cc): Integrator, TransferFcn, StateSpace,
// PID, PadeDelay and TransportDelay, each against a closed form or a result computed here
// independently of the block (matrix exponentials of a realisation built in this file, the Pade
// coefficients from a recursion rather than the block's factorials).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <unsupported/Eigen/Polynomials>

#include "blocks/continuous.h"
#include "engine/block.h"
#include "engine/block_registry.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::RunResult;
using testing::RunYaml;
using testing::ScopeData;

const double kPi = std::acos(-1.0);

// A diagram with `blocks` and `connections` (YAML lines, indented by the caller).
std::string Diagram(const std::string& blocks, const std::string& connections, double stop_time = 2,
                    const std::string& settings = "", double output_interval = 0.01) {
  return "wiresim: 1\n"
         "simulation: {stop_time: " +
         FormatDouble(stop_time) + ", output_interval: " + FormatDouble(output_interval) +
         settings +
         "}\n"
         "blocks:\n" +
         blocks + "connections:\n" + connections;
}

// Tight tolerances for the linear tests: the solver's error is then far below the tolerances
// the tests state.
const char kTight[] = ", rel_tol: 1e-10, abs_tol: 1e-12";

using testing::Scope;

// Compares column `name` with f(t) on every row; returns the largest error.
template <class F>
double MaxError(const ScopeData& s, const std::string& name, F f, double t_from = -1e300,
                double t_to = 1e300) {
  std::vector<double> t = s.Column("time"), y = s.Column(name);
  double worst = 0;
  for (size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t_from && t[k] <= t_to) worst = std::max(worst, std::abs(y[k] - f(t[k])));
  return worst;
}

// ---- an independent realisation of num/den and its responses ----

struct Siso {
  Eigen::MatrixXd A;
  Eigen::VectorXd B;
  Eigen::RowVectorXd C;
  double D = 0;
};

// Observable canonical form (the block uses the controllable one): den made monic,
// s^n + a1 s^(n-1) + ... + an, A = [-a | I; 0], B = strictly proper numerator, C = e1'.
Siso Observable(std::vector<double> num, std::vector<double> den) {
  const int n = static_cast<int>(den.size()) - 1;
  const double lead = den[0];
  for (double& a : den) a /= lead;
  for (double& b : num) b /= lead;
  std::vector<double> b(n + 1, 0.0);
  for (size_t k = 0; k < num.size(); ++k) b[n + 1 - num.size() + k] = num[k];
  Siso g;
  g.D = b[0];
  g.A = Eigen::MatrixXd::Zero(n, n);
  g.B.resize(n);
  g.C = Eigen::RowVectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    g.A(i, 0) = -den[i + 1];
    if (i + 1 < n) g.A(i, i + 1) = 1;
    g.B(i) = b[i + 1] - b[0] * den[i + 1];
  }
  g.C(0) = 1;
  return g;
}

// C ∫0^t e^{As} B ds + D: the top-right block of exp([[A, B], [0, 0]] t).
double StepResponse(const Siso& g, double t) {
  const int n = static_cast<int>(g.A.rows());
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n + 1, n + 1);
  m.topLeftCorner(n, n) = g.A * t;
  m.topRightCorner(n, 1) = g.B * t;
  Eigen::MatrixXd e = m.exp();
  return (g.C * e.topRightCorner(n, 1))(0) + g.D;
}

// C e^{At} B (the impulse response without the D delta).
double ImpulseResponse(const Siso& g, double t) { return (g.C * (g.A * t).exp() * g.B)(0); }

// ============================== TransferFcn ==============================

TEST(ContinuousTest, TransferFcnStepResponseMatchesMatrixExponential) {
  // G(s) = (s + 2) / (2 s^3 + 4 s^2 + 6 s + 2): strictly proper, den not monic.
  RunResult r = RunYaml(Diagram(R"(  u: {type: Constant, value: 1}
  g: {type: TransferFcn, num: [1, 2], den: [2, 4, 6, 2]}
  scope: {type: Scope, inputs: [y]}
)",
                                "  - u -> g\n  - g -> scope.y\n", 10, kTight));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  Siso g = Observable({1, 2}, {2, 4, 6, 2});
  // 1e-7: the solver runs at rel_tol 1e-10; the step response is of order 1.
  EXPECT_LT(MaxError(Scope(r), "y", [&](double t) { return StepResponse(g, t); }), 1e-7);
  EXPECT_EQ(Scope(r).At("y", 0), 0);  // zero initial state, no feedthrough
}

TEST(ContinuousTest, TransferFcnImpulseResponseMatchesMatrixExponential) {
  // The impulse response of G is the step response of s G: num (s + 2) s.
  RunResult r = RunYaml(Diagram(R"(  u: {type: Constant, value: 1}
  sg: {type: TransferFcn, num: [1, 2, 0], den: [1, 2, 3, 1]}
  scope: {type: Scope, inputs: [y]}
)",
                                "  - u -> sg\n  - sg -> scope.y\n", 10, kTight));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  Siso g = Observable({1, 2}, {1, 2, 3, 1});
  // 1e-7, as above; at t = 0 the impulse response of G is C B = 1 (deg num = deg den - 2 + 1).
  EXPECT_LT(MaxError(Scope(r), "y", [&](double t) { return ImpulseResponse(g, t); }), 1e-7);
}

TEST(ContinuousTest, BiproperTransferFcnIsDirectFeedthrough) {
  // G = (2s + 1)/(s + 3) = 2 - 5/(s + 3): step response 2 - (5/3)(1 - exp(-3t)); it is 2 at
  // t = 0, which only a direct feedthrough gives. Driven by a sine it is
  // 2 sin t - 5 (e^{-3t} + 3 sin t - cos t)/10.
  RunResult r =
      RunYaml(Diagram(R"(  u: {type: Constant, value: 1}
  w: {type: Sine}
  g: {type: TransferFcn, num: [2, 1], den: [1, 3]}
  h: {type: TransferFcn, num: [2, 1], den: [1, 3]}
  scope: {type: Scope, inputs: [y, z]}
)",
                      "  - u -> g\n  - w -> h\n  - g -> scope.y\n  - h -> scope.z\n", 5, kTight));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  // 1e-8: the solver's error at rel_tol 1e-10.
  EXPECT_LT(MaxError(Scope(r), "y", [](double t) { return 2 - 5.0 / 3 * (1 - std::exp(-3 * t)); }),
            1e-8);
  EXPECT_NEAR(Scope(r).At("y", 0), 2, 1e-12);
  EXPECT_LT(MaxError(Scope(r), "z",
                     [](double t) {
                       return 2 * std::sin(t) -
                              5 * (std::exp(-3 * t) + 3 * std::sin(t) - std::cos(t)) / 10;
                     }),
            1e-8);
}

TEST(ContinuousTest, PureGainTransferFcnHasNoStates) {
  // num/den of degree 0 (with a leading zero in num, which does not count): a gain of 3.
  RunResult r = RunYaml(Diagram(R"(  w: {type: Sine}
  g: {type: TransferFcn, num: [0, 6], den: [2]}
  scope: {type: Scope, inputs: [y]}
)",
                                "  - w -> g\n  - g -> scope.y\n", 1));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  // Exact up to rounding: 6/2 * sin t.
  EXPECT_LT(MaxError(Scope(r), "y", [](double t) { return 3 * std::sin(t); }), 1e-14);
}

// The line (1-based) of the first line of `text` that contains `what`.
int LineOf(const std::string& text, const std::string& what) {
  size_t at = text.find(what);
  int line = 1;
  for (size_t k = 0; k < at; ++k) line += text[k] == '\n';
  return line;
}

TEST(ContinuousTest, ImproperTransferFcnIsALocatedError) {
  std::string yaml = Diagram(R"(  u: {type: Constant, value: 1}
  g: {type: TransferFcn, num: [1, 0, 0], den: [1, 1]}
  t: {type: Terminator}
)",
                             "  - u -> g\n  - g -> t\n");
  std::string err = testing::CompileError(yaml);
  const std::string where = "test.yaml:" + std::to_string(LineOf(yaml, "TransferFcn")) + ":";
  EXPECT_EQ(err.rfind(where, 0), 0u) << err;
  EXPECT_NE(err.find("error:"), std::string::npos) << err;
  EXPECT_NE(err.find("num"), std::string::npos) << err;
  EXPECT_NE(err.find("improper"), std::string::npos) << err;
}

TEST(ContinuousTest, TransferFcnLeadingZeroDenominatorIsAnError) {
  std::string err = testing::CompileError(Diagram(R"(  u: {type: Constant, value: 1}
  g: {type: TransferFcn, num: [1], den: [0, 1, 1]}
  t: {type: Terminator}
)",
                                                  "  - u -> g\n  - g -> t\n"));
  EXPECT_NE(err.find("den"), std::string::npos) << err;
  EXPECT_NE(err.find("leading coefficient"), std::string::npos) << err;
}

// ============================== StateSpace ==============================

TEST(ContinuousTest, StateSpaceStepAndImpulseMatchMatrixExponential) {
  // A mass-spring-damper: A = [0 1; -2 -3], B = [0; 1], C = [1 0], D = 0.
  //  - step: y = C A^-1 (e^{At} - I) B, computed through the augmented exponential;
  //  - impulse: the response from x(0) = B with zero input, C e^{At} B.
  RunResult r = RunYaml(Diagram(R"(  one: {type: Constant, value: 1}
  zero: {type: Constant, value: 0}
  step: {type: StateSpace, A: [[0, 1], [-2, -3]], B: [[0], [1]], C: [[1, 0]], D: 0}
  imp: {type: StateSpace, A: [[0, 1], [-2, -3]], B: [0, 1], C: [1, 0], D: 0, initial: [0, 1]}
  scope: {type: Scope, inputs: [s, i]}
)",
                                "  - one -> step\n  - zero -> imp\n  - step -> scope.s\n"
                                "  - imp -> scope.i\n",
                                8, kTight));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  Siso g;
  g.A = (Eigen::MatrixXd(2, 2) << 0, 1, -2, -3).finished();
  g.B = Eigen::Vector2d(0, 1);
  g.C = Eigen::RowVector2d(1, 0);
  // 1e-8: the solver's error at rel_tol 1e-10 on responses of order 0.5.
  EXPECT_LT(MaxError(Scope(r), "s", [&](double t) { return StepResponse(g, t); }), 1e-8);
  EXPECT_LT(MaxError(Scope(r), "i", [&](double t) { return ImpulseResponse(g, t); }), 1e-8);
}

TEST(ContinuousTest, StateSpaceMimoWithFeedthrough) {
  // Two inputs (1 and 2), two outputs, D != 0: y = C ∫ e^{As} ds B u + D u.
  RunResult r = RunYaml(Diagram(R"(  u: {type: Constant, value: [1, 2]}
  ss: {type: StateSpace, A: [[-1, 2], [0, -3]], B: [[1, 0], [1, 1]], C: [[1, 0], [1, -1]], D: [[0.5, 0], [0, -1]]}
  scope: {type: Scope, inputs: [y]}
)",
                                "  - u -> ss\n  - ss -> scope.y\n", 5, kTight));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  Eigen::MatrixXd A = (Eigen::MatrixXd(2, 2) << -1, 2, 0, -3).finished();
  Eigen::MatrixXd B = (Eigen::MatrixXd(2, 2) << 1, 0, 1, 1).finished();
  Eigen::MatrixXd C = (Eigen::MatrixXd(2, 2) << 1, 0, 1, -1).finished();
  Eigen::MatrixXd D = (Eigen::MatrixXd(2, 2) << 0.5, 0, 0, -1).finished();
  Eigen::Vector2d u(1, 2);
  auto y = [&](double t, int i) {
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(3, 3);
    m.topLeftCorner(2, 2) = A * t;
    m.topRightCorner(2, 1) = B * u * t;
    Eigen::MatrixXd e = m.exp();
    return (C * e.topRightCorner(2, 1) + D * u)(i);
  };
  // 1e-8: the solver's error at rel_tol 1e-10. At t = 0 the output is D u exactly.
  EXPECT_LT(MaxError(Scope(r), "y[1]", [&](double t) { return y(t, 0); }), 1e-8);
  EXPECT_LT(MaxError(Scope(r), "y[2]", [&](double t) { return y(t, 1); }), 1e-8);
  EXPECT_NEAR(Scope(r).At("y[1]", 0), 0.5, 1e-14);
  EXPECT_NEAR(Scope(r).At("y[2]", 0), -2, 1e-14);
}

TEST(ContinuousTest, StateSpaceShapeErrorsNameTheMatrix) {
  auto error = [](const std::string& matrices) {
    return testing::CompileError(
        Diagram("  u: {type: Constant, value: 1}\n  ss: {type: StateSpace, " + matrices +
                    "}\n  t: {type: Terminator}\n",
                "  - u -> ss\n  - ss -> t\n"));
  };
  std::string e = error("A: [[0, 1], [-2, -3]], B: [[1], [2], [3]], C: [1, 0], D: 0");
  EXPECT_NE(e.find("'B'"), std::string::npos) << e;
  EXPECT_NE(e.find("2x?"), std::string::npos) << e;
  e = error("A: [[0, 1, 2], [-2, -3, 1]], B: [1, 2], C: [1, 0], D: 0");
  EXPECT_NE(e.find("'A'"), std::string::npos) << e;
  EXPECT_NE(e.find("square"), std::string::npos) << e;
  e = error("A: [[0, 1], [-2, -3]], B: [0, 1], C: [1, 0, 0], D: 0");
  EXPECT_NE(e.find("'C'"), std::string::npos) << e;
  e = error("A: [[0, 1], [-2, -3]], B: [0, 1], C: [1, 0], D: [1, 2]");
  EXPECT_NE(e.find("'D'"), std::string::npos) << e;
  e = error("A: -1, B: 1, C: 1, D: 0, initial: [1, 2]");
  EXPECT_NE(e.find("initial"), std::string::npos) << e;
  EXPECT_EQ(error("A: -1, B: 1, C: 1, D: 1"), "");  // scalars are 1x1 matrices
}

// ============================== PID ==============================

// D N s/(s+N) driven by sin(w t) from a zero filter state (partial fractions):
// D N w / (N^2 + w^2) (N cos wt + w sin wt - N e^{-Nt}).
double DerivativeOfSine(double d, double n, double w, double t) {
  return d * n * w / (n * n + w * w) *
         (n * std::cos(w * t) + w * std::sin(w * t) - n * std::exp(-n * t));
}

// Each term alone (P, I, D with the others zero) on one input, and all three together.
RunResult RunPidTerms(const std::string& input) {
  return RunYaml(Diagram("  e: " + input + R"(
  p: {type: PID, P: 2.5}
  i: {type: PID, P: 0, I: 3, initial: 0.5}
  d: {type: PID, P: 0, D: 0.2, N: 10}
  pid: {type: PID, P: 2.5, I: 3, D: 0.2, N: 10, initial: 0.5}
  scope: {type: Scope, inputs: [p, i, d, pid]}
)",
                         "  - e -> p, i, d, pid\n  - p -> scope.p\n  - i -> scope.i\n"
                         "  - d -> scope.d\n  - pid -> scope.pid\n",
                         3, kTight));
}

// The solver's error at rel_tol 1e-10, on outputs of order 1 to 10.
constexpr double kPidTol = 1e-7;

TEST(ContinuousTest, PidTermsOnARamp) {
  RunResult r = RunPidTerms("{type: Ramp, slope: 1}");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  auto p = [](double t) { return 2.5 * t; };
  auto i = [](double t) { return 0.5 + 1.5 * t * t; };
  auto d = [](double t) { return 0.2 * (1 - std::exp(-10 * t)); };
  EXPECT_LT(MaxError(s, "p", p), kPidTol);
  EXPECT_LT(MaxError(s, "i", i), kPidTol);
  EXPECT_LT(MaxError(s, "d", d), kPidTol);
  EXPECT_LT(MaxError(s, "pid", [&](double t) { return p(t) + i(t) + d(t); }), kPidTol);
}

TEST(ContinuousTest, PidTermsOnAStep) {
  // A step at t = 0: the derivative term jumps to D N and decays as D N e^{-Nt}.
  RunResult r = RunPidTerms("{type: Constant, value: 1}");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  auto p = [](double) { return 2.5; };
  auto i = [](double t) { return 0.5 + 3 * t; };
  auto d = [](double t) { return 0.2 * 10 * std::exp(-10 * t); };
  EXPECT_LT(MaxError(s, "p", p), kPidTol);
  EXPECT_LT(MaxError(s, "i", i), kPidTol);
  EXPECT_LT(MaxError(s, "d", d), kPidTol);
  EXPECT_NEAR(s.At("d", 0), 2, 1e-12);  // the filter state starts at 0
  EXPECT_LT(MaxError(s, "pid", [&](double t) { return p(t) + i(t) + d(t); }), kPidTol);
}

TEST(ContinuousTest, PidTermsOnASine) {
  RunResult r = RunPidTerms("{type: Sine, frequency: 2}");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  auto p = [](double t) { return 2.5 * std::sin(2 * t); };
  auto i = [](double t) { return 0.5 + 3 * (1 - std::cos(2 * t)) / 2; };
  auto d = [](double t) { return DerivativeOfSine(0.2, 10, 2, t); };
  EXPECT_LT(MaxError(s, "p", p), kPidTol);
  EXPECT_LT(MaxError(s, "i", i), kPidTol);
  EXPECT_LT(MaxError(s, "d", d), kPidTol);
  EXPECT_LT(MaxError(s, "pid", [&](double t) { return p(t) + i(t) + d(t); }), kPidTol);
}

TEST(ContinuousTest, PidFilterCoefficientN) {
  // The derivative of a step through filters N = 5 and N = 1000 (the default 100 in between):
  // D N e^{-Nt}; the larger N, the closer to an ideal derivative. Driven by a sine of frequency
  // 1, N = 1000 is within 1e-3 relative of D cos t once the transient has died.
  RunResult r = RunYaml(Diagram(R"(  e: {type: Constant, value: 1}
  w: {type: Sine}
  slow: {type: PID, P: 0, D: 0.5, N: 5}
  fast: {type: PID, P: 0, D: 0.5, N: 1000}
  dflt: {type: PID, P: 0, D: 0.5}
  sine: {type: PID, P: 0, D: 0.5, N: 1000}
  scope: {type: Scope, inputs: [slow, fast, dflt, sine]}
)",
                                "  - e -> slow, fast, dflt\n  - w -> sine\n  - slow -> scope.slow\n"
                                "  - fast -> scope.fast\n  - dflt -> scope.dflt\n"
                                "  - sine -> scope.sine\n",
                                2, kTight));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  // Relative 1e-7 of the initial jump D N (2.5, 500, 50).
  EXPECT_LT(MaxError(s, "slow", [](double t) { return 2.5 * std::exp(-5 * t); }), 2.5e-7);
  EXPECT_LT(MaxError(s, "fast", [](double t) { return 500 * std::exp(-1000 * t); }), 5e-5);
  EXPECT_LT(MaxError(s, "dflt", [](double t) { return 50 * std::exp(-100 * t); }), 5e-6);
  EXPECT_LT(MaxError(s, "sine", [](double t) { return DerivativeOfSine(0.5, 1000, 1, t); }), 1e-7);
  EXPECT_LT(MaxError(
                s, "sine", [](double t) { return 0.5 * std::cos(t); }, 0.05),
            1e-3 * 0.5);
}

// e = +1 until t = 3, then -1. An integrator with I = 1 limited to [-5, 1]:
//   clamping:   y = t up to 1, held at 1 (the integrator stops) until 3, then 1 - (t - 3)
//               down to -5 at t = 9, held there;
//   plain:      the integrator winds up to 3 and the saturated output stays at 1 until
//               t = 5 (6 - t = 1): the overshoot clamping avoids.
double ClampedIntegral(double t) {
  if (t <= 1) return t;
  if (t <= 3) return 1;
  return std::max(1 - (t - 3), -5.0);
}
double WoundUpIntegral(double t) { return std::clamp(t <= 3 ? t : 6 - t, -5.0, 1.0); }

TEST(ContinuousTest, PidClampingAntiWindup) {
  RunResult r = RunYaml(Diagram(R"(  e: {type: Step, time: 3, before: 1, after: -1}
  zc: {type: PID, P: 0, I: 1, upper: 1, lower: -5}
  direct: {type: PID, P: 0, I: 1, upper: 1, lower: -5, zero_crossing: false}
  free: {type: PID, P: 0, I: 1}
  sat: {type: Saturation, upper: 1, lower: -5}
  pi: {type: PID, P: 1, I: 1, upper: 2}
  scope: {type: Scope, inputs: [zc, direct, plain, pi]}
)",
                                "  - e -> zc, direct, free, pi\n  - free -> sat\n"
                                "  - zc -> scope.zc\n  - direct -> scope.direct\n"
                                "  - sat -> scope.plain\n  - pi -> scope.pi\n",
                                10, kTight));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  // With zero crossings the saturation instants are located: 1e-7 (the solver's error).
  EXPECT_LT(MaxError(s, "zc", ClampedIntegral), 1e-7);
  // Evaluated directly the limits still hold, to the solver's handling of the kink: 1e-4.
  EXPECT_LT(MaxError(s, "direct", ClampedIntegral), 1e-4);
  // The plain integrator behind a Saturation winds up.
  EXPECT_LT(MaxError(s, "plain", WoundUpIntegral), 1e-7);
  EXPECT_NEAR(s.At("zc", 4), 0, 1e-7);
  EXPECT_NEAR(s.At("plain", 4), 1, 1e-7);
  // P = 1, I = 1, upper 2: v = e + z_i saturates at t = 1 (z_i = 1, held); after the step
  // v = -1 + z_i = 0 leaves the limit and z_i falls: y = -(t - 3).
  EXPECT_LT(MaxError(
                s, "pi", [](double t) { return t <= 1  ? 1 + t
                                               : t < 3 ? 2
                                                       : -(t - 3); }, 0, 2.99),
            1e-7);
  EXPECT_LT(MaxError(
                s, "pi", [](double t) { return -(t - 3); }, 3.01),
            1e-7);
}

TEST(ContinuousTest, PidLimitErrors) {
  std::string err = testing::CompileError(
      Diagram("  e: {type: Constant, value: 1}\n  c: {type: PID, upper: -1, lower: 1}\n"
              "  t: {type: Terminator}\n",
              "  - e -> c\n  - c -> t\n"));
  EXPECT_NE(err.find("lower"), std::string::npos) << err;
  err = testing::CompileError(Diagram(
      "  e: {type: Constant, value: 1}\n  c: {type: PID, D: 1, N: 0}\n  t: {type: Terminator}\n",
      "  - e -> c\n  - c -> t\n"));
  EXPECT_NE(err.find("N"), std::string::npos) << err;
}

// ============================== PadeDelay ==============================

// The Pade coefficients of exp(-sT) of order n, ascending powers of s, from the ratio of
// consecutive terms c_{k+1}/c_k = (n-k) / ((2n-k)(k+1)) * T (c_0 = 1): the denominator's; the
// numerator's are (-1)^k times those. Computed in exact rational arithmetic for T = p/q.
struct Rational {
  long long num, den;
};
long long Gcd(long long a, long long b) { return b == 0 ? (a < 0 ? -a : a) : Gcd(b, a % b); }
Rational Reduce(Rational r) {
  long long g = Gcd(r.num, r.den);
  return {r.num / g, r.den / g};
}
std::vector<Rational> PadeByRecursion(int n, long long t_num, long long t_den) {
  std::vector<Rational> c{{1, 1}};
  for (int k = 0; k < n; ++k) {
    Rational r = c.back();
    r = Reduce({r.num * (n - k) * t_num, r.den * (2 * n - k) * (k + 1) * t_den});
    c.push_back(r);
  }
  return c;
}

TEST(ContinuousTest, PadeRecursionGivesTheKnownLowOrders) {
  // The recursion itself, against textbook forms with T = 1: order 1 (1 - s/2)/(1 + s/2),
  // order 2 denominator 1 + s/2 + s^2/12, order 3 1 + s/2 + s^2/10 + s^3/120.
  auto c1 = PadeByRecursion(1, 1, 1), c2 = PadeByRecursion(2, 1, 1), c3 = PadeByRecursion(3, 1, 1);
  EXPECT_EQ(c1[1].num * 2, c1[1].den);
  EXPECT_EQ(c2[1].num * 2, c2[1].den);
  EXPECT_EQ(c2[2].num * 12, c2[2].den);
  EXPECT_EQ(c3[2].num * 10, c3[2].den);
  EXPECT_EQ(c3[3].num * 120, c3[3].den);
}

// The step response of num/den (descending powers, distinct poles p_i, none at 0) by partial
// fractions: G(0) + sum_i num(p_i) / (den'(p_i) p_i) e^{p_i t}. Independent of any
// realisation (for the Pade denominators the companion matrix exponential is too badly
// conditioned at order 6 to serve as a reference to 1e-7).
double StepByResidues(const std::vector<double>& num, const std::vector<double>& den, double t) {
  const int n = static_cast<int>(den.size()) - 1;
  Eigen::VectorXd ascending(n + 1);
  for (int k = 0; k <= n; ++k) ascending[k] = den[n - k];
  Eigen::PolynomialSolver<double, Eigen::Dynamic> solver(ascending);
  auto eval = [](const std::vector<double>& c, std::complex<double> s) {
    std::complex<double> v = 0;
    for (double ck : c) v = v * s + ck;  // Horner, descending
    return v;
  };
  std::vector<double> dden;
  for (int k = 0; k < n; ++k) dden.push_back(den[k] * (n - k));
  std::complex<double> y = eval(num, 0) / eval(den, 0);
  for (const std::complex<double>& p : solver.roots())
    y += eval(num, p) / (eval(dden, p) * p) * std::exp(p * t);
  return y.real();
}

TEST(ContinuousTest, PadeDelayOrdersOneToSixMatchThePadeFormula) {
  // For each order, the block's step response against the step response of the transfer
  // function whose coefficients the recursion gives (T = 3/10), by partial fractions. A step
  // response determines a rational transfer function, so
  // agreement to 1e-6 over [0, 3] checks the coefficients.
  std::string blocks = "  u: {type: Constant, value: 1}\n";
  std::string connections;
  std::string inputs;
  for (int n = 1; n <= 6; ++n) {
    std::string name = "p" + std::to_string(n);
    blocks += "  " + name + ": {type: PadeDelay, delay: 0.3, order: " + std::to_string(n) + "}\n";
    connections += "  - u -> " + name + "\n  - " + name + " -> scope." + name + "\n";
    inputs += (n > 1 ? ", " : "") + name;
  }
  blocks += "  scope: {type: Scope, inputs: [" + inputs + "]}\n";
  RunResult r = RunYaml(Diagram(blocks, connections, 3, kTight));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  for (int n = 1; n <= 6; ++n) {
    std::vector<Rational> c = PadeByRecursion(n, 3, 10);
    std::vector<double> num(n + 1), den(n + 1);  // descending powers
    for (int k = 0; k <= n; ++k) {
      double ck = static_cast<double>(c[k].num) / static_cast<double>(c[k].den);
      den[n - k] = ck;
      num[n - k] = k % 2 == 0 ? ck : -ck;
    }
    // 1e-7: the solver's error at rel_tol 1e-10 on these stiffer systems (poles to ~ -40).
    EXPECT_LT(MaxError(Scope(r), "p" + std::to_string(n),
                       [&](double t) { return StepByResidues(num, den, t); }),
              1e-7)
        << "order " << n;
    // The all-pass starts at its high-frequency gain (-1)^n and ends at the DC gain 1.
    EXPECT_NEAR(Scope(r).At("p" + std::to_string(n), 0), n % 2 == 0 ? 1 : -1, 1e-12);
    EXPECT_NEAR(Scope(r).At("p" + std::to_string(n), 3), 1, 1e-6);
  }
}

TEST(ContinuousTest, PadeDelayOrderOneStepResponse) {
  // G_D(s) = (-s + 21.46)/(s + 21.46) is order 1 with delay 2/21.46: 1 - 2 exp(-21.46 t).
  RunResult r = RunYaml(
      Diagram(R"(  u: {type: Constant, value: 1}
  p: {type: PadeDelay, delay: 2 / 21.46}
  zero: {type: PadeDelay, delay: 0, order: 4}
  w: {type: Sine}
  scope: {type: Scope, inputs: [y, z]}
)",
              "  - u -> p\n  - w -> zero\n  - p -> scope.y\n  - zero -> scope.z\n", 1, kTight));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  // 1e-8: the solver's error at rel_tol 1e-10.
  EXPECT_LT(MaxError(Scope(r), "y", [](double t) { return 1 - 2 * std::exp(-21.46 * t); }), 1e-8);
  // delay 0 is a pass-through (exactly).
  EXPECT_LT(MaxError(Scope(r), "z", [](double t) { return std::sin(t); }), 1e-15);
}

TEST(ContinuousTest, PadeDelayParameterErrors) {
  auto error = [](const std::string& params) {
    return testing::CompileError(
        Diagram("  u: {type: Constant, value: 1}\n  p: {type: PadeDelay, " + params +
                    "}\n  t: {type: Terminator}\n",
                "  - u -> p\n  - p -> t\n"));
  };
  EXPECT_NE(error("delay: 1, order: 11").find("order"), std::string::npos);
  EXPECT_NE(error("delay: 1, order: 0").find("order"), std::string::npos);
  EXPECT_NE(error("delay: -1").find("delay"), std::string::npos);
  EXPECT_EQ(error("delay: 1, order: 10"), "");
}

// ============================== TransportDelay ==============================

// sin(t - T) after T, `initial` before: the delayed sine.
auto DelayedSine(double delay, double initial) {
  return [=](double t) { return t < delay ? initial : std::sin(t - delay); };
}

TEST(ContinuousTest, TransportDelayOfASine) {
  // The bound of the linear interpolation between steps the history once was, h^2/8 max|u''|
  // with max_step 0.01: 1.25e-5 (the history is now kept to the tolerances; the default-settings
  // accuracy tests are in transport_delay_test.cc). One state, an integrator of the sine, so
  // that the solver takes steps of its own size.
  RunResult r = RunYaml(Diagram(R"(  w: {type: Sine}
  d: {type: TransportDelay, delay: 0.5, initial: 2}
  x: {type: Integrator}
  scope: {type: Scope, inputs: [y, x]}
)",
                                "  - w -> d, x\n  - d -> scope.y\n  - x -> scope.x\n", 10,
                                ", max_step: 0.01"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_LT(MaxError(Scope(r), "y", DelayedSine(0.5, 2)), 1.3e-5);
  EXPECT_EQ(Scope(r).At("y", 0.49), 2);  // `initial` before t = delay, exactly
}

TEST(ContinuousTest, TransportDelayShorterThanTheSolverStep) {
  // The integrator of a sine alone lets CVODE take steps of ~0.1 and more; a delay of 0.02
  // caps them at 0.02 (DeclareMaxStep). 5e-5 is the bound linear interpolation between those
  // steps would meet (0.02^2/8); the history does far better.
  RunResult r = RunYaml(Diagram(R"(  w: {type: Sine}
  d: {type: TransportDelay, delay: 0.02}
  x: {type: Integrator}
  scope: {type: Scope, inputs: [y, x]}
)",
                                "  - w -> d, x\n  - d -> scope.y\n  - x -> scope.x\n", 10));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_LT(MaxError(Scope(r), "y", DelayedSine(0.02, 0)), 5e-5);
  // The integrator is unaffected: 1 - cos t to the solver's tolerance (rel_tol 1e-6).
  EXPECT_LT(MaxError(Scope(r), "x", [](double t) { return 1 - std::cos(t); }), 1e-5);
}

TEST(ContinuousTest, TransportDelayWithATinyMaxStep) {
  // max_step 1e-3: even linear interpolation would err by <= 1e-6/8 = 1.25e-7 (plus the
  // solver's error on the sine, none: the sine is a source).
  RunResult r = RunYaml(Diagram(R"(  w: {type: Sine, frequency: 2}
  d: {type: TransportDelay, delay: 0.7}
  scope: {type: Scope, inputs: [y]}
)",
                                "  - w -> d\n  - d -> scope.y\n", 5, ", max_step: 0.001"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  // |u''| = 4 for sin 2t: 4 * 1.25e-7 = 5e-7.
  EXPECT_LT(MaxError(Scope(r), "y", [](double t) { return t < 0.7 ? 0 : std::sin(2 * (t - 0.7)); }),
            5e-7);
}

TEST(ContinuousTest, TransportDelayInAFeedbackLoop) {
  // x' = -x(t - 1), with the delay's output 1 before t = 1 (its `initial`), x(0) = 1. By the
  // method of steps: x = 1 - t on [0, 1], x = t^2/2 - 2t + 3/2 on [1, 2], and on [2, 3]
  // x = -1/2 - ∫_2^t ((s-1)^2/2 - 2(s-1) + 3/2) ds. The delay is not direct feedthrough, so
  // this is no algebraic loop. max_step 0.01: interpolation error of x (|x''| <= 1) at most
  // 1.25e-5, integrated over a second: 1e-4 at most.
  RunResult r =
      RunYaml(Diagram(R"(  d: {type: TransportDelay, delay: 1, initial: 1}
  g: {type: Gain, gain: -1}
  x: {type: Integrator, initial: 1}
  scope: {type: Scope, inputs: [x]}
)",
                      "  - x -> d, scope.x\n  - d -> g\n  - g -> x\n", 3, ", max_step: 0.01"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  auto exact = [](double t) {
    if (t <= 1) return 1 - t;
    if (t <= 2) return t * t / 2 - 2 * t + 1.5;
    // ∫_2^t of (s-1)^2/2 - 2(s-1) + 3/2 ds = [(s-1)^3/6 - (s-1)^2 + 3s/2]_2^t
    auto f = [](double s) { return std::pow(s - 1, 3) / 6 - (s - 1) * (s - 1) + 1.5 * s; };
    return -0.5 - (f(t) - f(2));
  };
  EXPECT_LT(MaxError(Scope(r), "x", exact), 1e-4);
}

TEST(ContinuousTest, TransportDelayHistoryStaysBounded) {
  // A run of 2000 s with steps of at most 0.01 (2e5 steps): the history holds the last delay,
  // sampled twice per step (the fewest the engine takes; the sine needs no more at rel_tol
  // 1e-6): about 0.5 / 0.005 = 100 samples, however long the run. Observed through a
  // process-wide peak counter the block keeps for tests.
  ResetTransportDelayPeakHistoryForTesting();
  RunResult r = RunYaml(Diagram(R"(  w: {type: Sine}
  d: {type: TransportDelay, delay: 0.5}
  scope: {type: Scope, inputs: [y]}
)",
                                "  - w -> d\n  - d -> scope.y\n", 2000, ", max_step: 0.01", 1));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_GT(r.steps, 100000);
  EXPECT_LE(TransportDelayPeakHistoryForTesting(), 110u);
  EXPECT_GE(TransportDelayPeakHistoryForTesting(), 95u);
  // And the output is still right at the end: 1.25e-5, as above.
  EXPECT_LT(MaxError(Scope(r), "y", DelayedSine(0.5, 0), 1990), 1.3e-5);
}

TEST(ContinuousTest, TransportDelayWithRk4AndADelayShorterThanTheStep) {
  // A fixed step of 0.01 and a delay of 0.004: RK4's stages ask for the input up to 0.006 past
  // the last recorded step, which the block extrapolates linearly from the last two entries
  // (error ~ (0.016)^2/2 ~ 1.3e-4 on a unit sine). 2e-4 it is.
  RunResult r = RunYaml(Diagram(R"(  w: {type: Sine}
  d: {type: TransportDelay, delay: 0.004}
  x: {type: Integrator}
  scope: {type: Scope, inputs: [y]}
)",
                                "  - w -> d\n  - d -> x\n  - x -> scope.y\n", 5,
                                ", solver: rk4, step: 0.01"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  // The integral of the delayed sine: 1 - cos(t - 0.004) - (1 - cos(0)) ... from t = 0.004.
  EXPECT_LT(
      MaxError(Scope(r), "y", [](double t) { return t < 0.004 ? 0 : 1 - std::cos(t - 0.004); }),
      2e-4);
}

// ============================== Integrator ==============================

// A test-only sink that records (t, in) at every major step (CompleteMajorStep: after every
// accepted step and every event), so that tests can see where the solver's major points are.
class MajorStepProbe : public Block {
 public:
  explicit MajorStepProbe(const BlockParams& p) : name_(p.block_name()) {
    DeclareInput("in", 1, /*direct_feedthrough=*/false);
  }
  void CalcOutputs(Context& /*ctx*/) const override {}
  void CompleteMajorStep(Context& ctx) const override {
    Log()[name_].push_back({ctx.time(), ctx.input_scalar(0)});
  }
  static std::map<std::string, std::vector<std::pair<double, double>>>& Log() {
    static std::map<std::string, std::vector<std::pair<double, double>>> log;
    return log;
  }

 private:
  std::string name_;
};

BlockTypeInfo MajorStepProbeInfo() {
  BlockTypeInfo info;
  info.name = "TestMajorStepProbe";
  info.family = "Test";
  info.description = "Test only: records its input at every major step.";
  info.inputs = {{"in", "1", "no", "the signal recorded"}};
  info.factory = [](const BlockParams& p) { return std::make_unique<MajorStepProbe>(p); };
  return info;
}
WIRESIM_REGISTER_BLOCK(MajorStepProbeInfo);

TEST(ContinuousTest, IntegratorUnlimitedScalarVectorAndLoop) {
  // x' = cos t: sin t; a vector initial state [1, 2] fed [1, -1]: [1 + t, 2 - t]; a pure loop
  // x' = -x through a Gain (no width anywhere: the integrator's default width 1): e^{-t}.
  RunResult r = RunYaml(Diagram(R"(  w: {type: Sine, phase: pi / 2}
  x: {type: Integrator}
  c: {type: Constant, value: [1, -1]}
  v: {type: Integrator, initial: [1, 2]}
  g: {type: Gain, gain: -1}
  e: {type: Integrator, initial: 1}
  scope: {type: Scope, inputs: [x, v, e]}
)",
                                "  - w -> x\n  - c -> v\n  - e -> g\n  - g -> e\n"
                                "  - x -> scope.x\n  - v -> scope.v\n  - e -> scope.e\n",
                                3, kTight));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  // 1e-8: the solver's error at rel_tol 1e-10.
  EXPECT_LT(MaxError(s, "x", [](double t) { return std::sin(t); }), 1e-8);
  EXPECT_LT(MaxError(s, "v[1]", [](double t) { return 1 + t; }), 1e-8);
  EXPECT_LT(MaxError(s, "v[2]", [](double t) { return 2 - t; }), 1e-8);
  EXPECT_LT(MaxError(s, "e", [](double t) { return std::exp(-t); }), 1e-8);
}

// x' = cos t, x(0) = 0, limits [-0.5, 0.5]. The state follows sin t to 0.5 at pi/6, is held
// while cos t > 0 (to pi/2), falls as sin t - 0.5 to -0.5 at pi, is held to 3pi/2, rises as
// sin t + 0.5 to 0.5 at 2pi, is held to 5pi/2, falls as sin t - 0.5 to -0.5 at 3pi, and is held
// to the end (10 < 7pi/2).
double LimitedSine(double t) {
  if (t <= kPi / 6) return std::sin(t);
  if (t <= kPi / 2) return 0.5;
  if (t <= kPi) return std::sin(t) - 0.5;
  if (t <= 1.5 * kPi) return -0.5;
  if (t <= 2 * kPi) return std::sin(t) + 0.5;
  if (t <= 2.5 * kPi) return 0.5;
  if (t <= 3 * kPi) return std::sin(t) - 0.5;
  return -0.5;
}

std::string LimitedIntegratorDiagram(bool zero_crossing, const std::string& settings = kTight) {
  return Diagram(std::string(R"(  w: {type: Sine, phase: pi / 2}
  x: {type: Integrator, upper: 0.5, lower: -0.5, zero_crossing: )") +
                     (zero_crossing ? "true" : "false") + R"(}
  probe: {type: TestMajorStepProbe}
  scope: {type: Scope, inputs: [x]}
)",
                 "  - w -> x\n  - x -> scope.x, probe\n", 10, settings);
}

TEST(ContinuousTest, IntegratorLimitsLocateTheCrossings) {
  MajorStepProbe::Log().clear();
  RunResult r = RunYaml(LimitedIntegratorDiagram(true));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  // Between the instants, the trajectory: 1e-9 (the solver's error at rel_tol 1e-10). An error
  // e in the state moves an entry by e / |u| (|u| = 1 at pi, 2pi, 3pi), hence the tight run.
  EXPECT_LT(MaxError(Scope(r), "x", LimitedSine), 1e-9);

  // Every analytic switching instant is a major step, to 1e-9 s: the entries (x reaching a
  // limit, located on x - limit) and the releases (u = cos t crossing zero, located on u).
  const std::vector<std::pair<double, double>>& log = MajorStepProbe::Log()["probe"];
  ASSERT_FALSE(log.empty());
  struct Hold {
    double from, to, level;
  };
  const std::vector<Hold> holds = {{kPi / 6, kPi / 2, 0.5},
                                   {kPi, 1.5 * kPi, -0.5},
                                   {2 * kPi, 2.5 * kPi, 0.5},
                                   {3 * kPi, 10, -0.5}};
  auto nearest = [&](double t) {
    double best = 1e300;
    for (const auto& [tm, y] : log) best = std::min(best, std::abs(tm - t));
    return best;
  };
  for (const Hold& h : holds) {
    EXPECT_LT(nearest(h.from), 1e-9) << "entry at " << h.from;
    if (h.to < 10) {
      EXPECT_LT(nearest(h.to), 1e-9) << "release at " << h.to;
    }
    // The first major point at the limit is the located entry (the state set exactly to it),
    // and every major point inside the hold is exactly at the limit.
    double first_at_limit = 1e300;
    for (const auto& [tm, y] : log) {
      if (tm > h.from - 0.1 && tm < h.to && y == h.level)
        first_at_limit = std::min(first_at_limit, tm);
      if (tm > h.from + 1e-9 && tm < h.to - 1e-9) {
        EXPECT_EQ(y, h.level) << "at t = " << tm;
      }
    }
    EXPECT_NEAR(first_at_limit, h.from, 1e-9);
  }
  // Between holds (a little after a release, where x leaves the limit quadratically), the
  // state is strictly inside the limits.
  for (const auto& [tm, y] : log) {
    bool inside_hold = false;
    for (const Hold& h : holds) inside_hold |= tm > h.from - 1e-9 && tm < h.to + 1e-4;
    if (!inside_hold) {
      EXPECT_LT(y, 0.5) << "at t = " << tm;
      EXPECT_GT(y, -0.5) << "at t = " << tm;
    }
  }
}

TEST(ContinuousTest, IntegratorLimitsWithoutZeroCrossings) {
  // zero_crossing: false locates nothing: no events (7 fewer than with them: 4 entries and 3
  // releases) and no major step lands on the instants. The modes change at major steps only:
  // the state overshoots a limit until the next major step (the output is clamped meanwhile,
  // and the state put back on the limit there), and a held state follows u as soon as it turns
  // inwards, so the kinks cost only the solver's own error: 1e-6 at rel_tol 1e-8 (observed
  // 5e-8).
  RunResult with = RunYaml(LimitedIntegratorDiagram(true));
  MajorStepProbe::Log().clear();
  RunResult without = RunYaml(LimitedIntegratorDiagram(false, ", rel_tol: 1e-8, abs_tol: 1e-10"));
  ASSERT_EQ(with.exit_status, 0) << with.error;
  ASSERT_EQ(without.exit_status, 0) << without.error;
  EXPECT_EQ(with.events - without.events, 7);
  EXPECT_LT(MaxError(Scope(without), "x", LimitedSine), 1e-6);
  for (double y : Scope(without).Column("x")) {
    EXPECT_LE(y, 0.5);
    EXPECT_GE(y, -0.5);
  }
  // No major point within 1e-9 of the entry at pi (it is not located).
  double closest = 1e300;
  for (const auto& [tm, y] : MajorStepProbe::Log()["probe"])
    closest = std::min(closest, std::abs(tm - kPi));
  EXPECT_GT(closest, 1e-9);
}

TEST(ContinuousTest, IntegratorStartsAtAndOnItsLimits) {
  // initial 2 with upper 1 starts at 1 and is held while u = 1 > 0; u = cos t then... here
  // u = 1 - t: held until t = 1, then x = 1 - (t - 1)^2 / 2.
  RunResult r = RunYaml(Diagram(R"(  u: {type: Ramp, slope: -1, initial: 1}
  x: {type: Integrator, initial: 2, upper: 1}
  scope: {type: Scope, inputs: [x]}
)",
                                "  - u -> x\n  - x -> scope.x\n", 3, kTight));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_LT(
      MaxError(Scope(r), "x", [](double t) { return t <= 1 ? 1 : 1 - (t - 1) * (t - 1) / 2; }),
      1e-8);
}

TEST(ContinuousTest, IntegratorLimitErrors) {
  std::string err = testing::CompileError(
      Diagram("  u: {type: Constant, value: 1}\n  x: {type: Integrator, upper: 0, lower: 1}\n"
              "  t: {type: Terminator}\n",
              "  - u -> x\n  - x -> t\n"));
  EXPECT_NE(err.find("lower"), std::string::npos) << err;
}

}  // namespace
}  // namespace wiresim
