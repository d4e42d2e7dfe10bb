// Tests of blocks/routing.cc: Switch and MinMax, directly through the block harness and in
// diagrams against closed forms with the default simulation settings.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tests/block_harness.h"
#include "tests/switching_util.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

using namespace testing;  // the block-test helpers: harness, runs, switching references
using V = std::vector<double>;

// ---- Switch ----

TEST(SwitchTest, CriteriaAtAndAroundTheThreshold) {
  struct Case {
    const char* criteria;
    double below, at, above;  // 1: in1 passed, 0: in3
  };
  for (const Case& c : {Case{"u2 >= threshold", 0, 1, 1}, Case{"u2 > threshold", 0, 0, 1},
                        Case{"u2 != 0", 1, 0, 1}}) {
    SCOPED_TRACE(c.criteria);
    // threshold 0 so that "u2 != 0" tests the same three points.
    BlockHarness h("Switch", std::string("criteria: \"") + c.criteria + "\"");
    h.SetInputWidths({1, 3, 1});
    EXPECT_EQ(h.block().outputs()[0].width, 3);
    h.SetInput(0, {10});
    h.SetInput(1, {-1, 0, 1});
    h.SetInput(2, {20});
    h.Start(0);
    auto pick = [](double first) { return first != 0 ? 10.0 : 20.0; };
    EXPECT_EQ(h.Output(), (V{pick(c.below), pick(c.at), pick(c.above)}));
  }
}

TEST(SwitchTest, ModeFrozenBetweenMajorStepsAndSetAtTheCrossing) {
  BlockHarness h("Switch", "threshold: 0.5");
  h.SetInputWidths({1, 1, 1});
  ASSERT_EQ(h.block().num_zero_crossings(), 1);
  h.SetInput(0, {1});
  h.SetInput(1, {0});
  h.SetInput(2, {-1});
  h.Start(0);
  EXPECT_EQ(h.OutputScalar(), -1);
  h.SetInput(1, {0.7});
  h.Minor();
  EXPECT_EQ(h.OutputScalar(), -1);  // frozen
  EXPECT_EQ(h.ZeroCrossings(), (V{0.7 - 0.5}));
  h.SetInput(1, {0.5});
  h.SetTime(1);
  h.Cross({-1});  // exactly on the threshold, falling: in3 although u2 >= threshold holds
  EXPECT_EQ(h.OutputScalar(), -1);
  h.SetTime(2);
  h.Major();  // staying on the threshold: decided by equality
  EXPECT_EQ(h.OutputScalar(), 1);
}

// A Switch between the constants a (in1) and b (in3) under the control sin t (in2), and the
// integral of its output: the scope records y (the switch) and F (its integral).
std::string SwitchedSineIntegral(double a, double b, const std::string& switch_params) {
  return Diagram("  sine: {type: Sine}\n  a: {type: Constant, value: " + std::to_string(a) +
                     "}\n  b: {type: Constant, value: " + std::to_string(b) +
                     "}\n  sw: {type: Switch, " + switch_params +
                     "}\n  int: {type: Integrator}\n  scope: {type: Scope, inputs: [y, F]}\n",
                 "  - a -> sw.in1\n  - sine -> sw.in2\n  - b -> sw.in3\n  - sw -> int, "
                 "scope.y\n  - int -> scope.F\n");
}

