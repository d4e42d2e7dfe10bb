// Tests of the "Math and routing" family (blocks/math.cc): Gain, Sum, Product, Fcn, Abs, Sign,
// Saturation, Mux and Demux, each against an analytic result.
#include <gtest/gtest.h>

#include <algorithm>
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

// A diagram from its block and connection lines, with `settings` inside `simulation:`.
std::string Diagram(const std::string& blocks, const std::string& connections,
                    const std::string& settings = "stop_time: 2, output_interval: 0.01",
                    const std::string& parameters = "") {
  return "wiresim: 1\n" + (parameters.empty() ? "" : "parameters: {" + parameters + "}\n") +
         "simulation: {" + settings + "}\nblocks:\n" + blocks + "connections:\n" + connections;
}

using testing::Scope;

using testing::Contains;

// ---- Gain ----

TEST(MathTest, GainScalarVectorAndMatrix) {
  RunResult r = RunYaml(Diagram(R"(  sine: {type: Sine}
  v: {type: Constant, value: [1, -1, 2]}
  k: {type: Gain, gain: -2.5}
  kv: {type: Gain, gain: [1, 2, 3]}
  kb: {type: Gain, gain: [2, 4]}
  km: {type: Gain, gain: [[1, 2, 3], [4, 5, 6]]}
  scope: {type: Scope, inputs: [k, kv, kb, km]}
)",
                                R"(  - sine -> k, kb
  - v -> kv, km
  - k -> scope.k
  - kv -> scope.kv
  - kb -> scope.kb
  - km -> scope.km
)"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  ASSERT_EQ(s.columns, (std::vector<std::string>{"time", "k", "kv[1]", "kv[2]", "kv[3]", "kb[1]",
                                                 "kb[2]", "km[1]", "km[2]"}));
  for (const auto& row : s.rows) {
    double t = row[0];
    // Tolerance 1e-12 for the sine; products of small integers are exact.
    EXPECT_NEAR(row[1], -2.5 * std::sin(t), 1e-12);
    EXPECT_EQ(row[2], 1);
    EXPECT_EQ(row[3], -2);
    EXPECT_EQ(row[4], 6);
    EXPECT_NEAR(row[5], 2 * std::sin(t), 1e-12);  // a scalar input broadcast to the gain's width
    EXPECT_NEAR(row[6], 4 * std::sin(t), 1e-12);
    EXPECT_EQ(row[7], 1 * 1 + 2 * -1 + 3 * 2);  // K*u
    EXPECT_EQ(row[8], 4 * 1 + 5 * -1 + 6 * 2);
  }
}

TEST(MathTest, GainMatrixFromWorkspace) {
  RunResult r =
      RunYaml(Diagram(R"(  v: {type: Constant, value: [3, 4]}
  km: {type: Gain, gain: K}
  scope: {type: Scope, inputs: [y]}
)",
                      "  - v -> km\n  - km -> scope.y\n", "stop_time: 0.1, output_interval: 0.1",
                      "K: [[0, 1], [-1, 0], [2, 2]]"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  for (const auto& row : Scope(r).rows) {
    EXPECT_EQ(row[1], 4);
    EXPECT_EQ(row[2], -3);
    EXPECT_EQ(row[3], 14);
  }
}

TEST(MathTest, GainWidthMismatch) {
  std::string err = CompileError(Diagram(R"(  v: {type: Constant, value: [1, 2]}
  km: {type: Gain, gain: [[1, 2, 3], [4, 5, 6]]}
  t: {type: Terminator}
)",
                                         "  - v -> km\n  - km -> t\n"));
  EXPECT_TRUE(Contains(err, "km")) << err;
  EXPECT_TRUE(Contains(err, "width")) << err;
  err = CompileError(Diagram(R"(  v: {type: Constant, value: [1, 2]}
  kv: {type: Gain, gain: [1, 2, 3]}
  t: {type: Terminator}
)",
                             "  - v -> kv\n  - kv -> t\n"));
  EXPECT_TRUE(Contains(err, "kv")) << err;
  EXPECT_TRUE(Contains(err, "width")) << err;
}

