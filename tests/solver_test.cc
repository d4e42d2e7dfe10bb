// The solver loop against closed forms: accuracy of every solver, time events landed on
// exactly, state events located, sample hits, the output grid, failures and the ZC guard.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::RunYaml;

std::string Decay(const std::string& solver, const std::string& extra = "") {
  return R"(wiresim: 1
simulation: {stop_time: 5, output_interval: 0.1, solver: )" +
         solver + R"(, rel_tol: 1e-11, abs_tol: 1e-13)" + extra + R"(}
blocks:
  x: {type: Integrator, initial: 2}
  k: {type: Gain, gain: -0.7}
  scope: {type: Scope, inputs: [x]}
connections:
  - x -> k, scope.x
  - k -> x
)";
}

TEST(SolverAccuracy, ExponentialDecayBdfAndAdamsTo1e7) {
  for (const char* solver : {"bdf", "adams"}) {
    auto r = RunYaml(Decay(solver));
    ASSERT_EQ(r.exit_status, 0) << r.error;
    const auto& s = r.scopes["scope"];
    auto t = s.Column("time"), x = s.Column("x");
    ASSERT_EQ(t.size(), 51u);
    for (size_t i = 0; i < t.size(); ++i)
      EXPECT_NEAR(x[i], 2 * std::exp(-0.7 * t[i]), 1e-7) << solver << " t=" << t[i];
  }
}

TEST(SolverAccuracy, FixedStepRk4AndEulerConverge) {
  // RK4 at h = 1e-3: global error ~ C h^4, far below 1e-9 here. Euler: first order, error
  // about (h/2) * 0.7^2 * t * x ~ 1e-3 at h = 1e-3.
  auto rk4 = RunYaml(Decay("rk4", ", step: 1e-3"));
  ASSERT_EQ(rk4.exit_status, 0) << rk4.error;
  auto euler = RunYaml(Decay("euler", ", step: 1e-3"));
  ASSERT_EQ(euler.exit_status, 0) << euler.error;
  double rk4_err = 0, euler_err = 0;
  auto t = rk4.scopes["scope"].Column("time");
  auto xr = rk4.scopes["scope"].Column("x"), xe = euler.scopes["scope"].Column("x");
  for (size_t i = 0; i < t.size(); ++i) {
    rk4_err = std::max(rk4_err, std::abs(xr[i] - 2 * std::exp(-0.7 * t[i])));
    euler_err = std::max(euler_err, std::abs(xe[i] - 2 * std::exp(-0.7 * t[i])));
  }
  EXPECT_LT(rk4_err, 1e-9);
  EXPECT_LT(euler_err, 2e-3);
  EXPECT_GT(euler_err, 1e-5);  // it is first order: visibly less accurate
}

TEST(SolverAccuracy, HarmonicOscillatorTo1e7) {
  auto r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 20, output_interval: 0.05, rel_tol: 1e-11, abs_tol: 1e-13}
parameters:
  w: 3
blocks:
  x: {type: Integrator, initial: 1}
  v: {type: Integrator, initial: 0}
  k: {type: Gain, gain: -w^2}
  scope: {type: Scope, inputs: [x, v]}
connections:
  - v -> x, scope.v
  - x -> k, scope.x
  - k -> v
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const auto& s = r.scopes["scope"];
  auto t = s.Column("time"), x = s.Column("x"), v = s.Column("v");
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(x[i], std::cos(3 * t[i]), 1e-7) << "t=" << t[i];
    EXPECT_NEAR(v[i], -3 * std::sin(3 * t[i]), 1e-7) << "t=" << t[i];
  }
}

TEST(SolverEvents, StepEdgeIsHitExactly) {
  // x' = step(t - 0.3337): x(t) = max(0, t - 0.3337). Landing on the edge makes the integral
  // exact to rounding; a solver stepping over it would be off by up to a step.
  auto r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 2, output_interval: 0.25}
blocks:
  s: {type: Step, time: 0.3337, before: 0, after: 1}
  x: {type: Integrator}
  scope: {type: Scope, inputs: [x, s]}
connections:
  - s -> x, scope.s
  - x -> scope.x
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  auto t = r.scopes["scope"].Column("time"), x = r.scopes["scope"].Column("x");
  for (size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(x[i], std::max(0.0, t[i] - 0.3337), 1e-12);
}

TEST(SolverEvents, StepAtAGridPointRecordsTheNewValue) {
  auto r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 1, output_interval: 0.1}
blocks:
  s: {type: Step, time: 0.5}
  scope: {type: Scope, inputs: [s]}
