// docs/reproduction.md: the diagrams it adds run from the command line, and the delay and mass
// studies' numbers (diagrams/sweeps/) hold at the bracket the report states. Each run is one
// 20 s closed loop of the TWBMR (about 0.1 s of wall time).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::ReadCsv;
using testing::RunCli;
using testing::ScopeData;
using testing::SourceDir;
using testing::TempDir;

struct Loop {
  int exit_status = 0;
  std::string err;
  ScopeData scope;
};

// One 20 s run of diagrams/loop_CTRL.yaml, with the settings of diagrams/sweeps/delay_*.yaml.
Loop RunLoop(const std::string& ctrl, const std::string& sets) {
  std::string dir = TempDir();
  auto r = RunCli("run '" + SourceDir() + "/diagrams/loop_" + ctrl + ".yaml' -o '" + dir +
                  "' --quiet --stop-time 20 --rel-tol 1e-6 --abs-tol 1e-8 " + sets);
  Loop l;
  l.exit_status = r.exit_status;
  l.err = r.err;
  if (r.exit_status == 0) l.scope = ReadCsv(dir + "/scope.csv");
  return l;
}

// The "tolerates" criterion of docs/reproduction.md (tools/sweeps/metrics.py, ok=1): the run
// reaches 20 s and over its last 2 s |x - x_d| < 0.05 m and |theta| < 0.05 rad.
bool Tolerates(const Loop& l) {
  if (l.exit_status != 0 || l.scope.rows.empty()) return false;
  auto t = l.scope.Column("time"), x = l.scope.Column("x"), xd = l.scope.Column("x_d"),
       th = l.scope.Column("theta");
  if (t.back() < 20 - 1e-9) return false;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t.back() - 2) continue;
    if (std::abs(x[i] - xd[i]) >= 0.05 || std::abs(th[i]) >= 0.05) return false;
  }
  return true;
}

double PeakTilt(const Loop& l) {
  double p = 0;
  for (double v : l.scope.Column("theta")) p = std::max(p, std::abs(v));
  return p;
}

TEST(ReproductionTest, TransportDelayFeedbackPathRunsInBothLoops) {
  const std::string transport = "--set feedback.file=feedback_path_transport.yaml ";
  for (const char* ctrl : {"smc", "pid"}) {
    // Delay 0: a pass-through, the same run as feedback_path.yaml's.
    Loop pade = RunLoop(ctrl, "");
    Loop zero = RunLoop(ctrl, transport + "--set fb_delay=0");
    ASSERT_EQ(pade.exit_status, 0) << pade.err;
    ASSERT_EQ(zero.exit_status, 0) << zero.err;
    EXPECT_NEAR(zero.scope.Column("x").back(), pade.scope.Column("x").back(), 1e-6) << ctrl;
    // 20 ms of true delay: both stay up and settle (the sweep's limit is 23.5 ms with the step).
    Loop d = RunLoop(ctrl, transport + "--set fb_delay=0.02");
    ASSERT_EQ(d.exit_status, 0) << d.err;
    EXPECT_TRUE(Tolerates(d)) << ctrl;
  }
}

TEST(ReproductionTest, SmcPadeDelayLimitWithTheStepIsInTheReportedBracket) {
  // docs/reproduction.md: the SMC tolerates a Pade delay of 23.1 ms with the 1 m step, not
  // 23.8 ms (the singular-gain Stop ends the run early); the sweep's 0.5 ms grid puts the limit
  // between 23.5 and 24.0 ms, inside that bracket.
  Loop below = RunLoop("smc", "--set fb_delay=0.0231");
  Loop above = RunLoop("smc", "--set fb_delay=0.0238");
  ASSERT_EQ(below.exit_status, 0) << below.err;
  ASSERT_EQ(above.exit_status, 0) << above.err;
  EXPECT_TRUE(Tolerates(below));
  EXPECT_FALSE(Tolerates(above));
  EXPECT_LT(above.scope.Column("time").back(), 20);
}

TEST(ReproductionTest, SmcToleratesThePapersDelayOnlyWithoutTheStep) {
  // The paper's G_D (0.0932 s): in regulation from theta0 = 0.01 the SMC tolerates it (up to
  // 139.4 ms), the PID-LQR does not (up to 34.4 ms).
  const std::string reg = "--set x_step=0 --set theta0=0.01 --set fb_delay=0.0932 ";
  Loop smc = RunLoop("smc", reg);
  Loop pid = RunLoop("pid", reg);
  ASSERT_EQ(smc.exit_status, 0) << smc.err;
  ASSERT_EQ(pid.exit_status, 0) << pid.err;
  EXPECT_TRUE(Tolerates(smc));
  EXPECT_FALSE(Tolerates(pid));
}

TEST(ReproductionTest, BodyMassOffByTwentyPercentFeedsThePlantOnly) {
  // robot.Mp changes the plant; the controllers keep their nominal design. Both stay upright
  // and settle at +-20 %; the peak tilt grows with the mass.
  for (const char* ctrl : {"smc", "pid"}) {
    Loop light = RunLoop(ctrl, "--set robot.Mp=0.904");
    Loop nominal = RunLoop(ctrl, "");
    Loop heavy = RunLoop(ctrl, "--set robot.Mp=1.356");
    for (const Loop* l : {&light, &nominal, &heavy}) {
      ASSERT_EQ(l->exit_status, 0) << l->err;
      EXPECT_TRUE(Tolerates(*l)) << ctrl;
    }
    EXPECT_LT(PeakTilt(light), PeakTilt(nominal)) << ctrl;
    EXPECT_LT(PeakTilt(nominal), PeakTilt(heavy)) << ctrl;
  }
}

}  // namespace
}  // namespace wiresim
