// diagrams/fig4_pid2dof_lqr.yaml against diagrams/fig4_pid_lqr.yaml (docs/reproduction.md,
// "Beyond the paper: no derivative kick"): the same LQR gains, the position PID replaced by a
// PID2DOF with c = 0. With no reference step the two loops are the same closed loop, so they
// must agree sample by sample; with the paper's 1 m step the PID's derivative kick (Kdx*N =
// -2948 V for about 1/N = 10 ms) goes, and with it most of the overshoot. Default settings of
// the diagrams; each run is one 10 s closed loop of the TWBMR (about 0.1 s of wall time).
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

constexpr double kStepTime = 1;  // the diagrams' step_time, s
constexpr double kStep = 1;      // x_step, m
constexpr double kKdx = -29.47769969, kN = 100;

ScopeData RunDiagram(const std::string& diagram, const std::string& sets = "") {
  std::string dir = TempDir();
  auto r =
      RunCli("run '" + SourceDir() + "/diagrams/" + diagram + "' -o '" + dir + "' --quiet " + sets);
  EXPECT_EQ(r.exit_status, 0) << diagram << ": " << r.err;
  return ReadCsv(dir + "/scope.csv");
}

struct StepNumbers {
  double peak_va = 0;    // max |Va| on the 10 ms output grid, V
  double overshoot = 0;  // max x - x_step, m
  double settle = 0;     // last time |x - x_step| > 2 % of the step, after the step, s
  double x_end = 0, theta_end = 0, t_end = 0;
};

StepNumbers Measure(const ScopeData& s) {
  StepNumbers n;
  auto t = s.Column("time"), x = s.Column("x"), va = s.Column("Va"), th = s.Column("theta");
  for (size_t i = 0; i < t.size(); ++i) {
    n.peak_va = std::max(n.peak_va, std::abs(va[i]));
    n.overshoot = std::max(n.overshoot, x[i] - kStep);
    if (std::abs(x[i] - kStep) > 0.02 * kStep) n.settle = t[i] - kStepTime;
  }
  n.x_end = x.back();
  n.theta_end = th.back();
  n.t_end = t.back();
  return n;
}

// Without a reference step (x_d = 0) c has nothing to weigh: PID2DOF(ref = 0, y = x) is
// -PID(x - 0) term by term, so from a tilt the two diagrams are one closed loop. This pins the
// wiring (ref and y the right way round, Va's signs) independently of the step numbers below.
TEST(Pid2DofPaper, SameLoopAsThePidWithoutAReferenceStep) {
  const std::string sets = "--set x_step=0 --set theta0=0.01";
  ScopeData pid = RunDiagram("fig4_pid_lqr.yaml", sets),
            dof = RunDiagram("fig4_pid2dof_lqr.yaml", sets);
  ASSERT_EQ(pid.rows.size(), dof.rows.size());
  ASSERT_EQ(pid.rows.size(), 1001u);  // up for the 10 s, 10 ms grid
  double peak_x = 0, peak_va = 0;
  for (double v : pid.Column("x")) peak_x = std::max(peak_x, std::abs(v));
  for (double v : pid.Column("Va")) peak_va = std::max(peak_va, std::abs(v));
  ASSERT_GT(peak_x, 1e-3);  // the tilt moves the robot: the comparison is not 0 = 0
  for (const char* col : {"x", "theta", "Va"}) {
    auto a = pid.Column(col), b = dof.Column(col);
    double scale = std::string(col) == "Va" ? peak_va : std::string(col) == "x" ? peak_x : 0.01;
    for (size_t i = 0; i < a.size(); ++i)
      ASSERT_NEAR(a[i], b[i], 1e-5 * scale) << col << " at t = " << pid.rows[i][0];
  }
}

// Measured (10 ms grid): PID peak |Va| 2962 V, overshoot 0.406 m, settling 5.94 s; PID2DOF
// 14.3 V, 0.0142 m (the linear design with the derivative on the measurement predicts 1.5 cm),
// 4.86 s. Both within 2 % of the reference at 10 s (0.9958 m and 1.0142 m; the slow integral
// pole, -0.0071, brings both to 1 m over minutes).
TEST(Pid2DofPaper, SetpointWeightRemovesTheDerivativeKickAndTheOvershoot) {
  StepNumbers pid = Measure(RunDiagram("fig4_pid_lqr.yaml"));
  StepNumbers dof = Measure(RunDiagram("fig4_pid2dof_lqr.yaml"));
  ASSERT_DOUBLE_EQ(pid.t_end, 10);  // neither fell
  ASSERT_DOUBLE_EQ(dof.t_end, 10);

  EXPECT_GT(pid.peak_va, 0.99 * std::abs(kKdx * kN));  // the kick: at least |Kdx| N
  EXPECT_LT(dof.peak_va, 20);
  EXPECT_LT(dof.peak_va, pid.peak_va / 100);

  EXPECT_GT(pid.overshoot, 0.35);
  EXPECT_LT(dof.overshoot, 0.03);
  EXPECT_LT(dof.settle, pid.settle);

  for (const StepNumbers& n : {pid, dof}) {
    EXPECT_NEAR(n.x_end, kStep, 0.02 * kStep);
    EXPECT_NEAR(n.theta_end, 0, 1e-3);
    EXPECT_LT(n.settle, 6.5);
  }
}

}  // namespace
}  // namespace wiresim