connections:
  - s -> scope.s
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_EQ(r.scopes["scope"].At("s", 0.4), 0);
  EXPECT_EQ(r.scopes["scope"].At("s", 0.5), 1);  // "after from t = time"
}

TEST(SolverEvents, ZeroCrossingLocatedTo1e9) {
  // x' = -1 from x = 0.7: the Stop's input x - 0.2... crosses zero at t = 0.5 exactly.
  auto r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 3, output_interval: 0.1}
blocks:
  c: {type: Constant, value: -1}
  x: {type: Integrator, initial: 0.7}
  f: {type: Fcn, expr: "0.2 - u"}
  stop: {type: Stop}
  scope: {type: Scope, inputs: [x]}
connections:
  - c -> x
  - x -> f, scope.x
  - f -> stop
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_NEAR(r.final_time, 0.5, 1e-9);
  auto t = r.scopes["scope"].Column("time");
  EXPECT_NEAR(t.back(), 0.5, 1e-9);  // the stop instant closes the CSV
}

TEST(SolverEvents, SignModeSwitchesAtTheLocatedCrossing) {
  // y = integral of sign(cos t) from 0: sign changes at pi/2, 3pi/2; y(t) is a triangle wave.
  auto r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 6, output_interval: 0.01}
blocks:
  c: {type: Sine, amplitude: 1, frequency: 1, phase: pi/2}
  sg: {type: Sign}
  y: {type: Integrator}
  scope: {type: Scope, inputs: [y]}
connections:
  - c -> sg
  - sg -> y
  - y -> scope.y
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  auto t = r.scopes["scope"].Column("time"), y = r.scopes["scope"].Column("y");
  auto exact = [](double tt) {
    const double h = M_PI / 2;
    if (tt < h) return tt;
    if (tt < 3 * h) return h - (tt - h);
    return -h + (tt - 3 * h);
  };
  // Each crossing located to ~1e-9 s leaves an error of that order in the integral.
  for (size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(y[i], exact(t[i]), 1e-7) << t[i];
}

TEST(SolverEvents, DiscreteSampleHitsAndMultirate) {
  // Clock -> ZOH(0.25) and UnitDelay(0.1): the held value is floor(t/0.25)*0.25, the delayed
  // one the clock at the previous hit of 0.1 s.
  auto r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 1, output_interval: 0.05}
blocks:
  clk: {type: Clock}
  zoh: {type: ZeroOrderHold, sample_time: 0.25}
  z: {type: UnitDelay, sample_time: 0.1}
  scope: {type: Scope, inputs: [held, delayed]}
connections:
  - clk -> zoh, z
  - zoh -> scope.held
  - z -> scope.delayed
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  auto t = r.scopes["scope"].Column("time");
  auto held = r.scopes["scope"].Column("held"), delayed = r.scopes["scope"].Column("delayed");
  ASSERT_EQ(t.size(), 21u);
  for (size_t i = 0; i < t.size(); ++i) {
    double k = std::floor(t[i] / 0.25 + 1e-9);
    EXPECT_NEAR(held[i], k * 0.25, 1e-12) << t[i];
    double hit = std::floor(t[i] / 0.1 + 1e-9);
    EXPECT_NEAR(delayed[i], std::max(0.0, (hit - 1) * 0.1), 1e-12) << t[i];
  }
}

TEST(SolverGrid, OutputTimesAreStartPlusIInterval) {
  auto r = RunYaml(R"(wiresim: 1
simulation: {start_time: 0.3, stop_time: 1000.3, output_interval: 0.1}
blocks:
  clk: {type: Clock}
  scope: {type: Scope, inputs: [t]}
connections:
  - clk -> scope.t
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  auto t = r.scopes["scope"].Column("time"), c = r.scopes["scope"].Column("t");
  ASSERT_EQ(t.size(), 10001u);
  for (size_t i = 0; i < t.size(); ++i) {
    // The grid point in decimal, (3 + i) / 10, rounded once (engine/grid_time.h).
    const double decimal = std::strtod((std::to_string(3 + i) + "e-1").c_str(), nullptr);
    EXPECT_EQ(t[i], std::min(decimal, 1000.3)) << i;
    EXPECT_EQ(c[i], t[i]);  // a diagram without states runs, its outputs exact
  }
}

TEST(SolverGrid, StopTimeOffTheGridClosesIt) {
  auto r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 1.05, output_interval: 0.1}
blocks:
  clk: {type: Clock}
  scope: {type: Scope, inputs: [t]}
connections:
  - clk -> scope.t
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  auto t = r.scopes["scope"].Column("time");
  ASSERT_EQ(t.size(), 12u);
  EXPECT_EQ(t.back(), 1.05);
}