TEST(SwitchTest, SwitchingInstantsOfASine) {
  // out = 2 while sin t >= 0.3, else -1; its integral is exact but for the located switches.
  RunResult r = RunYaml(SwitchedSineIntegral(2, -1, "threshold: 0.3"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  std::vector<double> switches = SineCrossings(0.3, 10);
  auto level = [](double m) { return std::sin(m) >= 0.3 ? 2.0 : -1.0; };
  for (const auto& row : Scope(r).rows) {
    // Four switches of height 3: 3e-9 each is 1e-9 s.
    EXPECT_NEAR(row[2], PiecewiseIntegral(level, switches, row[0]), 12e-9) << "t=" << row[0];
  }
}

TEST(SwitchTest, AControlStartingOnTheThresholdTakesTheSideItLeavesTowards) {
  // in2 = sin t starts exactly on the threshold 0. "u2 > threshold" gives in3 (-1) at t = 0
  // only: the start counts as a crossing in the direction sin t leaves, so the first step
  // already passes in1 and the integral is the triangle wave, the integral of sgn(sin t),
  // exactly but for the located switches (1e-9 s each, of height 2).
  RunResult r = RunYaml(SwitchedSineIntegral(1, -1, "criteria: \"u2 > threshold\""));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const auto& s = Scope(r);
  EXPECT_EQ(s.rows.at(0)[1], -1);  // the threshold's value, at the start instant only
  EXPECT_EQ(s.rows.at(1)[1], 1);
  std::vector<double> switches = {kPi, 2 * kPi, 3 * kPi};
  auto level = [](double m) { return std::sin(m) > 0 ? 1.0 : -1.0; };
  for (const auto& row : s.rows)
    EXPECT_NEAR(row[2], PiecewiseIntegral(level, switches, row[0]), 6e-9) << "t=" << row[0];
}

TEST(SwitchTest, BadCriteriaIsALocatedError) {
  std::string err = BlockHarness::BuildError("Switch", "criteria: \"u2 >= 0\"");
  EXPECT_TRUE(Contains(err, "test.yaml:3:")) << err;
  EXPECT_TRUE(Contains(err, "parameter 'criteria'")) << err;
  EXPECT_TRUE(Contains(err, "is not one of 'u2 >= threshold', 'u2 > threshold', 'u2 != 0'")) << err;
}

// ---- MinMax ----

TEST(MinMaxTest, OneInputAndSeveralInputsDirect) {
  BlockHarness one("MinMax", "function: max");
  one.SetInputWidths({4});
  EXPECT_EQ(one.block().outputs()[0].width, 1);
  ASSERT_EQ(one.block().num_zero_crossings(), 4);
  one.SetInput(0, {1, 5, -2, 3});
  one.Start(0);
  EXPECT_EQ(one.OutputScalar(), 5);
  // Candidate margins: selected (5) minus each; the selected one's own is 1.
  EXPECT_EQ(one.ZeroCrossings(), (V{4, 1, 7, 2}));
  one.SetInput(0, {1, 5, -2, 6});
  one.Minor();
  EXPECT_EQ(one.OutputScalar(), 5);  // frozen on element 2
  one.Cross({0, 0, 0, -1});          // element 4 overtook it
  EXPECT_EQ(one.OutputScalar(), 6);

  BlockHarness two("MinMax", "function: min, inputs: 2");
  two.SetInputWidths({2, 1});
  two.SetInput(0, {1, -4});
  two.SetInput(1, {0});
  two.Start(0);
  EXPECT_EQ(two.Output(), (V{0, -4}));
}

TEST(MinMaxTest, MaxOfSineAndCosineInADiagram) {
  // max(sin t, cos t) has kinks at pi/4 + k pi, each a located event. Its integral from 0:
  // F(t) = integral of cos on the pieces where cos >= sin, of sin elsewhere. Tolerance 3e-4:
  // the global error CVODE accumulates on a smooth integrand over 10 s with the default
  // tolerances (the integral of a bare sine is off by 3.3e-5 already).
  RunResult r = RunYaml(Diagram(R"(  s: {type: Sine}
  c: {type: Sine, phase: 1.5707963267948966}
  mx: {type: MinMax, function: max, inputs: 2}
  int: {type: Integrator}
  scope: {type: Scope, inputs: [y, F]}
)",
                                R"(  - s -> mx.in1
  - c -> mx.in2
  - mx -> int, scope.y
  - int -> scope.F
)"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  auto exact = [](double t) {
    // Antiderivative pieces between the kinks at pi/4 + k pi.
    double sum = 0, from = 0;
    for (int k = 0; from < t; ++k) {
      double to = std::min(t, kPi / 4 + k * kPi);
      bool cos_wins = std::cos(0.5 * (from + to)) >= std::sin(0.5 * (from + to));
      sum += cos_wins ? std::sin(to) - std::sin(from) : std::cos(from) - std::cos(to);
      from = to;
    }
    return sum;
  };
  for (const auto& row : Scope(r).rows) {
    EXPECT_NEAR(row[1], std::max(std::sin(row[0]), std::cos(row[0])), 1e-12) << row[0];
    EXPECT_NEAR(row[2], exact(row[0]), 3e-4) << "t=" << row[0];
  }
  EXPECT_GE(r.events, 3);  // the kinks at pi/4, 5 pi/4, 9 pi/4 (and the stop time)
}

TEST(MinMaxTest, TheSelectionChangesAtTheLocatedInstant) {
  // max(sin t, cos t) - cos t is exactly 0 while the cosine is selected, and positive from the
  // located instant pi/4 where the sine overtakes it: a Stop on it ends the run there.
  // Tolerance 1e-9 s.
  RunResult r = RunYaml(Diagram(R"(  s: {type: Sine}
  c: {type: Sine, phase: 1.5707963267948966}
  mx: {type: MinMax, function: max, inputs: 2}
  d: {type: Sum, signs: "+-"}
  stop: {type: Stop}
)",
                                R"(  - s -> mx.in1
  - c -> mx.in2, d.in2
  - mx -> d.in1
  - d -> stop
)"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_NEAR(r.final_time, kPi / 4, 1e-9);
}

}  // namespace
}  // namespace wiresim
