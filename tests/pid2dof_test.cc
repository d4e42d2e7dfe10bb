// Tests of PID2DOF (blocks/continuous.cc): the setpoint weights against the closed form of
// the open-loop response to a reference step, and the b = c = 1 case against PID in a loop.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::RunResult;
using testing::RunYaml;
using testing::ScopeData;

// A reference step of 2 at t = 1 into PID2DOF (P 3, I 0.5, D 0.2, N 50) with y = 0.4.
RunResult OpenLoop(const std::string& weights) {
  return RunYaml(
      "wiresim: 1\nsimulation: {stop_time: 3}\nblocks:\n"
      "  r: {type: Step, time: 1, after: 2}\n  y: {type: Constant, value: 0.4}\n"
      "  pid: {type: PID2DOF, P: 3, I: 0.5, D: 0.2, N: 50, " +
      weights +
      "}\n  scope: {type: Scope, inputs: [u]}\n"
      "connections:\n  - r -> pid.ref\n  - y -> pid.y\n  - pid -> scope.u\n");
}

// u(t) = P (b r - y) + I int (r - y) + D N s/(s+N) (c r - y): the derivative term sees the
// constant -y from t = 0 (so none of it remains) and the step c r at t = 1, whose response is
// D N c r exp(-N (t - 1)).
double Expected(double t, double b, double c) {
  const double P = 3, I = 0.5, D = 0.2, N = 50, y = 0.4;
  const double r = t >= 1 ? 2 : 0;
  const double integral = -y * t + (t >= 1 ? 2 * (t - 1) : 0);
  const double kick = t >= 1 ? D * N * c * 2 * std::exp(-N * (t - 1)) : 0;
  // The filter of -y starts at 0 (Simulink's default), so it decays from D N (-y) at t = 0.
  const double start = D * N * (-y) * std::exp(-N * t);
  return P * (b * r - y) + I * integral + kick + start;
}

TEST(Pid2DofTest, SetpointWeightsFollowTheClosedForm) {
  for (const auto& [b, c] : std::vector<std::pair<double, double>>{{1, 1}, {0.5, 0}, {0, 0.3}}) {
    RunResult r = OpenLoop("b: " + std::to_string(b) + ", c: " + std::to_string(c));
    ASSERT_EQ(r.exit_status, 0) << r.error;
    const ScopeData& s = testing::Scope(r);
    std::vector<double> t = s.Column("time"), u = s.Column("u");
    for (size_t i = 0; i < t.size(); ++i) {
      if (std::abs(t[i] - 1) < 1e-9) continue;  // the step's instant
      // The filter state is integrated: within the tolerances (rel_tol 1e-6 of D N r = 20).
      EXPECT_NEAR(u[i], Expected(t[i], b, c), 1e-4) << "t = " << t[i] << " b " << b << " c " << c;
    }
  }
}

TEST(Pid2DofTest, UnitWeightsAreThePidOnTheError) {
  // The same loop around 1/(s^2 + s + 1), once with PID on ref - y, once with PID2DOF.
  RunResult r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 10}
blocks:
  ref: {type: Step, time: 0.5}
  err: {type: Sum, signs: "+-"}
  pid: {type: PID, P: 2, I: 1, D: 0.3, N: 40, upper: 3, lower: -3}
  plant: {type: TransferFcn, num: [1], den: [1, 1, 1]}
  pid2: {type: PID2DOF, P: 2, I: 1, D: 0.3, N: 40, upper: 3, lower: -3}
  plant2: {type: TransferFcn, num: [1], den: [1, 1, 1]}
  scope: {type: Scope, inputs: [y, y2, u, u2]}
connections:
  - ref -> err.in1, pid2.ref
  - plant -> err.in2, scope.y
  - err -> pid
  - pid -> plant, scope.u
  - plant2 -> pid2.y, scope.y2
  - pid2 -> plant2, scope.u2
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = testing::Scope(r);
  std::vector<double> y = s.Column("y"), y2 = s.Column("y2"), u = s.Column("u"),
                      u2 = s.Column("u2");
  for (size_t i = 0; i < y.size(); ++i) {
    EXPECT_NEAR(y2[i], y[i], 1e-9) << "row " << i;
    EXPECT_NEAR(u2[i], u[i], 1e-9) << "row " << i;
  }
}

}  // namespace
}  // namespace wiresim
