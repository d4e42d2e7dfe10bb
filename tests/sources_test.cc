// Tests of the Sources family (blocks/sources.cc): Constant, Step, Ramp, Sine, Clock and
// UniformNoise, each against its formula in blocks.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::RunResult;
using testing::RunYaml;
using testing::ScopeData;

// A diagram with `blocks` and `connections` (YAML lines, indented by the caller) run for
// `stop_time` seconds on an output grid of `interval`.
std::string Diagram(const std::string& blocks, const std::string& connections, double stop_time = 2,
                    double interval = 0.01, const std::string& extra_settings = "") {
  return "wiresim: 1\n"
         "simulation: {stop_time: " +
         std::to_string(stop_time) + ", output_interval: " + std::to_string(interval) +
         extra_settings +
         "}\n"
         "blocks:\n" +
         blocks + "connections:\n" + connections;
}

using testing::Scope;

TEST(SourcesTest, ConstantScalarAndVector) {
  RunResult r = RunYaml(Diagram(R"(  a: {type: Constant, value: 2.5}
  v: {type: Constant, value: [1, -2, "3 * 4"]}
  scope: {type: Scope, inputs: [a, v]}
)",
                                "  - a -> scope.a\n  - v -> scope.v\n", 1));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  ASSERT_EQ(s.columns, (std::vector<std::string>{"time", "a", "v[1]", "v[2]", "v[3]"}));
  ASSERT_EQ(s.rows.size(), 101u);  // the grid 0, 0.01, ..., 1
  for (const auto& row : s.rows) {
    // Exact: the values are copied, never computed.
    EXPECT_EQ(row[1], 2.5);
    EXPECT_EQ(row[2], 1);
    EXPECT_EQ(row[3], -2);
    EXPECT_EQ(row[4], 12);
  }
}

TEST(SourcesTest, ConstantRejectsMatrix) {
  std::string err = testing::CompileError(Diagram(
      "  a: {type: Constant, value: [[1, 2], [3, 4]]}\n  t: {type: Terminator}\n", "  - a -> t\n"));
  EXPECT_NE(err.find("value"), std::string::npos) << err;
  EXPECT_NE(err.find("matrix"), std::string::npos) << err;
}

TEST(SourcesTest, ConstantRejectsEmptyList) {
  std::string err = testing::CompileError(
      Diagram("  a: {type: Constant, value: []}\n  t: {type: Terminator}\n", "  - a -> t\n"));
  EXPECT_NE(err.find("value"), std::string::npos) << err;
}

TEST(SourcesTest, ConstantValueIsRequired) {
  std::string err = testing::CompileError(
      Diagram("  a: {type: Constant}\n  t: {type: Terminator}\n", "  - a -> t\n"));
  EXPECT_NE(err.find("value"), std::string::npos) << err;
}

TEST(SourcesTest, StepLevelsAndEdge) {
  RunResult r = RunYaml(Diagram(R"(  s: {type: Step, time: 1.234, before: -2, after: 3}
  d: {type: Step}
  scope: {type: Scope, inputs: [s, d]}
)",
                                "  - s -> scope.s\n  - d -> scope.d\n", 3));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  std::vector<double> t = s.Column("time"), y = s.Column("s"), d = s.Column("d");
  ASSERT_EQ(t.size(), 301u);
  for (size_t i = 0; i < t.size(); ++i) {
    // Exact: the output is one of two parameters; grid points are never at the edges here
    // except t = 1 for the default step, which is `after` from t = time on.
    EXPECT_EQ(y[i], t[i] < 1.234 ? -2 : 3) << "t=" << t[i];
    EXPECT_EQ(d[i], t[i] < 1 - 1e-12 ? 0 : 1) << "t=" << t[i];
  }
}