TEST(SolverLoops, LinearAlgebraicLoopIsSolved) {
  // y = 1 - 0.5 y  =>  y = 2/3, and z' = y.
  auto r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 1, output_interval: 0.5}
blocks:
  c: {type: Constant, value: 1}
  sum: {type: Sum, signs: "+-"}
  k: {type: Gain, gain: 0.5}
  z: {type: Integrator}
  scope: {type: Scope, inputs: [y, z]}
connections:
  - c -> sum.in1
  - sum -> k, scope.y, z
  - k -> sum.in2
  - z -> scope.z
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_NEAR(r.scopes["scope"].At("y", 1), 2.0 / 3, 1e-12);
  EXPECT_NEAR(r.scopes["scope"].At("z", 1), 2.0 / 3, 1e-9);
}

TEST(SolverLoops, NonlinearAlgebraicLoopIsSolved) {
  // y = cos(y): the Dottie number 0.7390851332151607.
  auto r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 0.1, output_interval: 0.1}
blocks:
  f: {type: Fcn, expr: cos(u)}
  scope: {type: Scope, inputs: [y]}
connections:
  - f -> f, scope.y
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_NEAR(r.scopes["scope"].At("y", 0), 0.7390851332151607, 1e-12);
}

TEST(SolverFailure, FiniteTimeBlowUpExits1AndKeepsRows) {
  // x' = x^2, x(0) = 1: x = 1/(1 - t) blows up at t = 1.
  auto r = RunYaml(testing::BlowUpDiagram("{stop_time: 2, output_interval: 0.01}"));
  EXPECT_EQ(r.exit_status, 1);
  EXPECT_NE(r.error.find("blow-up"), std::string::npos) << r.error;
  EXPECT_NEAR(r.final_time, 1.0, 1e-2);
  auto t = r.scopes["scope"].Column("time"), x = r.scopes["scope"].Column("x");
  ASSERT_GT(t.size(), 90u);  // the rows up to the blow-up are on disk
  EXPECT_LT(t.back(), 1.0);
  EXPECT_NEAR(x[50], 1 / (1 - t[50]), 1e-4);
}

TEST(SolverFailure, TooMuchWorkBetweenOutputTimesExits1) {
  // x'' = -1e8 x (1.6e3 periods a second) at rel_tol 1e-10 with Adams takes far more than
  // 100000 steps before the only output time after the start: CVODE's CV_TOO_MUCH_WORK.
  auto r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 1, output_interval: 1, solver: adams, rel_tol: 1e-10, abs_tol: 1e-12}
blocks:
  x: {type: Integrator, initial: 1}
  v: {type: Integrator, initial: 0}
  k: {type: Gain, gain: -1e8}
  scope: {type: Scope, inputs: [x]}
connections:
  - v -> x
  - x -> k, scope.x
  - k -> v
)");
  EXPECT_EQ(r.exit_status, 1);
  EXPECT_NE(r.error.find("CV_TOO_MUCH_WORK"), std::string::npos) << r.error;
  EXPECT_GT(r.final_time, 0);
  EXPECT_LT(r.final_time, 1);
  EXPECT_EQ(r.scopes["scope"].rows.size(), 1u);  // the row at t = 0 is kept
}

TEST(SolverFailure, ChatteringHitsTheConsecutiveZeroCrossingGuard) {
  // x' = -sign(x) reaches 0 at t = 0.5 and then chatters: the guard ends the run there.
  auto r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 2, max_consecutive_zero_crossings: 50}
blocks:
  x: {type: Integrator, initial: 0.5}
  sg: {type: Sign}
  k: {type: Gain, gain: -1}
  scope: {type: Scope, inputs: [x]}
connections:
  - x -> sg, scope.x
  - sg -> k
  - k -> x
)");
  EXPECT_EQ(r.exit_status, 1);
  EXPECT_NE(r.error.find("block 'sg'"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("consecutive zero crossings"), std::string::npos) << r.error;
  EXPECT_NEAR(r.final_time, 0.5, 1e-6);
}

TEST(SolverFailure, StopWithFailExits1) {
  auto r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 2}
blocks:
  clk: {type: Clock}
  f: {type: Fcn, expr: u - 1.25}
  stop: {type: Stop, fail: true}
connections:
  - clk -> f
  - f -> stop
)");
  EXPECT_EQ(r.exit_status, 1);
  EXPECT_NEAR(r.final_time, 1.25, 1e-9);
}

}  // namespace
}  // namespace wiresim
