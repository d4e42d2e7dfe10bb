// diagrams/examples/discrete_pid.yaml from the command line: a DiscretePID (T = 0.1 s) around
// the plant 1/(s + 1), its measurement sampled by a ZeroOrderHold. At the hits the loop is a
// set of difference equations (the diagram's description); they are iterated here and
// compared with the run's CSV, which must also settle at the reference.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::ReadCsv;
using testing::RunCli;
using testing::ScopeData;
using testing::SourceDir;
using testing::TempDir;

// The diagram's parameters.
constexpr double kT = 0.1, kP = 2, kI = 2, kD = 0.2, kN = 5, kRef = 1, kStepTime = 0.25;

struct Hit {
  double y, u;  // plant output at the hit, PID output from the hit on
};

// The sampled loop, exactly: 1/(s + 1) under an input held over [kT, (k+1)T) is
// y_{k+1} = a y_k + (1 - a) u_k with a = exp(-T); the PID is DiscretePID's forward Euler.
std::vector<Hit> DifferenceEquations(int hits) {
  const double a = std::exp(-kT);
  double y = 0, xi = 0, f = 0;
  std::vector<Hit> out;
  for (int k = 0; k < hits; ++k) {
    double r = k * kT > kStepTime ? kRef : 0;  // the step lies between two hits
    double e = r - y, d = kN * (e - f), u = kP * e + kI * xi + kD * d;
    xi += kT * e;
    f += kT * d;
    out.push_back({y, u});
    y = a * y + (1 - a) * u;
  }
  return out;
}

TEST(DiscretePidExample, MatchesTheDifferenceEquationsAndReachesTheReference) {
  std::string dir = TempDir();
  auto r = RunCli("run '" + SourceDir() + "/diagrams/examples/discrete_pid.yaml' -o '" + dir +
                  "' --quiet");
  ASSERT_EQ(r.exit_status, 0) << r.err;
  ScopeData s = ReadCsv(dir + "/scope.csv");
  ASSERT_EQ(s.rows.size(), 101u);  // 0 to 5 s every 0.05 s

  std::vector<Hit> hits = DifferenceEquations(51);  // t = 0, 0.1, ..., 5
  for (size_t k = 0; k < hits.size(); ++k) {
    double t = k * kT;
    // Default tolerances of the engine: the plant's state is integrated, not sampled exactly.
    EXPECT_NEAR(s.At("y", t), hits[k].y, 1e-4) << "t = " << t;
    EXPECT_NEAR(s.At("y_sampled", t), hits[k].y, 1e-4) << "t = " << t;
    EXPECT_NEAR(s.At("u", t), hits[k].u, 1e-3) << "t = " << t;
  }
  EXPECT_DOUBLE_EQ(s.At("u", 0.3), kP + kD * kN);  // first hit after the step: e = 1

  // Final value: the integral term leaves no offset on this type-0 plant (a P controller
  // would settle at P/(1 + P) = 0.667). Within 2 % from 2.5 s on, 0.3 % at 5 s.
  auto t = s.Column("time"), y = s.Column("y");
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] < 2.5) continue;
    EXPECT_NEAR(y[i], kRef, 0.02 * kRef) << "t = " << t[i];
  }
  EXPECT_NEAR(y.back(), kRef, 0.003);
}

}  // namespace
}  // namespace wiresim