TEST(SourcesTest, StepEdgeIsATimeEventLandedExactly) {
  // A Stop fed by the step ends the run at the first major step where the input is positive:
  // the edge itself, since every solver must land on it. Tolerance: exact.
  for (const char* solver : {"bdf", "adams", "rk4", "euler"}) {
    SCOPED_TRACE(solver);
    RunResult r = RunYaml(Diagram(R"(  s: {type: Step, time: 0.7318, before: -1, after: 1}
  stop: {type: Stop}
)",
                                  "  - s -> stop\n", 5, 0.01,
                                  std::string(", step: 0.01, solver: ") + solver));
    ASSERT_EQ(r.exit_status, 0) << r.error;
    EXPECT_EQ(r.final_time, 0.7318);
  }
}

TEST(SourcesTest, StepAtStartTimeIsAfter) {
  RunResult r = RunYaml(Diagram(R"(  s: {type: Step, time: 0, before: 5, after: 7}
  scope: {type: Scope, inputs: [s]}
)",
                                "  - s -> scope.s\n", 0.1));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  for (double v : Scope(r).Column("s")) EXPECT_EQ(v, 7);
}

TEST(SourcesTest, RampFormula) {
  RunResult r = RunYaml(Diagram(R"(  ramp: {type: Ramp, slope: -1.5, start: 0.5, initial: 2}
  d: {type: Ramp}
  scope: {type: Scope, inputs: [ramp, d]}
)",
                                "  - ramp -> scope.ramp\n  - d -> scope.d\n", 2));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  std::vector<double> t = s.Column("time"), y = s.Column("ramp"), d = s.Column("d");
  ASSERT_EQ(t.size(), 201u);
  for (size_t i = 0; i < t.size(); ++i) {
    // Tolerance 1e-12: the same arithmetic as the block's, at the recorded time.
    double expected = t[i] >= 0.5 ? 2 - 1.5 * (t[i] - 0.5) : 2;
    EXPECT_NEAR(y[i], expected, 1e-12) << "t=" << t[i];
    EXPECT_NEAR(d[i], t[i], 1e-12) << "t=" << t[i];  // defaults: slope 1 from 0
  }
}

TEST(SourcesTest, RampCrossingLocated) {
  // Ramp from 0 at t = 0.3 with slope 1, minus 0.2: positive from t = 0.5, which is no time
  // event, so a Stop locates it as a zero crossing of a function linear in t.
  // Tolerance 1e-9 s (CVODE's root resolution is ~1e-14 s here).
  RunResult r = RunYaml(Diagram(R"(  ramp: {type: Ramp, start: 0.3}
  off: {type: Constant, value: 0.2}
  sum: {type: Sum, signs: "+-"}
  stop: {type: Stop}
)",
                                "  - ramp -> sum.in1\n  - off -> sum.in2\n  - sum -> stop\n", 5));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_NEAR(r.final_time, 0.5, 1e-9);
}

TEST(SourcesTest, SineFormula) {
  RunResult r =
      RunYaml(Diagram(R"(  sine: {type: Sine, amplitude: 2, frequency: 3, phase: 0.5, bias: -1}
  d: {type: Sine}
  scope: {type: Scope, inputs: [sine, d]}
)",
                      "  - sine -> scope.sine\n  - d -> scope.d\n", 4));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  std::vector<double> t = s.Column("time"), y = s.Column("sine"), d = s.Column("d");
  ASSERT_EQ(t.size(), 401u);
  for (size_t i = 0; i < t.size(); ++i) {
    // Tolerance 1e-12: the formula of blocks.md at the recorded time.
    EXPECT_NEAR(y[i], -1 + 2 * std::sin(3 * t[i] + 0.5), 1e-12) << "t=" << t[i];
    EXPECT_NEAR(d[i], std::sin(t[i]), 1e-12) << "t=" << t[i];
  }
}

TEST(SourcesTest, ClockIsTime) {
  RunResult r = RunYaml(Diagram("  c: {type: Clock}\n  scope: {type: Scope, inputs: [c]}\n",
                                "  - c -> scope.c\n", 1.5, 0.05));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  std::vector<double> t = s.Column("time"), c = s.Column("c");
  ASSERT_EQ(t.size(), 31u);
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(c[i], t[i]);  // exact: both are the same double, written round-trip
    EXPECT_NEAR(t[i], 0.05 * static_cast<double>(i), 1e-12);
  }
}

