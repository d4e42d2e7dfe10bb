// Tests of the "Sinks and control of the run" family (blocks/sinks.cc): Scope, Terminator, Stop.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::CompileError;
using testing::RunResult;
using testing::RunYaml;
using testing::ScopeData;

constexpr double kPi = 3.14159265358979323846;

std::string Diagram(const std::string& blocks, const std::string& connections,
                    const std::string& settings = "stop_time: 1, output_interval: 0.01") {
  return "wiresim: 1\nsimulation: {" + settings + "}\nblocks:\n" + blocks + "connections:\n" +
         connections;
}

using testing::Contains;

// ---- Scope ----

TEST(SinksTest, ScopeNamedInputsAndWidths) {
  RunResult r = RunYaml(Diagram(R"(  c: {type: Clock}
  v: {type: Constant, value: [4, 5]}
  scope: {type: Scope, inputs: [time_copy, vec]}
)",
                                "  - c -> scope.time_copy\n  - v -> scope.vec\n"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  ASSERT_EQ(r.scopes.count("scope"), 1u);
  const ScopeData& s = r.scopes.at("scope");
  ASSERT_EQ(s.columns, (std::vector<std::string>{"time", "time_copy", "vec[1]", "vec[2]"}));
  ASSERT_EQ(s.rows.size(), 101u);
  for (size_t i = 0; i < s.rows.size(); ++i) {
    EXPECT_NEAR(s.rows[i][0], 0.01 * static_cast<double>(i), 1e-12);  // the output grid
    EXPECT_EQ(s.rows[i][1], s.rows[i][0]);
    EXPECT_EQ(s.rows[i][2], 4);
    EXPECT_EQ(s.rows[i][3], 5);
  }
}

TEST(SinksTest, ScopeCountMeansIn1ToInN) {
  RunResult r = RunYaml(Diagram(R"(  a: {type: Constant, value: 1}
  b: {type: Constant, value: 2}
  scope: {type: Scope, inputs: 2}
  one: {type: Scope}
)",
                                "  - a -> scope.in1, one\n  - b -> scope.in2\n"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  ASSERT_EQ(r.scopes.count("scope"), 1u);
  EXPECT_EQ(r.scopes.at("scope").columns, (std::vector<std::string>{"time", "in1", "in2"}));
  ASSERT_EQ(r.scopes.count("one"), 1u);  // the default: one input, in1
  EXPECT_EQ(r.scopes.at("one").columns, (std::vector<std::string>{"time", "in1"}));
  for (const auto& row : r.scopes.at("scope").rows) {
    EXPECT_EQ(row[1], 1);
    EXPECT_EQ(row[2], 2);
  }
}

TEST(SinksTest, ScopeDecimation) {
  // Every 3rd point of the grid 0, 0.01, ..., 1 (101 points): indices 0, 3, ..., 99.
  RunResult r = RunYaml(Diagram(R"(  c: {type: Clock}
  scope: {type: Scope, inputs: [c], decimation: 3}
)",
                                "  - c -> scope.c\n"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  ASSERT_EQ(r.scopes.count("scope"), 1u);
  const ScopeData& s = r.scopes.at("scope");
  ASSERT_EQ(s.rows.size(), 34u);
  for (size_t i = 0; i < s.rows.size(); ++i) {
    EXPECT_NEAR(s.rows[i][0], 0.03 * static_cast<double>(i), 1e-12);
    EXPECT_EQ(s.rows[i][1], s.rows[i][0]);
  }
}

TEST(SinksTest, ScopeBadParameters) {
  auto error = [](const std::string& params) {
    return CompileError(Diagram("  c: {type: Clock}\n  scope: {type: Scope, " + params + "}\n",
                                "  - c -> scope.in1\n"));
  };
  for (const char* bad : {"decimation: 0", "decimation: -2", "decimation: 1.5"}) {
    std::string err = error(bad);
    EXPECT_TRUE(Contains(err, "decimation")) << bad << ": " << err;
  }
  for (const char* bad : {"inputs: []", "inputs: 0", "inputs: [a, a]", "inputs: [\"1x\"]"}) {
    std::string err = error(bad);
    EXPECT_TRUE(Contains(err, "inputs")) << bad << ": " << err;
  }
}

// ---- Terminator ----

TEST(SinksTest, TerminatorSwallowsAnyWidth) {
  RunResult r = RunYaml(Diagram(R"(  v: {type: Constant, value: [1, 2, 3]}
  s: {type: Sine}
  t1: {type: Terminator}
  t2: {type: Terminator}
  scope: {type: Scope, inputs: [s]}
)",
                                "  - v -> t1\n  - s -> t2, scope.s\n"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_EQ(r.scopes.size(), 1u);  // a Terminator writes nothing
  EXPECT_DOUBLE_EQ(r.final_time, 1);
  for (const auto& row : r.scopes.at("scope").rows) EXPECT_NEAR(row[1], std::sin(row[0]), 1e-12);
}

// ---- Stop ----

// sin t - 0.5 becomes positive at t = pi/6.
std::string StopDiagram(const std::string& stop_params, const std::string& settings) {
  return Diagram(R"(  s: {type: Sine}
  half: {type: Constant, value: 0.5}
  sum: {type: Sum, signs: "+-"}
  stop: {type: Stop)" +
                     stop_params +
                     R"(}
  scope: {type: Scope, inputs: [u]}
)",
                 "  - s -> sum.in1\n  - half -> sum.in2\n  - sum -> stop, scope.u\n", settings);
}

// Without continuous states the solver's steps are limited only by max_step (the error of the
// engine's dummy state is zero), and a step longer than the input's period can step over its
// crossings: these tests bound the step. See StopOnSineWithDefaultSettings for the default.
const char kStopSettings[] = "stop_time: 10, output_interval: 0.01, max_step: 0.1";

TEST(SinksTest, StopAtLocatedCrossing) {
  // Tolerance 1e-9 s: the root finder's resolution, far below the solver's tolerances.
  RunResult r = RunYaml(StopDiagram("", kStopSettings));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_NEAR(r.final_time, kPi / 6, 1e-9);
  // The run ended there: no row after it (the last row may be the stop instant itself).
  ASSERT_EQ(r.scopes.count("scope"), 1u);
  std::vector<double> t = r.scopes.at("scope").Column("time");
  ASSERT_FALSE(t.empty());
  EXPECT_LE(t.back(), kPi / 6 + 1e-9);
  EXPECT_GE(t.back(), 0.52);  // the grid point 0.52 < pi/6 = 0.5236 was reached
}

TEST(SinksTest, StopWithoutZeroCrossingStopsAtTheNextMajorStep) {
  // zero_crossing: false: no root, the first major step with a positive input ends the run,
  // somewhat after pi/6 but within one step (max_step 0.05).
  RunResult r = RunYaml(StopDiagram(", zero_crossing: false",
                                    "stop_time: 10, output_interval: 0.01, max_step: 0.05"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_GT(r.final_time, kPi / 6);
  EXPECT_LE(r.final_time, kPi / 6 + 0.05 + 1e-12);
  EXPECT_GT(std::sin(r.final_time) - 0.5, 0);  // the input was positive when it stopped
}

TEST(SinksTest, StopFailGivesExitStatus1) {
  RunResult r = RunYaml(StopDiagram(", fail: true", kStopSettings));
  EXPECT_EQ(r.exit_status, 1);
  EXPECT_TRUE(Contains(r.error, "stop")) << r.error;  // names the block
  EXPECT_NEAR(r.final_time, kPi / 6, 1e-9);
  RunResult ok = RunYaml(StopDiagram(", fail: false", kStopSettings));
  EXPECT_EQ(ok.exit_status, 0) << ok.error;
}

// ENGINE ISSUE (reported, not a block bug): with default settings (max_step unbounded) and no
// continuous state, the engine's dummy state x' = 0 has zero local error, so CVODE's steps
// grow until one spans sin t - 0.5 going up and down again between two root checks: the
// crossing at pi/6 is never seen and the run ends at t = 10. A Simulink user expects the stop
// at pi/6 (Simulink bounds the step by (stop - start)/50 by default). Kept failing on purpose.
TEST(SinksTest, StopOnSineWithDefaultSettings) {
  RunResult r = RunYaml(StopDiagram("", "stop_time: 10"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_NEAR(r.final_time, kPi / 6, 1e-9);
}

TEST(SinksTest, StopPositiveAtStart) {
  RunResult r = RunYaml(Diagram(R"(  one: {type: Constant, value: 1}
  stop: {type: Stop, fail: true}
)",
                                "  - one -> stop\n", "start_time: 0.25, stop_time: 1"));
  EXPECT_EQ(r.exit_status, 1);
  EXPECT_EQ(r.final_time, 0.25);
}

// blocks.md's start rule: an input exactly on the threshold (0) at the start counts as
// crossing it in the direction it leaves. sin t starts at 0 and rises, so it "first becomes
// positive" at the start itself, and the run ends there (documented in the block's
// description). Without zero crossings there is no start rule: the first major step with a
// positive input ends it. Starting just below the threshold, the run goes on to the crossing.
TEST(SinksTest, StopInputStartingOnZeroAndRisingEndsTheRunAtTheStart) {
  const std::string blocks = "  s: {type: Sine}\n  stop: {type: Stop";
  const std::string wires = "  - s -> stop\n";
  RunResult r = RunYaml(Diagram(blocks + "}\n", wires, "stop_time: 10"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_EQ(r.final_time, 0);
  RunResult fail = RunYaml(Diagram(blocks + ", fail: true}\n", wires, "stop_time: 10"));
  EXPECT_EQ(fail.exit_status, 1);
  EXPECT_EQ(fail.final_time, 0);
  RunResult direct = RunYaml(Diagram(blocks + ", zero_crossing: false}\n", wires, "stop_time: 10"));
  ASSERT_EQ(direct.exit_status, 0) << direct.error;
  EXPECT_GT(direct.final_time, 0);
  EXPECT_LE(direct.final_time, 10.0 / 50 + 1e-12);  // within the first step (max_step: auto)
  // sin(t - 1e-3) starts below 0: it first becomes positive at t = 1e-3.
  RunResult late = RunYaml(
      Diagram("  s: {type: Sine, phase: -1e-3}\n  stop: {type: Stop}\n", wires, "stop_time: 10"));
  ASSERT_EQ(late.exit_status, 0) << late.error;
  EXPECT_NEAR(late.final_time, 1e-3, 1e-9);
}

TEST(SinksTest, StopNeverPositiveRunsToTheEnd) {
  // sin t - 1.5 < 0 always; a zero input (the Constant 0) is not positive either.
  RunResult r =
      RunYaml(Diagram(R"(  s: {type: Sine, bias: -1.5}
  zero: {type: Constant, value: 0}
  mux: {type: Mux}
  stop: {type: Stop, fail: true}
)",
                      "  - s -> mux.in1\n  - zero -> mux.in2\n  - mux -> stop\n", "stop_time: 3"));
  EXPECT_EQ(r.exit_status, 0) << r.error;
  EXPECT_DOUBLE_EQ(r.final_time, 3);
}

TEST(SinksTest, StopVectorInputAnyElement) {
  // Two elements: sin(t) - 0.5 (positive from pi/6) and t - 0.3 (positive from 0.3).
  RunResult r = RunYaml(Diagram(R"(  s: {type: Sine}
  c: {type: Clock}
  f1: {type: Fcn, expr: "u - 0.5"}
  f2: {type: Fcn, expr: "u - 0.3"}
  mux: {type: Mux}
  stop: {type: Stop}
)",
                                R"(  - s -> f1
  - c -> f2
  - f1 -> mux.in1
  - f2 -> mux.in2
  - mux -> stop
)",
                                "stop_time: 3"));
  EXPECT_EQ(r.exit_status, 0) << r.error;
  EXPECT_NEAR(r.final_time, 0.3, 1e-9);  // the root resolution, as above
}

TEST(SinksTest, StopBadFail) {
  std::string err = CompileError(
      Diagram("  c: {type: Clock}\n  stop: {type: Stop, fail: 1}\n", "  - c -> stop\n"));
  EXPECT_TRUE(Contains(err, "fail")) << err;
}

}  // namespace
}  // namespace wiresim
