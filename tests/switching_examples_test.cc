// The examples of the switching and table blocks, run from the command line and checked against
// closed forms: diagrams/examples/thermostat.yaml (Relay) and gain_scheduled.yaml (Lookup1D).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace wiresim {
namespace {

testing::ScopeData RunExample(const std::string& name) {
  std::string dir = testing::TempDir();
  auto r = testing::RunCli("run '" + testing::SourceDir() + "/diagrams/examples/" + name +
                           ".yaml' -o '" + dir + "' --quiet");
  EXPECT_EQ(r.exit_status, 0) << name << ": " << r.err;
  return testing::ReadCsv(dir + "/scope.csv");
}

TEST(SwitchingExamples, ThermostatCyclesAsTheClosedFormSays) {
  // T' = (5 + 40 h - T)/30, h the heater (on: 1). Each stretch is an exponential towards 45
  // (on) or 5 (off), so the switches are where it reaches 20.5 (off) or 19.5 (on): a stretch
  // from T1 to T2 towards Te lasts 30 ln((T1 - Te)/(T2 - Te)).
  testing::ScopeData s = RunExample("thermostat");
  ASSERT_FALSE(s.rows.empty());
  struct Stretch {
    double t0, T0, target;
  };
  std::vector<Stretch> stretches;
  double t = 0, T = 15;
  bool on = true;
  while (t < 200) {
    double target = on ? 45 : 5, end = on ? 20.5 : 19.5;
    stretches.push_back({t, T, target});
    t += 30 * std::log((T - target) / (end - target));
    T = end;
    on = !on;
  }
  ASSERT_GE(stretches.size(), 100u);  // 56 cycles in 180 min
  // Each switch is located where T crosses a threshold, T being accurate to the default
  // rel_tol 1e-6 (2e-5 on 20 degrees, 3e-5 min at the slopes here); over 100 switches the
  // cycle drifts by up to about 3e-3 min, and T by 2.5e-3. Rows that close to a switch may
  // show either heater state.
  double worst = 0;
  int transitions = 0, expected_transitions = 0;
  for (size_t r = 0; r < s.rows.size(); ++r) {
    const auto& row = s.rows[r];
    size_t k = 0;
    while (k + 1 < stretches.size() && stretches[k + 1].t0 <= row[0]) ++k;
    const Stretch& st = stretches[k];
    double exact = st.target + (st.T0 - st.target) * std::exp(-(row[0] - st.t0) / 30);
    worst = std::max(worst, std::abs(row[1] - exact));
    double to_switch =
        std::min(row[0] - st.t0, k + 1 < stretches.size() ? stretches[k + 1].t0 - row[0] : 1e9);
    if (to_switch > 5e-3) {
      EXPECT_EQ(row[2], st.target == 45 ? 40 : 0) << "t=" << row[0];
    }
    if (r > 0) {
      transitions += row[2] != s.rows[r - 1][2];
      expected_transitions += k != 0 && stretches[k].t0 > s.rows[r - 1][0];
    }
  }
  EXPECT_LT(worst, 2.5e-3);
  // Every stretch lasts more than the 0.5 min of the output grid: each switch shows in it.
  EXPECT_EQ(transitions, expected_transitions);
  EXPECT_GE(transitions, 100);
}

TEST(SwitchingExamples, GainScheduledLoopIsLinearAtEveryOperatingPoint) {
  // With the schedule cancelling the plant's gain, y' = -y + v, v = 2 e + z, z' = e, e = r - y:
  // x = [y, z] obeys x' = A x + b with A = [-3 1; -1 0]; from t0 = 0.5 (r = 2) it goes to the
  // equilibrium [2, 2] as x_eq + exp(A (t - t0)) (x0 - x_eq), with exp(A s) = (e^{l1 s}
  // (A - l2) - e^{l2 s} (A - l1)) / (l1 - l2) for the eigenvalues l = (-3 +- sqrt 5)/2.
  testing::ScopeData s = RunExample("gain_scheduled");
  ASSERT_FALSE(s.rows.empty());
  const double l1 = (-3 + std::sqrt(5.0)) / 2, l2 = (-3 - std::sqrt(5.0)) / 2;
  double worst = 0, y_at_half_way = 0;
  for (const auto& row : s.rows) {
    double t = row[0], y = 0;
    if (t >= 0.5) {
      double e1 = std::exp(l1 * (t - 0.5)), e2 = std::exp(l2 * (t - 0.5));
      // First row of exp(A s) applied to x0 - x_eq = [-2, -2].
      double m11 = (e1 * (-3 - l2) - e2 * (-3 - l1)) / (l1 - l2);
      double m12 = (e1 - e2) / (l1 - l2);
      y = 2 + m11 * -2 + m12 * -2;
    }
    worst = std::max(worst, std::abs(row[2] - y));
    if (std::abs(t - 2) < 1e-9) y_at_half_way = row[2];
  }
  EXPECT_LT(worst, 1e-5);  // default tolerances
  // The loop crosses the table's breakpoints (gain 0.5 to 4), where an unscheduled loop would
  // not be linear.
  EXPECT_GT(y_at_half_way, 1);
}

}  // namespace
}  // namespace wiresim