TEST(SourcesTest, SourceParametersMustBeFinite) {
  std::string err = testing::CompileError(
      Diagram("  s: {type: Step, after: .inf}\n  t: {type: Terminator}\n", "  - s -> t\n"));
  EXPECT_NE(err.find("after"), std::string::npos) << err;
}

// ---- UniformNoise ----

// The draw of blocks.md from one 64-bit output.
double Draw(std::uint64_t b, double minimum, double maximum) {
  return minimum + (maximum - minimum) * static_cast<double>(b >> 11) * 0x1p-53;
}

TEST(SourcesTest, Mt19937_64IsTheStandardGenerator) {
  // The C++ standard fixes this value ([rand.predef]): the draws are the same everywhere.
  std::mt19937_64 g;
  g.discard(9999);
  EXPECT_EQ(g(), 9981545732273789042ull);
}

TEST(SourcesTest, UniformNoiseBitExactAndHeld) {
  // Hits every 0.1 s, recorded every 0.01 s: each row holds the draw of the last hit.
  RunResult r = RunYaml(
      Diagram(R"(  n: {type: UniformNoise, minimum: -2, maximum: 5, seed: 42, sample_time: 0.1}
  scope: {type: Scope, inputs: [n]}
)",
              "  - n -> scope.n\n", 3));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  std::vector<double> t = s.Column("time"), y = s.Column("n");
  ASSERT_EQ(t.size(), 301u);
  std::mt19937_64 g(42);
  std::vector<double> draws;
  for (int k = 0; k <= 30; ++k) draws.push_back(Draw(g(), -2, 5));
  for (size_t i = 0; i < t.size(); ++i) {
    size_t k = static_cast<size_t>(std::floor(t[i] / 0.1 + 1e-6));  // the last hit at or before
    EXPECT_EQ(y[i], draws[k]) << "t=" << t[i];                      // bit for bit
    EXPECT_GE(y[i], -2);
    EXPECT_LT(y[i], 5);
  }
}

TEST(SourcesTest, UniformNoiseDefaultsAndWidth) {
  // Defaults: [-1, 1), seed 0, every 0.1 s. Width 3 takes three draws per hit, element 1 first.
  RunResult r = RunYaml(Diagram(R"(  n: {type: UniformNoise, width: 3}
  d: {type: UniformNoise}
  scope: {type: Scope, inputs: [n, d]}
)",
                                "  - n -> scope.n\n  - d -> scope.d\n", 2, 0.1));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  ASSERT_EQ(s.columns, (std::vector<std::string>{"time", "n[1]", "n[2]", "n[3]", "d"}));
  ASSERT_EQ(s.rows.size(), 21u);
  std::mt19937_64 wide(0), narrow(0);
  for (const auto& row : s.rows) {
    for (int e = 0; e < 3; ++e) EXPECT_EQ(row[1 + e], Draw(wide(), -1, 1)) << "t=" << row[0];
    EXPECT_EQ(row[4], Draw(narrow(), -1, 1)) << "t=" << row[0];
  }
}

TEST(SourcesTest, UniformNoiseSameSeedSameSequence) {
  // Two blocks, one seed: each has its own generator, so the sequences are identical.
  RunResult r = RunYaml(Diagram(R"(  a: {type: UniformNoise, seed: 7}
  b: {type: UniformNoise, seed: 7}
  scope: {type: Scope, inputs: [a, b]}
)",
                                "  - a -> scope.a\n  - b -> scope.b\n", 5, 0.1));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  EXPECT_EQ(s.Column("a"), s.Column("b"));
}

