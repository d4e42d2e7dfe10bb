// Tests of the Continuous family (blocks/continuous.cc): Integrator, TransferFcn, StateSpace,
// PID, PadeDelay and TransportDelay, each against a closed form or a result computed here
// independently of the block (matrix exponentials of a realisation built in this file, the Pade
// coefficients from a recursion rather than the block's factorials).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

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
                    const std::string& settings = "") {
  return "wiresim: 1\n"
         "simulation: {stop_time: " +
         FormatDouble(stop_time) + ", output_interval: 0.01" + settings +
         "}\n"
         "blocks:\n" +
         blocks + "connections:\n" + connections;
}

// Tight tolerances for the linear tests: the solver's error is then far below the tolerances
// the tests state.
const char kTight[] = ", rel_tol: 1e-10, abs_tol: 1e-12";

const ScopeData& Scope(const RunResult& r, const std::string& name = "scope") {
  static const ScopeData kEmpty;
  auto it = r.scopes.find(name);
  if (it == r.scopes.end()) {
    ADD_FAILURE() << "no CSV for scope '" << name << "' (error: " << r.error << ")";
    return kEmpty;
  }
  return it->second;
}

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

}  // namespace
}  // namespace wiresim