TEST(MathTest, GainIsRequired) {
  std::string err = CompileError(Diagram(R"(  c: {type: Clock}
  k: {type: Gain}
  t: {type: Terminator}
)",
                                         "  - c -> k\n  - k -> t\n"));
  EXPECT_TRUE(Contains(err, "gain")) << err;
}

// ---- Sum and Product ----

TEST(MathTest, SumSignsAndBroadcast) {
  RunResult r = RunYaml(Diagram(R"(  v: {type: Constant, value: [1, 2]}
  c: {type: Constant, value: 10}
  sine: {type: Sine}
  sum: {type: Sum, signs: "+-+"}
  d: {type: Sum}
  scope: {type: Scope, inputs: [sum, d]}
)",
                                R"(  - v -> sum.in1
  - c -> sum.in2, d.in2
  - sine -> sum.in3, d.in1
  - sum -> scope.sum
  - d -> scope.d
)"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  for (const auto& row : Scope(r).rows) {
    double s = std::sin(row[0]);
    // Tolerance 1e-12: a few roundings of numbers below 12.
    EXPECT_NEAR(row[1], 1 - 10 + s, 1e-12);
    EXPECT_NEAR(row[2], 2 - 10 + s, 1e-12);
    EXPECT_NEAR(row[3], s + 10, 1e-12);  // default "++"
  }
}

TEST(MathTest, SumBadSigns) {
  for (const char* signs : {"\"+*\"", "\"\"", "\"+ -\""}) {
    std::string err = CompileError(Diagram(std::string("  c: {type: Clock}\n  s: {type: Sum, "
                                                       "signs: ") +
                                               signs + "}\n  t: {type: Terminator}\n",
                                           "  - c -> s.in1\n  - s -> t\n"));
    EXPECT_TRUE(Contains(err, "signs")) << signs << ": " << err;
    EXPECT_TRUE(Contains(err, "'+' or '-'")) << signs << ": " << err;
  }
}

TEST(MathTest, ProductWithDivision) {
  RunResult r = RunYaml(Diagram(R"(  v: {type: Constant, value: [6, -8]}
  two: {type: Constant, value: 2}
  clock: {type: Clock}
  p: {type: Product, ops: "*/*"}
  inv: {type: Product, ops: "/"}
  sq: {type: Product}
  scope: {type: Scope, inputs: [p, inv, sq]}
)",
                                R"(  - v -> p.in1
  - two -> p.in2, inv
  - clock -> p.in3, sq.in1, sq.in2
  - p -> scope.p
  - inv -> scope.inv
  - sq -> scope.sq
)"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  for (const auto& row : Scope(r).rows) {
    double t = row[0];
    // Tolerance 1e-12: one or two roundings.
    EXPECT_NEAR(row[1], 3 * t, 1e-12);
    EXPECT_NEAR(row[2], -4 * t, 1e-12);
    EXPECT_EQ(row[3], 0.5);
    EXPECT_NEAR(row[4], t * t, 1e-12);
  }
}

TEST(MathTest, ProductBadOps) {
  std::string err = CompileError(Diagram(R"(  c: {type: Clock}
  p: {type: Product, ops: "*x"}
  t: {type: Terminator}
)",
                                         "  - c -> p.in1\n  - c -> p.in2\n  - p -> t\n"));
  EXPECT_TRUE(Contains(err, "ops")) << err;
  EXPECT_TRUE(Contains(err, "'*' or '/'")) << err;
}

// ---- Fcn ----

TEST(MathTest, FcnSeveralInputsTimeAndWorkspace) {
  RunResult r = RunYaml(Diagram(R"(  sine: {type: Sine}
  clock: {type: Clock}
  seven: {type: Constant, value: 7}
  f: {type: Fcn, expr: "atan2(u1, 2) + u1*u2 - u3 + k*t", inputs: 3}
  g: {type: Fcn, expr: "u^2 + u1 + half"}
  scope: {type: Scope, inputs: [f, g]}
)",
                                R"(  - sine -> f.in1
  - clock -> f.in2, g
  - seven -> f.in3
  - f -> scope.f
  - g -> scope.g
)",
                                "stop_time: 3, output_interval: 0.01", "k: 2.5, half: 1 / 2"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  for (const auto& row : Scope(r).rows) {
    double t = row[0], s = std::sin(t);
    // Tolerance 1e-12: muparser evaluates the same double arithmetic.
    EXPECT_NEAR(row[1], s * t - 7 + 2.5 * t + std::atan2(s, 2), 1e-12) << "t=" << t;
    EXPECT_NEAR(row[2], t * t + t + 0.5, 1e-12) << "t=" << t;
  }
}

