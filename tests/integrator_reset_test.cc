// Tests of the Integrator's reset, x0 and state ports (blocks.md version 2), against closed
// forms: Simulink's bouncing ball (diagrams/examples/bouncing_ball.yaml, run from the command
// line), resets by time events, by located crossings, by level, and at major steps.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::RunResult;
using testing::RunYaml;
using testing::ScopeData;

TEST(IntegratorResetTest, BouncingBallImpactsAreTheClosedForm) {
  const std::string dir = testing::TempDir();
  testing::CliResult cli = testing::RunCli("run " + testing::SourceDir() +
                                           "/diagrams/examples/bouncing_ball.yaml -q -o " + dir);
  ASSERT_EQ(cli.exit_status, 0) << cli.err;
  const ScopeData s = testing::ReadCsv(dir + "/scope.csv");
  const double g = 9.81, e = 0.8, h0 = 10;
  const double t1 = std::sqrt(2 * h0 / g), v1 = g * t1;
  std::vector<double> t = s.Column("time"), x = s.Column("height"), v = s.Column("velocity");
  // Flight k (k = 0 the drop) starts at impact time T(k) with speed e^k v1 (0 for the drop).
  auto impact = [&](int k) {
    return k == 0 ? 0 : t1 * (1 + 2 * e * (1 - std::pow(e, k - 1)) / (1 - e));
  };
  auto speed = [&](int k) { return k == 0 ? 0 : std::pow(e, k) * v1; };
  int k = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    if (i > 0 && v[i] > v[i - 1] + 1) ++k;  // the velocity jumped up: an impact
    // The velocity is exact between impacts (a constant derivative), so it dates the impact:
    // v = e^k v1 - g (t - T(k)).
    const double t_impact = k == 0 ? 0 : t[i] - (speed(k) - v[i]) / g;
    if (k > 0) {
      EXPECT_NEAR(t_impact, impact(k), 1e-8) << "impact " << k << " from row " << i;
    }
    const double tau = t[i] - impact(k);
    const double height = k == 0 ? h0 - g * tau * tau / 2 : speed(k) * tau - g * tau * tau / 2;
    // The height is the solver's integral of v: within its tolerances (rel_tol 1e-10).
    EXPECT_NEAR(x[i], height, 1e-8) << "t = " << t[i];
  }
  EXPECT_EQ(k, 10);
}

// `reset_block` feeds the reset input of `x: Integrator` (of a constant 1) with `options`.
RunResult RunReset(const std::string& reset_block, const std::string& options,
                   double stop_time = 6) {
  return RunYaml("wiresim: 1\nsimulation: {stop_time: " + std::to_string(stop_time) +
                 "}\nblocks:\n  one: {type: Constant, value: 1}\n  r: " + reset_block +
                 "\n  x: {type: Integrator, initial: 0.5, " + options +
                 "}\n  scope: {type: Scope, inputs: [x]}\n"
                 "connections:\n  - one -> x.in\n  - r -> x.reset\n  - x -> scope.x\n");
}

TEST(IntegratorResetTest, RisingResetAtATimeEvent) {
  RunResult r = RunReset("{type: Step, time: 2, before: -1, after: 1}", "reset: rising");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = testing::Scope(r);
  std::vector<double> t = s.Column("time"), x = s.Column("x");
  for (size_t i = 0; i < t.size(); ++i)
    EXPECT_NEAR(x[i], t[i] < 2 ? 0.5 + t[i] : 0.5 + (t[i] - 2), 1e-9) << "t = " << t[i];
}

TEST(IntegratorResetTest, EitherResetAtEveryLocatedZeroOfASine) {
  // Reset at every zero of sin(t): x = 0.5 + t - (the last multiple of pi).
  for (const char* zc : {"true", "false"}) {
    RunResult r = RunReset("{type: Sine}", std::string("reset: either, zero_crossing: ") + zc, 10);
    ASSERT_EQ(r.exit_status, 0) << r.error;
    const ScopeData& s = testing::Scope(r);
    std::vector<double> t = s.Column("time"), x = s.Column("x");
    // Located: at the zero, to the solver's tolerance. At major steps (zero_crossing: false):
    // at the first major step after the zero, so late by less than one step (a step being at
    // most a quarter period of the sine): x is below the located value by that lateness.
    const bool located = std::string(zc) == "true";
    for (size_t i = 0; i < t.size(); ++i) {
      const double last_zero = std::floor(t[i] / std::numbers::pi) * std::numbers::pi;
      const double expected = 0.5 + t[i] - last_zero;
      if (t[i] - last_zero < 1e-6) continue;  // on a zero
      if (located) {
        EXPECT_NEAR(x[i], expected, 1e-7) << "t = " << t[i];
      } else if (t[i] > std::numbers::pi && t[i] - last_zero > std::numbers::pi / 2) {
        EXPECT_LE(x[i], expected + 1e-9) << "t = " << t[i];
        EXPECT_GE(x[i], expected - std::numbers::pi / 2) << "t = " << t[i];
      }
    }
  }
}

TEST(IntegratorResetTest, LevelResetHoldsWhileNonzero) {
  // Held at 0.5 during the pulses [1, 1.5), [3, 3.5), [5, 5.5); integrating 1 in between.
  RunResult r = RunReset("{type: PulseGenerator, period: 2, duty: 0.25, delay: 1}", "reset: level");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = testing::Scope(r);
  std::vector<double> t = s.Column("time"), x = s.Column("x");
  for (size_t i = 0; i < t.size(); ++i) {
    const double phase = t[i] < 1 ? -1 : std::fmod(t[i] - 1, 2);
    const double expected = t[i] < 1 ? 0.5 + t[i] : (phase < 0.5 ? 0.5 : 0.5 + phase - 0.5);
    if (std::abs(phase - 0.5) < 1e-9 || std::abs(phase) < 1e-9) continue;  // on an edge
    EXPECT_NEAR(x[i], expected, 1e-9) << "t = " << t[i];
  }
}

TEST(IntegratorResetTest, PortsAndBadOptions) {
  EXPECT_NE(testing::CompileError("wiresim: 1\nblocks:\n  c: {type: Constant, value: 1}\n"
                                  "  x: {type: Integrator, reset: sometimes}\n"
                                  "  t: {type: Terminator}\nconnections:\n  - c -> x\n  - x -> t\n")
                .find("'sometimes' is not one of 'none', 'rising', 'falling', 'either', 'level'"),
            std::string::npos);
  // Without a connection to `reset`, a resettable integrator does not compile: its input is
  // named in the message.
  EXPECT_NE(testing::CompileError("wiresim: 1\nblocks:\n  c: {type: Constant, value: 1}\n"
                                  "  x: {type: Integrator, reset: rising}\n"
                                  "  t: {type: Terminator}\nconnections:\n  - c -> x.in\n"
                                  "  - x -> t\n")
                .find("reset"),
            std::string::npos);
}

}  // namespace
}  // namespace wiresim