TEST(SourcesTest, UniformNoiseMeanAndVariance) {
  // 4 x 5001 draws from [2, 6): mean 4, variance 16/12. The standard error of the mean is
  // sqrt(4/3 / N) = 0.0082 and of the variance sqrt((mu4 - sigma^4)/N) with
  // mu4 = 4^4/80: 0.0095; tolerance 5 standard errors.
  RunResult r = RunYaml(Diagram(
      R"(  n: {type: UniformNoise, minimum: 2, maximum: 6, seed: 12345, sample_time: 0.01, width: 4}
  scope: {type: Scope, inputs: [n]}
)",
      "  - n -> scope.n\n", 50, 0.01));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  ASSERT_EQ(s.rows.size(), 5001u);
  std::vector<double> all;
  for (int e = 1; e <= 4; ++e)
    for (double x : s.Column("n[" + std::to_string(e) + "]")) all.push_back(x);
  double n = static_cast<double>(all.size()), mean = 0, var = 0;
  for (double x : all) {
    EXPECT_GE(x, 2);
    EXPECT_LT(x, 6);
    mean += x / n;
  }
  for (double x : all) var += (x - mean) * (x - mean) / (n - 1);
  EXPECT_NEAR(mean, 4, 5 * std::sqrt(16.0 / 12 / n));
  EXPECT_NEAR(var, 16.0 / 12, 5 * std::sqrt((256.0 / 80 - 256.0 / 144) / n));
}

TEST(SourcesTest, UniformNoiseDifferentSeedsIndependent) {
  // Seeds 1 and 2: 5001 draws each. Uncorrelated: |r| < 5/sqrt(N) = 0.07 (5 standard errors).
  RunResult r = RunYaml(Diagram(R"(  a: {type: UniformNoise, seed: 1, sample_time: 0.01}
  b: {type: UniformNoise, seed: 2, sample_time: 0.01}
  scope: {type: Scope, inputs: [a, b]}
)",
                                "  - a -> scope.a\n  - b -> scope.b\n", 50, 0.01));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  std::vector<double> a = s.Column("a"), b = s.Column("b");
  ASSERT_EQ(a.size(), 5001u);
  ASSERT_EQ(b.size(), a.size());
  double n = static_cast<double>(a.size()), ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ma += a[i] / n;
    mb += b[i] / n;
  }
  double sab = 0, saa = 0, sbb = 0;
  int equal = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
    equal += a[i] == b[i];
  }
  EXPECT_LT(std::abs(sab / std::sqrt(saa * sbb)), 5 / std::sqrt(n));
  EXPECT_EQ(equal, 0);
}

TEST(SourcesTest, UniformNoiseBadParameters) {
  auto error = [](const std::string& params) {
    return testing::CompileError(Diagram(
        "  n: {type: UniformNoise, " + params + "}\n  t: {type: Terminator}\n", "  - n -> t\n"));
  };
  for (const char* bad : {"seed: -1", "seed: 1.5"}) {
    std::string err = error(bad);
    EXPECT_NE(err.find("seed"), std::string::npos) << bad << ": " << err;
    EXPECT_NE(err.find("non-negative whole number"), std::string::npos) << bad << ": " << err;
  }
  EXPECT_NE(error("seed: .inf").find("seed"), std::string::npos);
  for (const char* bad : {"sample_time: 0", "sample_time: -0.1"}) {
    std::string err = error(bad);
    EXPECT_NE(err.find("sample_time"), std::string::npos) << bad << ": " << err;
  }
  for (const char* bad : {"width: 0", "width: 1.5"}) {
    std::string err = error(bad);
    EXPECT_NE(err.find("width"), std::string::npos) << bad << ": " << err;
  }
  std::string err = error("minimum: 2, maximum: 1");
  EXPECT_NE(err.find("maximum"), std::string::npos) << err;
}

TEST(SourcesTest, UniformNoiseLargeSeed) {
  // A seed above 2^32 is used whole (std::mt19937_64 takes 64 bits).
  RunResult r = RunYaml(Diagram(R"(  n: {type: UniformNoise, seed: 123456789012, sample_time: 0.5}
  scope: {type: Scope, inputs: [n]}
)",
                                "  - n -> scope.n\n", 1, 0.5));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  std::mt19937_64 g(123456789012ull);
  for (double v : Scope(r).Column("n")) EXPECT_EQ(v, Draw(g(), -1, 1));
}

}  // namespace
}  // namespace wiresim