TEST(MathTest, FcnUsingTimeIsContinuousEvenOnAConstantInput) {
  // Fed only by a Constant, an Fcn that uses t must still be evaluated at every instant (its
  // sample time is continuous), while one that does not is constant. Tolerance 1e-12.
  RunResult r = RunYaml(Diagram(R"(  c: {type: Constant, value: 2}
  f: {type: Fcn, expr: "u*t + 1"}
  g: {type: Fcn, expr: "u*3"}
  scope: {type: Scope, inputs: [f, g]}
)",
                                "  - c -> f, g\n  - f -> scope.f\n  - g -> scope.g\n"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  for (const auto& row : Scope(r).rows) {
    EXPECT_NEAR(row[1], 2 * row[0] + 1, 1e-12) << "t=" << row[0];
    EXPECT_EQ(row[2], 6);
  }
}

TEST(MathTest, FcnBadExpressions) {
  auto error = [](const std::string& fcn) {
    return CompileError(
        Diagram("  c: {type: Clock}\n  f: {type: Fcn, " + fcn + "}\n  t: {type: Terminator}\n",
                "  - c -> f.in1\n  - f -> t\n"));
  };
  std::string err = error("expr: \"u + nosuch\"");
  EXPECT_TRUE(Contains(err, "expr")) << err;
  EXPECT_TRUE(Contains(err, "nosuch")) << err;
  err = error("expr: \"u +* 2\"");
  EXPECT_TRUE(Contains(err, "expr")) << err;
  err = error("expr: \"u2\"");  // one input: only u and u1
  EXPECT_TRUE(Contains(err, "u2")) << err;
  err = error("expr: \"u\", inputs: 0");
  EXPECT_TRUE(Contains(err, "inputs")) << err;
  err = error("inputs: 1");
  EXPECT_TRUE(Contains(err, "expr")) << err;
}

// ---- Mux and Demux ----

TEST(MathTest, MuxAndDemuxWidths) {
  RunResult r = RunYaml(Diagram(R"(  v: {type: Constant, value: [1, 2]}
  c: {type: Constant, value: 3}
  sine: {type: Sine}
  mux: {type: Mux, inputs: 3}
  demux: {type: Demux}
  scope: {type: Scope, inputs: [m, a, b]}
)",
                                R"(  - v -> mux.in1
  - c -> mux.in2
  - sine -> mux.in3
  - mux -> demux, scope.m
  - demux.out1 -> scope.a
  - demux.out2 -> scope.b
)"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  ASSERT_EQ(s.columns, (std::vector<std::string>{"time", "m[1]", "m[2]", "m[3]", "m[4]", "a[1]",
                                                 "a[2]", "b[1]", "b[2]"}));
  for (const auto& row : s.rows) {
    double sine = std::sin(row[0]);
    // Exact copies, and the sine to 1e-12.
    EXPECT_EQ(row[1], 1);
    EXPECT_EQ(row[2], 2);
    EXPECT_EQ(row[3], 3);
    EXPECT_NEAR(row[4], sine, 1e-12);
    EXPECT_EQ(row[5], 1);
    EXPECT_EQ(row[6], 2);
    EXPECT_EQ(row[7], 3);
    EXPECT_EQ(row[8], row[4]);
  }
}

TEST(MathTest, DemuxIndivisibleWidth) {
  std::string err = CompileError(Diagram(R"(  v: {type: Constant, value: [1, 2, 3]}
  demux: {type: Demux}
  t1: {type: Terminator}
  t2: {type: Terminator}
)",
                                         "  - v -> demux\n  - demux.out1 -> t1\n"
                                         "  - demux.out2 -> t2\n"));
  EXPECT_TRUE(Contains(err, "demux")) << err;
  EXPECT_TRUE(Contains(err, "width 3")) << err;
  EXPECT_TRUE(Contains(err, "2 equal parts")) << err;
}

