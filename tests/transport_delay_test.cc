// Accuracy of the TransportDelay with the default settings (no hand-set max_step): the delayed
// signal and a delay differential equation against closed forms, at several tolerances, and the
// bound on the history's memory.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "blocks/continuous.h"
#include "engine/value.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::RunResult;
using testing::RunYaml;
using testing::Scope;
using testing::ScopeData;

std::string Settings(double stop_time, double rel_tol, double abs_tol) {
  return "wiresim: 1\nsimulation: {stop_time: " + FormatDouble(stop_time) +
         ", rel_tol: " + FormatDouble(rel_tol) + ", abs_tol: " + FormatDouble(abs_tol) + "}\n";
}

// Sine (2 rad/s) -> TransportDelay(0.7) -> Scope, over 10 s.
RunResult DelayedSine(double rel_tol, double abs_tol) {
  return RunYaml(Settings(10, rel_tol, abs_tol) + R"(blocks:
  w: {type: Sine, frequency: 2}
  d: {type: TransportDelay, delay: 0.7}
  scope: {type: Scope, inputs: [y]}
connections:
  - w -> d
  - d -> scope.y
)");
}

double DelayedSineError(const ScopeData& s) {
  std::vector<double> t = s.Column("time"), y = s.Column("y");
  double worst = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    double exact = t[k] < 0.7 ? 0 : std::sin(2 * (t[k] - 0.7));
    worst = std::max(worst, std::abs(y[k] - exact));
  }
  return worst;
}

// x' = -x(t - 1), x = 1 for t <= 0, over 5 s: the delay's `initial` is the past.
RunResult DelayEquation(double rel_tol, double abs_tol) {
  return RunYaml(Settings(5, rel_tol, abs_tol) + R"(blocks:
  d: {type: TransportDelay, delay: 1, initial: 1}
  g: {type: Gain, gain: -1}
  x: {type: Integrator, initial: 1}
  scope: {type: Scope, inputs: [x]}
connections:
  - x -> d, scope.x
  - d -> g
  - g -> x
)");
}

// The method of steps, in exact polynomial arithmetic: on [k, k+1], with s = t - k in [0, 1],
// x_k(s) = x_{k-1}(1) - integral_0^s x_{k-1}(r) dr, starting from x_{-1} = 1 (the past).
// Coefficients of s^0, s^1, ... per interval.
std::vector<std::vector<double>> MethodOfSteps(int intervals) {
  std::vector<std::vector<double>> pieces;
  std::vector<double> prev{1.0};
  for (int k = 0; k < intervals; ++k) {
    double at_one = 0;
    for (double c : prev) at_one += c;
    std::vector<double> next{at_one};
    for (size_t j = 0; j < prev.size(); ++j) next.push_back(-prev[j] / static_cast<double>(j + 1));
    pieces.push_back(next);
    prev = next;
  }
  return pieces;
}

double DelayEquationExact(double t, const std::vector<std::vector<double>>& pieces) {
  int k = std::min(static_cast<int>(std::floor(t)), static_cast<int>(pieces.size()) - 1);
  double s = t - k, value = 0;
  for (size_t j = pieces[k].size(); j-- > 0;) value = value * s + pieces[k][j];
  return value;
}

double DelayEquationError(const ScopeData& s) {
  auto pieces = MethodOfSteps(5);
  std::vector<double> t = s.Column("time"), x = s.Column("x");
  double worst = 0;
  for (size_t k = 0; k < t.size(); ++k)
    worst = std::max(worst, std::abs(x[k] - DelayEquationExact(t[k], pieces)));
  return worst;
}

TEST(TransportDelayAccuracyTest, MethodOfStepsReference) {
  // The reference itself, against the pieces worked by hand: 1 - t on [0, 1], and
  // t^2/2 - 2t + 3/2 on [1, 2].
  auto pieces = MethodOfSteps(5);
  EXPECT_DOUBLE_EQ(DelayEquationExact(0.5, pieces), 0.5);
  EXPECT_DOUBLE_EQ(DelayEquationExact(1.5, pieces), 1.5 * 1.5 / 2 - 3 + 1.5);
  // Continuity at each joint.
  for (int k = 1; k < 5; ++k)
    EXPECT_NEAR(DelayEquationExact(k - 1e-12, pieces), DelayEquationExact(k, pieces), 1e-11);
}

