// Tests of blocks/logic.cc: Relay, RelationalOperator, LogicalOperator. Direct calls through the
// block harness, then whole diagrams against closed forms (switching instants to 1e-9 s with
// the default simulation settings).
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

// ---- Relay ----

TEST(RelayTest, HysteresisDirect) {
  BlockHarness h("Relay", "on_point: 1, off_point: -1, on_value: 5, off_value: -5");
  ASSERT_TRUE(h.ok());
  h.SetInputWidths({1});
  ASSERT_EQ(h.block().num_zero_crossings(), 2);
  h.SetInput(0, {0});
  h.Start(0);
  EXPECT_EQ(h.OutputScalar(), -5);  // initial "off", and 0 is between the points
  h.SetInput(0, {1});
  EXPECT_TRUE(h.Major());  // u >= on_point at a major step
  EXPECT_EQ(h.OutputScalar(), 5);
  h.SetInput(0, {-0.5});
  EXPECT_FALSE(h.Major());  // between the points: keeps its state
  EXPECT_EQ(h.OutputScalar(), 5);
  EXPECT_EQ(h.ZeroCrossings(), (V{-1.5, 0.5}));
  h.SetInput(0, {-1});
  h.Cross({0, -1});  // located: u fell through off_point
  EXPECT_EQ(h.OutputScalar(), -5);
}

TEST(RelayTest, EqualPointsKeepTheStateOnThePoint) {
  BlockHarness h("Relay", "initial: on");
  h.SetInputWidths({1});
  h.SetInput(0, {0});
  h.Start(0);
  EXPECT_EQ(h.OutputScalar(), 1);  // u = on_point = off_point: keeps "on"
  h.SetInput(0, {-1e-300});
  h.Major();
  EXPECT_EQ(h.OutputScalar(), 0);
  h.SetInput(0, {0});
  h.Major();
  EXPECT_EQ(h.OutputScalar(), 0);  // and now keeps "off"
}

TEST(RelayTest, BadPointsAreLocatedErrors) {
  std::string err = BlockHarness::BuildError("Relay", "on_point: -1, off_point: 1");
  EXPECT_TRUE(Contains(err, "test.yaml:3:")) << err;
  EXPECT_TRUE(Contains(err, "parameter 'on_point'")) << err;
  err = BlockHarness::BuildError("Relay", "initial: maybe");
  EXPECT_TRUE(Contains(err, "'maybe' is not one of 'off', 'on'")) << err;
}

// The relay of the sine: on at pi/6 + 2 pi k (sin t rising through 0.5), off at 7 pi/6 + 2 pi k
// (falling through -0.5).
double RelayOnTime(double t) {
  std::vector<double> switches;
  for (int k = 0; k < 5; ++k) {
    switches.push_back(kPi / 6 + 2 * kPi * k);
    switches.push_back(7 * kPi / 6 + 2 * kPi * k);
  }
  auto on = [](double m) {
    double phase = std::fmod(m, 2 * kPi);
    return phase > kPi / 6 && phase < 7 * kPi / 6 ? 1.0 : 0.0;
  };
  return PiecewiseIntegral(on, switches, t);
}