TEST(MathTest, MuxDemuxBadCounts) {
  std::string err = CompileError(
      Diagram("  c: {type: Clock}\n  m: {type: Mux, inputs: 0}\n  t: {type: Terminator}\n",
              "  - c -> t\n"));
  EXPECT_TRUE(Contains(err, "inputs")) << err;
  err = CompileError(
      Diagram("  c: {type: Clock}\n  d: {type: Demux, outputs: -1}\n", "  - c -> d\n"));
  EXPECT_TRUE(Contains(err, "outputs")) << err;
}

// ---- Sign, Abs, Saturation: the zero crossings ----

// Integral of sgn(sin(s)) over [0, x], x >= 0: a triangle wave.
double IntegralSignSin(double x) {
  double m = std::fmod(x, 2 * kPi);
  return m <= kPi ? m : 2 * kPi - m;
}

// sin(t + 0.5) crosses zero at t = k*pi - 0.5: three times in [0, 10].
std::string SignDiagram(bool zero_crossing, const std::string& settings) {
  return Diagram(std::string(R"(  sine: {type: Sine, phase: 0.5}
  sgn: {type: Sign, zero_crossing: )") +
                     (zero_crossing ? "true" : "false") + R"(}
  integ: {type: Integrator}
  scope: {type: Scope, inputs: [s, F]}
)",
                 R"(  - sine -> sgn
  - sgn -> integ, scope.s
  - integ -> scope.F
)",
                 settings);
}

// Largest error of the recorded integral of sgn(sin(t + 0.5)), per crossing passed.
struct SignErrors {
  double per_crossing = 0;  // max |F - exact| / (crossings so far), after the first crossing
  double before_first = 0;  // max |F - exact| before it
  double max = 0;
};

SignErrors CheckSign(const ScopeData& s) {
  SignErrors e;
  std::vector<double> t = s.Column("time"), sgn = s.Column("s"), F = s.Column("F");
  EXPECT_EQ(t.size(), 1001u);
  for (size_t i = 0; i < t.size() && i < F.size(); ++i) {
    double exact = IntegralSignSin(t[i] + 0.5) - IntegralSignSin(0.5);
    double err = std::abs(F[i] - exact);
    int crossings = static_cast<int>(std::floor((t[i] + 0.5) / kPi));
    if (crossings == 0) {
      e.before_first = std::max(e.before_first, err);
    } else {
      e.per_crossing = std::max(e.per_crossing, err / crossings);
    }
    e.max = std::max(e.max, err);
    // The recorded sign itself is exact (no grid point lies within 1e-3 of a crossing).
    EXPECT_EQ(sgn[i], std::sin(t[i] + 0.5) > 0 ? 1 : -1) << "t=" << t[i];
  }
  return e;
}

TEST(MathTest, SignCrossingsLocated) {
  // With the mode frozen between crossings, the integrator integrates a constant, which every
  // solver does exactly: all the error is where the crossings were located. Each misplaced
  // crossing by d seconds moves F by 2d, so |F - exact| <= 2e-9 per crossing passed means each
  // crossing located to within 1e-9 s. Loose tolerances on purpose: they do not matter here.
  // The fixed-step solvers locate crossings by bisection, the variable-step ones by CVODE.
  for (const char* solver : {"bdf", "adams", "rk4", "euler"}) {
    SCOPED_TRACE(solver);
    RunResult r = RunYaml(SignDiagram(true, std::string("solver: ") + solver +
                                                ", stop_time: 10, output_interval: 0.01, "
                                                "rel_tol: 1e-3, abs_tol: 1e-3, max_step: 0.1, "
                                                "step: 0.01"));
    ASSERT_EQ(r.exit_status, 0) << r.error;
    SignErrors e = CheckSign(Scope(r));
    EXPECT_LT(e.before_first, 1e-12);
    EXPECT_LT(e.per_crossing, 2e-9);
    EXPECT_GE(r.events, 3);  // the three crossings, each an event
  }
}