TEST(TransportDelayAccuracyTest, DelayedSineWithinTheTolerance) {
  // Issue 8: the history kept step end points only and interpolated linearly (error 0.232).
  RunResult r = DelayedSine(1e-10, 1e-8);
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_LT(DelayedSineError(Scope(r)), 1e-6);
  EXPECT_EQ(Scope(r).At("y", 0.69), 0);  // `initial` before the delay, exactly
}

TEST(TransportDelayAccuracyTest, DelayEquationAgainstTheMethodOfSteps) {
  // Issue 8: 1.2e-2 at rel_tol 1e-10, when the history was step end points.
  RunResult r = DelayEquation(1e-10, 1e-8);
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_LT(DelayEquationError(Scope(r)), 1e-6);
}

TEST(TransportDelayAccuracyTest, ErrorFallsWithTheTolerance) {
  // The table of docs/user-guide.md (abs_tol = rel_tol / 100, so that the relative tolerance
  // is the one in force). Each error is below 100 times the tolerance and falls with it.
  double tols[] = {1e-6, 1e-8, 1e-10};
  double sine[3], dde[3];
  long sine_steps[3], dde_steps[3];
  for (int i = 0; i < 3; ++i) {
    RunResult a = DelayedSine(tols[i], tols[i] / 100);
    RunResult b = DelayEquation(tols[i], tols[i] / 100);
    ASSERT_EQ(a.exit_status, 0) << a.error;
    ASSERT_EQ(b.exit_status, 0) << b.error;
    sine[i] = DelayedSineError(Scope(a));
    dde[i] = DelayEquationError(Scope(b));
    sine_steps[i] = a.steps;
    dde_steps[i] = b.steps;
    std::printf("rel_tol %-6g  delayed sine %.2e (%ld steps)  delay equation %.2e (%ld steps)\n",
                tols[i], sine[i], sine_steps[i], dde[i], dde_steps[i]);
    EXPECT_LT(sine[i], 100 * tols[i]);
    EXPECT_LT(dde[i], 100 * tols[i]);
  }
  EXPECT_LT(sine[1], sine[0]);
  EXPECT_LT(sine[2], sine[1]);
  EXPECT_LT(dde[1], dde[0]);
  EXPECT_LT(dde[2], dde[1]);
}

TEST(TransportDelayAccuracyTest, JumpInTheDelayedSignalStaysAJump) {
  // A Step at 1 delayed by 0.5: the history must not smooth the edge into its neighbours
  // (a high-order stencil across a jump rings). Exactly 0 before 1.5, exactly 1 after.
  RunResult r = RunYaml(Settings(4, 1e-6, 1e-8) + R"(blocks:
  u: {type: Step, time: 1}
  w: {type: Sine}
  s: {type: Sum, signs: "++"}
  d: {type: TransportDelay, delay: 0.5}
  scope: {type: Scope, inputs: [y, u]}
connections:
  - u -> s.in1
  - w -> s.in2
  - s -> d
  - d -> scope.y
  - u -> scope.u
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  std::vector<double> t = Scope(r).Column("time"), y = Scope(r).Column("y");
  double worst = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    double tau = t[k] - 0.5;
    double exact = tau < 0 ? 0 : (tau >= 1 ? 1 : 0) + std::sin(tau);
    worst = std::max(worst, std::abs(y[k] - exact));
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(TransportDelayAccuracyTest, HistoryLimitIsALocatedError) {
  // A history that would outgrow its memory limit fails the run naming the block (issue 9:
  // it ended in a bare std::bad_alloc). The limit is lowered here so that the test is fast.
  SetTransportDelayHistoryLimitForTesting(40);
  RunResult r = RunYaml(Settings(10, 1e-6, 1e-8) + R"(blocks:
  w: {type: Sine}
  slow: {type: TransportDelay, delay: 5}
  scope: {type: Scope, inputs: [y]}
connections:
  - w -> slow
  - slow -> scope.y
)");
  SetTransportDelayHistoryLimitForTesting(0);
  EXPECT_EQ(r.exit_status, 1);
  EXPECT_NE(r.error.find("'slow'"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("history"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace wiresim