TEST(RelayTest, SwitchingInstantsOfASine) {
  RunResult r = RunYaml(Diagram(R"(  sine: {type: Sine}
  relay: {type: Relay, on_point: 0.5, off_point: -0.5}
  int: {type: Integrator}
  scope: {type: Scope, inputs: [y, F]}
)",
                                "  - sine -> relay\n  - relay -> int, scope.y\n"
                                "  - int -> scope.F\n"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const auto& s = Scope(r);
  // The hysteresis: at pi the sine is 0 and the relay still on; at 2 pi it is off.
  EXPECT_EQ(s.At("y", kPi), 1);
  EXPECT_EQ(s.At("y", 2 * kPi), 0);
  // Four switches of height 1 in [0, 10]: 1e-9 s each.
  for (const auto& row : s.rows) EXPECT_NEAR(row[2], RelayOnTime(row[0]), 4e-9) << row[0];
}

TEST(RelayTest, WithoutZeroCrossingsItStillKeepsItsStateAndSwitchesAtSteps) {
  // The sine from the oscillator x'' = -x, whose states make the solver step; the relay
  // switches at the first major step after each point, so its on-time is off by up to a step.
  RunResult r = RunYaml(Diagram(R"(  v: {type: Integrator, initial: 1}
  x: {type: Integrator}
  neg: {type: Gain, gain: -1}
  relay: {type: Relay, on_point: 0.5, off_point: -0.5, zero_crossing: false}
  int: {type: Integrator}
  scope: {type: Scope, inputs: [y, F]}
)",
                                R"(  - v -> x
  - x -> neg, relay
  - neg -> v
  - relay -> int, scope.y
  - int -> scope.F
)"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const auto& s = Scope(r);
  EXPECT_EQ(s.At("y", kPi), 1);
  EXPECT_EQ(s.At("y", 2 * kPi), 0);
  double worst = 0;
  for (const auto& row : s.rows) worst = std::max(worst, std::abs(row[2] - RelayOnTime(row[0])));
  EXPECT_GT(worst, 1e-9);  // not located
  EXPECT_LT(worst, 0.5);   // but within the solver's steps
}

// ---- RelationalOperator ----

TEST(RelationalOperatorTest, EqualityAndCrossingsDirect) {
  BlockHarness h("RelationalOperator", "operator: \">=\"");
  h.SetInputWidths({2, 1});
  ASSERT_EQ(h.block().num_zero_crossings(), 2);
  h.SetInput(0, {1, 3});
  h.SetInput(1, {1});
  h.Start(0);
  EXPECT_EQ(h.Output(), (V{1, 1}));  // equal: >= holds
  h.SetTime(1);
  h.SetInput(0, {1, 0});
  h.Cross({0, -1});  // element 2 fell through in2
  EXPECT_EQ(h.Output(), (V{1, 0}));
  // Exactly equal at a located crossing: the direction decides ("falling" through b: a < b).
  h.SetTime(2);
  h.Cross({-1, 0});
  EXPECT_EQ(h.Output(), (V{0, 0}));
  h.Major();  // the same instant: kept
  EXPECT_EQ(h.Output(), (V{0, 0}));
  h.SetTime(3);
  h.Major();  // still equal later: the relation at equality
  EXPECT_EQ(h.Output(), (V{1, 0}));

  BlockHarness eq("RelationalOperator", "operator: \"==\"");
  eq.SetInputWidths({1, 1});
  EXPECT_EQ(eq.block().num_zero_crossings(), 0);
  eq.SetInput(0, {2});
  eq.SetInput(1, {2});
  eq.Start(0);
  EXPECT_EQ(eq.OutputScalar(), 1);
}

TEST(RelationalOperatorTest, SwitchingInstantsOfASine) {
  RunResult r = RunYaml(Diagram(R"(  sine: {type: Sine}
  c: {type: Constant, value: 0.3}
  gt: {type: RelationalOperator, operator: ">"}
  le: {type: RelationalOperator, operator: "<="}
  igt: {type: Integrator}
  ile: {type: Integrator}
  scope: {type: Scope, inputs: [gt, le]}
)",
                                R"(  - sine -> gt.in1, le.in1
  - c -> gt.in2, le.in2
  - gt -> igt
  - le -> ile
  - igt -> scope.gt
  - ile -> scope.le
)"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  std::vector<double> switches = SineCrossings(0.3, 10);
  ASSERT_EQ(switches.size(), 4u);
  auto above = [](double m) { return std::sin(m) > 0.3 ? 1.0 : 0.0; };
  for (const auto& row : Scope(r).rows) {
    double t = row[0], exact = PiecewiseIntegral(above, switches, t);
    EXPECT_NEAR(row[1], exact, 4e-9) << "t=" << t;  // 1e-9 s per switch
    EXPECT_NEAR(row[2], t - exact, 4e-9) << "t=" << t;
  }
}

TEST(RelationalOperatorTest, BadOperatorIsALocatedError) {
  std::string err = BlockHarness::BuildError("RelationalOperator", "operator: \"=<\"");
  EXPECT_TRUE(Contains(err, "test.yaml:3:")) << err;
  EXPECT_TRUE(Contains(err, "is not one of '<', '<=', '>', '>=', '==', '!='")) << err;
}

// ---- LogicalOperator ----

TEST(LogicalOperatorTest, TruthTables) {
  // Inputs a = [0, 0, 1, 1], b = [0, 1, 0, 1] (nonzero is true: 1 and -2.5).
  struct Case {
    const char* op;
    V expected;
  };
  for (const Case& c :
       {Case{"AND", {0, 0, 0, 1}}, Case{"OR", {0, 1, 1, 1}}, Case{"NAND", {1, 1, 1, 0}},
        Case{"NOR", {1, 0, 0, 0}}, Case{"XOR", {0, 1, 1, 0}}}) {
    SCOPED_TRACE(c.op);
    BlockHarness h("LogicalOperator", std::string("operator: ") + c.op);
    h.SetInputWidths({4, 4});
    h.SetInput(0, {0, 0, 1, -2.5});
    h.SetInput(1, {0, 1, 0, 1});
    h.Start(0);
    EXPECT_EQ(h.Output(), c.expected);
  }
  BlockHarness x3("LogicalOperator", "operator: XOR, inputs: 3");
  x3.SetInputWidths({1, 1, 1});
  x3.SetInput(0, {1});
  x3.SetInput(1, {1});
  x3.SetInput(2, {1});
  x3.Start(0);
  EXPECT_EQ(x3.OutputScalar(), 1);  // an odd number of true inputs
  BlockHarness n("LogicalOperator", "operator: NOT");
  n.SetInputWidths({3});
  n.SetInput(0, {0, 2, -1});
  n.Start(0);
  EXPECT_EQ(n.Output(), (V{1, 0, 0}));
  BlockHarness all("LogicalOperator", "operator: AND, inputs: 1");
  all.SetInputWidths({3});
  EXPECT_EQ(all.block().outputs()[0].width, 1);  // across the elements of one input
  all.SetInput(0, {1, 1, 0});
  all.Start(0);
  EXPECT_EQ(all.OutputScalar(), 0);
}

TEST(LogicalOperatorTest, NotTakesOneInput) {
  std::string err = BlockHarness::BuildError("LogicalOperator", "operator: NOT, inputs: 2");
  EXPECT_TRUE(Contains(err, "test.yaml:3:")) << err;
  EXPECT_TRUE(Contains(err, "parameter 'inputs': NOT takes one input")) << err;
}

TEST(LogicalOperatorTest, CombinesRelationsInADiagram) {
  // 1 where 0.3 < sin t <= 0.8 (an AND of two located relations), integrated: switches at the
  // crossings of 0.3 and 0.8 to 1e-9 s each.
  RunResult r = RunYaml(Diagram(R"(  sine: {type: Sine}
  lo: {type: Constant, value: 0.3}
  hi: {type: Constant, value: 0.8}
  above: {type: RelationalOperator, operator: ">"}
  below: {type: RelationalOperator, operator: "<="}
  both: {type: LogicalOperator, operator: AND}
  int: {type: Integrator}
  scope: {type: Scope, inputs: [F]}
)",
                                R"(  - sine -> above.in1, below.in1
  - lo -> above.in2
  - hi -> below.in2
  - above -> both.in1
  - below -> both.in2
  - both -> int
  - int -> scope.F
)"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  std::vector<double> switches = SineCrossings(0.3, 10);
  for (double t : SineCrossings(0.8, 10)) switches.push_back(t);
  auto inside = [](double m) { return std::sin(m) > 0.3 && std::sin(m) <= 0.8 ? 1.0 : 0.0; };
  for (const auto& row : Scope(r).rows)
    EXPECT_NEAR(row[1], PiecewiseIntegral(inside, switches, row[0]), 8e-9) << "t=" << row[0];
}

}  // namespace
}  // namespace wiresim