TEST(MathTest, SignWithoutZeroCrossingsStepsOverThem) {
  // The same diagram, zero_crossing: false: no events, and the solver integrates across a
  // discontinuous right-hand side, so F is only as good as the tolerances (1e-3): worse than
  // the 1e-9 of located crossings, but still close (below 0.05).
  std::string settings =
      "stop_time: 10, output_interval: 0.01, rel_tol: 1e-3, abs_tol: 1e-3, max_step: 0.1";
  RunResult with = RunYaml(SignDiagram(true, settings));
  RunResult without = RunYaml(SignDiagram(false, settings));
  ASSERT_EQ(with.exit_status, 0) << with.error;
  ASSERT_EQ(without.exit_status, 0) << without.error;
  SignErrors e = CheckSign(Scope(without));
  // The engine also counts the landing on the stop time as an event: compare the two runs.
  EXPECT_GE(with.events - without.events, 3);
  EXPECT_GT(e.max, 1e-9);
  EXPECT_LT(e.max, 0.05);
  EXPECT_LT(CheckSign(Scope(with)).max, 1e-8);
}

TEST(MathTest, SignStartingAtZeroTakesModeFromNextStep) {
  // sgn(sin t) at t = 0 is 0 (blocks.md); from the first step on it follows the input.
  RunResult r = RunYaml(Diagram(R"(  sine: {type: Sine}
  sgn: {type: Sign}
  scope: {type: Scope, inputs: [s]}
)",
                                "  - sine -> sgn\n  - sgn -> scope.s\n",
                                "stop_time: 7, output_interval: 0.01, max_step: 0.1"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  std::vector<double> t = s.Column("time"), y = s.Column("s");
  ASSERT_EQ(t.size(), 701u);
  EXPECT_EQ(y[0], 0);
  for (size_t i = 1; i < t.size(); ++i)
    EXPECT_EQ(y[i], std::sin(t[i]) > 0 ? 1 : -1) << "t=" << t[i];  // no grid point at k*pi
}

TEST(MathTest, SignVectorInput) {
  // Width 2: each element has its own mode and crossing. Exact values.
  RunResult r = RunYaml(Diagram(R"(  a: {type: Sine, phase: 0.5}
  b: {type: Sine, phase: 2}
  mux: {type: Mux}
  sgn: {type: Sign}
  scope: {type: Scope, inputs: [s]}
)",
                                "  - a -> mux.in1\n  - b -> mux.in2\n  - mux -> sgn\n"
                                "  - sgn -> scope.s\n",
                                "stop_time: 7, output_interval: 0.01, max_step: 0.1"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  for (const auto& row : Scope(r).rows) {
    EXPECT_EQ(row[1], std::sin(row[0] + 0.5) > 0 ? 1 : -1) << "t=" << row[0];
    EXPECT_EQ(row[2], std::sin(row[0] + 2) > 0 ? 1 : -1) << "t=" << row[0];
  }
  EXPECT_GE(r.events, 4);  // crossings of a at pi-0.5, 2pi-0.5; of b at pi-2, 2pi-2
}

// Integral of |sin s| over [0, x], x >= 0.
double IntegralAbsSin(double x) {
  double k = std::floor(x / kPi);
  return 2 * k + 1 - std::cos(x - k * kPi);
}

std::string AbsDiagram(bool zero_crossing) {
  return Diagram(std::string(R"(  sine: {type: Sine, phase: 0.5}
  abs: {type: Abs, zero_crossing: )") +
                     (zero_crossing ? "true" : "false") + R"(}
  integ: {type: Integrator}
  scope: {type: Scope, inputs: [a, F]}
)",
                 "  - sine -> abs\n  - abs -> integ, scope.a\n  - integ -> scope.F\n",
                 "stop_time: 10, output_interval: 0.01, rel_tol: 1e-10, abs_tol: 1e-12, "
                 "max_step: 0.1");
}

TEST(MathTest, AbsCrossingsAndIntegral) {
  long events[2] = {0, 0};  // without, with zero crossings
  for (bool zc : {true, false}) {
    SCOPED_TRACE(zc ? "zero_crossing: true" : "zero_crossing: false");
    RunResult r = RunYaml(AbsDiagram(zc));
    ASSERT_EQ(r.exit_status, 0) << r.error;
    const ScopeData& s = Scope(r);
    std::vector<double> t = s.Column("time"), a = s.Column("a"), F = s.Column("F");
    ASSERT_EQ(t.size(), 1001u);
    for (size_t i = 0; i < t.size(); ++i) {
      // The output, with the mode right at every grid point: exact up to one rounding.
      EXPECT_NEAR(a[i], std::abs(std::sin(t[i] + 0.5)), 1e-15) << "t=" << t[i];
      // The integral: tolerance 1e-7, from the solver's tolerances (1e-10 relative, over 10 s;
      // Abs is continuous, so a crossing stepped over costs only a second-order error).
      EXPECT_NEAR(F[i], IntegralAbsSin(t[i] + 0.5) - IntegralAbsSin(0.5), 1e-7) << "t=" << t[i];
    }
    events[zc] = r.events;
  }
  // The crossings at k*pi - 0.5 are events only with zero_crossing: true (the engine counts
  // other events too, such as landing on the stop time: compare the two runs).
  EXPECT_GE(events[1] - events[0], 3);
}

// The limits of the saturation test: sin(t + 0.5) clamped to [-0.8, 0.5].
constexpr double kUpper = 0.5, kLower = -0.8;

// Integral of clamp(sin s, kLower, kUpper) over [0, x], x >= 0, and the crossings of the
// limits in (x0, x1).
double IntegralSatSin(double x) {
  const double a1 = std::asin(kUpper), a2 = kPi - a1;                           // sin above kUpper
  const double b1 = kPi - std::asin(kLower), b2 = 2 * kPi + std::asin(kLower);  // below kLower
  auto one_period = [&](double m) {                                             // m in [0, 2*pi)
    auto sin_part = [](double p, double q) { return std::cos(p) - std::cos(q); };
    double sum = 0;
    sum += sin_part(0, std::min(m, a1));
    if (m > a1) sum += kUpper * (std::min(m, a2) - a1);
    if (m > a2) sum += sin_part(a2, std::min(m, b1));
    if (m > b1) sum += kLower * (std::min(m, b2) - b1);
    if (m > b2) sum += sin_part(b2, m);
    return sum;
  };
  double k = std::floor(x / (2 * kPi));
  return k * one_period(2 * kPi) + one_period(x - k * 2 * kPi);
}

int SatCrossings(double x0, double x1) {
  const double a1 = std::asin(kUpper), a2 = kPi - a1;
  const double b1 = kPi - std::asin(kLower), b2 = 2 * kPi + std::asin(kLower);
  int n = 0;
  for (int k = 0; k < 10; ++k)
    for (double c : {a1, a2, b1, b2}) n += (c + 2 * kPi * k > x0 && c + 2 * kPi * k < x1);
  return n;
}

std::string SatDiagram(bool zero_crossing) {
  return Diagram(std::string(R"(  sine: {type: Sine, phase: 0.5}
  sat: {type: Saturation, upper: 0.5, lower: -0.8, zero_crossing: )") +
                     (zero_crossing ? "true" : "false") + R"(}
  integ: {type: Integrator}
  scope: {type: Scope, inputs: [y, F]}
)",
                 "  - sine -> sat\n  - sat -> integ, scope.y\n  - integ -> scope.F\n",
                 "stop_time: 10, output_interval: 0.01, rel_tol: 1e-10, abs_tol: 1e-12, "
                 "max_step: 0.1");
}

TEST(MathTest, SaturationCrossingsAndIntegral) {
  ASSERT_EQ(SatCrossings(0.5, 10.5), 7);  // the analytic count the events are checked against
  long events[2] = {0, 0};                // without, with zero crossings
  for (bool zc : {true, false}) {
    SCOPED_TRACE(zc ? "zero_crossing: true" : "zero_crossing: false");
    RunResult r = RunYaml(SatDiagram(zc));
    ASSERT_EQ(r.exit_status, 0) << r.error;
    const ScopeData& s = Scope(r);
    std::vector<double> t = s.Column("time"), y = s.Column("y"), F = s.Column("F");
    ASSERT_EQ(t.size(), 1001u);
    for (size_t i = 0; i < t.size(); ++i) {
      // The clamp with the right mode at every grid point: exact up to one rounding.
      EXPECT_NEAR(y[i], std::clamp(std::sin(t[i] + 0.5), kLower, kUpper), 1e-15) << "t=" << t[i];
      // The integral, to the solver's tolerances (1e-10 relative over 10 s): 1e-7.
      EXPECT_NEAR(F[i], IntegralSatSin(t[i] + 0.5) - IntegralSatSin(0.5), 1e-7) << "t=" << t[i];
    }
    events[zc] = r.events;
  }
  // Each crossing of a limit is an event only with zero_crossing: true.
  EXPECT_GE(events[1] - events[0], SatCrossings(0.5, 10.5));
}

TEST(MathTest, SaturationVectorAndInfiniteLimits) {
  RunResult r = RunYaml(Diagram(R"(  a: {type: Sine, amplitude: 3}
  mux: {type: Mux}
  sat: {type: Saturation, upper: [1, 2], lower: [-1, -.inf]}
  half: {type: Saturation, upper: .inf, lower: 0}
  scope: {type: Scope, inputs: [v, h]}
)",
                                "  - a -> mux.in1, mux.in2, half\n  - mux -> sat\n"
                                "  - sat -> scope.v\n  - half -> scope.h\n",
                                "stop_time: 7, output_interval: 0.01, max_step: 0.1"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  for (const auto& row : Scope(r).rows) {
    double u = 3 * std::sin(row[0]);
    // Exact up to the sine's rounding: 1e-12.
    EXPECT_NEAR(row[1], std::clamp(u, -1.0, 1.0), 1e-12) << "t=" << row[0];
    EXPECT_NEAR(row[2], std::min(u, 2.0), 1e-12) << "t=" << row[0];
    EXPECT_NEAR(row[3], std::max(u, 0.0), 1e-12) << "t=" << row[0];
  }
}

TEST(MathTest, SaturationBadLimits) {
  auto error = [](const std::string& params) {
    return CompileError(Diagram(
        "  c: {type: Clock}\n  s: {type: Saturation, " + params + "}\n  t: {type: Terminator}\n",
        "  - c -> s\n  - s -> t\n"));
  };
  std::string err = error("upper: -1, lower: 1");
  EXPECT_TRUE(Contains(err, "lower")) << err;
  EXPECT_TRUE(Contains(err, "upper")) << err;
  err = error("upper: [1, 2, 3], lower: [0, 0]");
  EXPECT_TRUE(Contains(err, "lower")) << err;
  err = error("zero_crossing: maybe");
  EXPECT_TRUE(Contains(err, "zero_crossing")) << err;
}

TEST(MathTest, StopOnSaturationLeavingItsLimit) {
  // sat = clamp(sin t, -2, 0.5) sits at its upper limit from pi/6 to 5*pi/6, where the mode
  // must leave it at the located crossing. The Stop's input, 0.49 - sat (held negative by a
  // Step until t = 2, which is inside the saturated stretch), becomes positive when sat drops
  // below 0.49: at t = pi - asin(0.49), 0.011 s after the limit. Were the mode left at the
  // limit until the next major step, that instant would be missed by up to a step (0.1 s).
  // Tolerance 1e-9 s.
  RunResult r = RunYaml(Diagram(R"(  sine: {type: Sine}
  sat: {type: Saturation, upper: 0.5, lower: -2}
  c: {type: Constant, value: 0.49}
  sum: {type: Sum, signs: "+-"}
  delay: {type: Step, time: 2, before: -1, after: 0}
  gate: {type: Sum}
  stop: {type: Stop}
)",
                                R"(  - sine -> sat
  - c -> sum.in1
  - sat -> sum.in2
  - sum -> gate.in1
  - delay -> gate.in2
  - gate -> stop
)",
                                "stop_time: 10, max_step: 0.1"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_NEAR(r.final_time, kPi - std::asin(0.49), 1e-9);
}

}  // namespace
}  // namespace wiresim
