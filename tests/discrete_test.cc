// Tests of the Discrete family (blocks/discrete.cc): ZeroOrderHold and UnitDelay, against
// sequences computed by hand from the sample indices (integer arithmetic, so that no floating
// point floor decides a boundary).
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

using testing::Scope;

// The grid times 0.05 + 0.1 k never fall on a hit of 0.3 or 0.5 (0.05 + 0.1k = 0.3m needs
// 1 + 2k = 6m; = 0.5m needs 1 + 2k = 10m: odd against even), so each checked value lies
// strictly between hits. Index of the last hit of period p/10 at or before t = (1 + 2k)/20:
// floor((1 + 2k) / (2 p)).
long LastHit(int k, int period_tenths) { return (1 + 2 * k) / (2 * period_tenths); }

TEST(DiscreteTest, MultirateZeroOrderHoldAndUnitDelay) {
  // clock t sampled by a ZOH at 0.3 s, by a UnitDelay at 0.5 s (initial -1), and the ZOH's
  // output delayed by a UnitDelay at 0.5 s (a rate transition, initial 7).
  RunResult r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 4, output_interval: 0.01}
blocks:
  t: {type: Clock}
  zoh: {type: ZeroOrderHold, sample_time: 0.3}
  ud: {type: UnitDelay, sample_time: 0.5, initial: -1}
  chain: {type: UnitDelay, sample_time: 0.5, initial: 7}
  scope: {type: Scope, inputs: [zoh, ud, chain]}
connections:
  - t -> zoh, ud
  - zoh -> chain, scope.zoh
  - ud -> scope.ud
  - chain -> scope.chain
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  for (int k = 0; k < 39; ++k) {
    const double t = 0.05 + 0.1 * k;
    // ZOH: the clock at the last 0.3 hit, m * 0.3 (exact up to rounding of m * 0.3).
    const long m = LastHit(k, 3);
    EXPECT_NEAR(s.At("zoh", t), 0.3 * m, 1e-12) << "t = " << t;
    // UnitDelay: the clock at the hit before the last 0.5 hit, or `initial` until the second.
    const long j = LastHit(k, 5);
    EXPECT_NEAR(s.At("ud", t), j == 0 ? -1 : 0.5 * (j - 1), 1e-12) << "t = " << t;
    // Chained: the ZOH's output at the 0.5 hit j - 1, which is the clock at the last 0.3 hit
    // at or before 0.5 (j - 1): floor(5 (j - 1) / 3), an integer division. At a common hit
    // (1.5, 3.0) the ZOH has already taken its new sample when the UnitDelay stores it.
    const double expected = j == 0 ? 7 : 0.3 * ((5 * (j - 1)) / 3);
    EXPECT_NEAR(s.At("chain", t), expected, 1e-12) << "t = " << t;
  }
}

TEST(DiscreteTest, VectorsAndADiscreteLoop) {
  // A vector through both blocks (the ZOH inherits width 2 from a Mux; the UnitDelay takes
  // it from its vector initial state), and a counter: a UnitDelay in a loop with a Sum,
  // y[k+1] = y[k] + 1, with no width given anywhere but the Constant's.
  RunResult r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 2, output_interval: 0.01}
blocks:
  t: {type: Clock}
  neg: {type: Gain, gain: -2}
  mux: {type: Mux}
  zoh: {type: ZeroOrderHold, sample_time: 0.25}
  ud: {type: UnitDelay, sample_time: 0.4, initial: [10, 20]}
  one: {type: Constant, value: 1}
  sum: {type: Sum}
  count: {type: UnitDelay, sample_time: 0.2}
  scope: {type: Scope, inputs: [zoh, ud, count]}
connections:
  - t -> mux.in1, neg
  - neg -> mux.in2
  - mux -> zoh, ud
  - zoh -> scope.zoh
  - ud -> scope.ud
  - one -> sum.in1
  - count -> sum.in2, scope.count
  - sum -> count
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  for (int k = 0; k < 19; ++k) {
    const double t = 0.05 + 0.1 * k;  // never on a hit of 0.25, 0.4 or 0.2 (odd twentieths)
    const long z = (1 + 2 * k) / 5;   // last 0.25 hit: floor(t / 0.25) = floor((1 + 2k) / 5)
    EXPECT_NEAR(s.At("zoh[1]", t), 0.25 * z, 1e-12) << t;
    EXPECT_NEAR(s.At("zoh[2]", t), -0.5 * z, 1e-12) << t;
    const long j = (1 + 2 * k) / 8;  // last 0.4 hit
    EXPECT_NEAR(s.At("ud[1]", t), j == 0 ? 10 : 0.4 * (j - 1), 1e-12) << t;
    EXPECT_NEAR(s.At("ud[2]", t), j == 0 ? 20 : -0.8 * (j - 1), 1e-12) << t;
    const long c = (1 + 2 * k) / 4;  // last 0.2 hit: the count is its index
    EXPECT_EQ(s.At("count", t), static_cast<double>(c)) << t;
  }
}

TEST(DiscreteTest, SampleTimeMustBePositive) {
  std::string err = testing::CompileError(R"(wiresim: 1
blocks:
  t: {type: Clock}
  zoh: {type: ZeroOrderHold, sample_time: 0}
  x: {type: Terminator}
connections:
  - t -> zoh
  - zoh -> x
)");
  EXPECT_NE(err.find("sample_time"), std::string::npos) << err;
  err = testing::CompileError(R"(wiresim: 1
blocks:
  t: {type: Clock}
  ud: {type: UnitDelay}
  x: {type: Terminator}
connections:
  - t -> ud
  - ud -> x
)");
  EXPECT_NE(err.find("sample_time"), std::string::npos) << err;
}

}  // namespace
}  // namespace wiresim
