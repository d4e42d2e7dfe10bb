// Zero crossings with the default settings (docs/user-guide.md, Accuracy):
// none stepped over, each located where the closed form puts it, and an input exactly on a
// threshold at the start counted as a crossing in the direction it leaves (blocks.md).
//
// The integrand sign(sin(w t + phi)) is piecewise constant, so the solver's error test never
// limits the step and integrates each piece exactly: the integral is exactly piecewise
// linear with its kinks at the located instants, and every error below comes from where a
// crossing was located (or whether it was found at all).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::RunResult;
using testing::RunYaml;
using testing::Scope;
using testing::ScopeData;

constexpr double kPi = 3.14159265358979323846;

// The zeros of sin(w t + phi) in (0, t_end), phi in [0, pi): t_k = (k pi - phi) / w.
std::vector<double> Corners(double w, double phi, double t_end) {
  std::vector<double> t;
  for (int k = 1;; ++k) {
    double tk = (k * kPi - phi) / w;
    if (tk >= t_end) return t;
    t.push_back(tk);
  }
}

// The integral of sign(sin(w s + phi)) over [0, t], phi in [0, pi): the signal starts
// positive (at phi = 0 it leaves zero upwards) and flips at every corner.
double TriangleIntegral(double w, double phi, double t) {
  double y = 0, from = 0, sign = 1;
  for (double tk : Corners(w, phi, t)) {
    y += sign * (tk - from);
    from = tk;
    sign = -sign;
  }
  return y + sign * (t - from);
}

std::string SignOfSine(double w, double phi, const std::string& settings) {
  return "wiresim: 1\nsimulation: {stop_time: 10, " + settings +
         "}\n"
         "blocks:\n"
         "  src: {type: Sine, frequency: " +
         std::to_string(w) + ", phase: " + std::to_string(phi) +
         "}\n"
         "  sgn: {type: Sign}\n"
         "  y: {type: Integrator}\n"
         "  scope: {type: Scope, inputs: [u, s, y]}\n"
         "connections:\n  - src -> sgn, scope.u\n  - sgn -> y, scope.s\n  - y -> scope.y\n";
}

double MaxErrorAgainst(const ScopeData& s, double w, double phi) {
  std::vector<double> t = s.Column("time"), y = s.Column("y");
  double worst = 0;
  for (size_t i = 0; i < t.size(); ++i)
    worst = std::max(worst, std::abs(y[i] - TriangleIntegral(w, phi, t[i])));
  return worst;
}

// Where the numerical integral has its kink near the corner tk: the lines of slope +-1
// through the last row before tk and the first row after it meet there.
double LocatedCorner(const ScopeData& s, double tk, double slope_before) {
  std::vector<double> t = s.Column("time"), y = s.Column("y");
  size_t b = 0;
  while (b < t.size() && t[b] <= tk) ++b;
  if (b == 0 || b == t.size()) return NAN;
  const size_t a = b - 1;
  return 0.5 * (t[a] + t[b]) + (y[b] - y[a]) / (2 * slope_before);
}

class SignOfSineTest : public ::testing::TestWithParam<double> {};

TEST_P(SignOfSineTest, EveryCornerFoundAndLocatedTo1e9WithDefaultSettings) {
  const double w = GetParam(), phi = 0.5;
  RunResult r = RunYaml(SignOfSine(w, phi, "rel_tol: 1e-10"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  const std::vector<double> corners = Corners(w, phi, 10);
  int located = 0;
  for (size_t k = 0; k < corners.size(); ++k) {
    const double slope_before = k % 2 == 0 ? 1 : -1;
    const double tk = LocatedCorner(s, corners[k], slope_before);
    EXPECT_NEAR(tk, corners[k], 1e-9) << "w=" << w << " corner " << k + 1;
    located += std::abs(tk - corners[k]) <= 1e-9;
  }
  EXPECT_EQ(located, static_cast<int>(corners.size())) << "w=" << w;
  EXPECT_LT(MaxErrorAgainst(s, w, phi), 1e-8) << "w=" << w;
  EXPECT_NEAR(s.Column("y").back(), TriangleIntegral(w, phi, 10), 1e-8) << "w=" << w;
  // No row shows the Sign disagreeing with its input.
  std::vector<double> u = s.Column("u"), sg = s.Column("s");
  for (size_t i = 0; i < u.size(); ++i)
    if (std::abs(u[i]) > 1e-6) {
      ASSERT_EQ(sg[i], u[i] > 0 ? 1 : -1) << "row " << i;
    }
}

// 3, 9, 31, 100 and 318 corners in 10 s.
INSTANTIATE_TEST_SUITE_P(Frequencies, SignOfSineTest, ::testing::Values(1, 3, 10, 31.4, 100));

TEST(CrossingTest, CornersOfSignOfSin2tAtRelTol1e8) {
  RunResult r = RunYaml(SignOfSine(2, 0, "rel_tol: 1e-8"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_LT(MaxErrorAgainst(Scope(r), 2, 0), 1e-9);
  EXPECT_GE(r.events, 6);  // the six corners kpi/2 < 10, each an event
}

// blocks.md: sin(2t) starts exactly on the Sign's threshold and leaves it upwards: the start
// counts as a rising crossing, so the first step integrates +1, not 0. The offset of one
// step's length that the old rule left (3.43e-4) is gone at every tolerance.
TEST(CrossingTest, IntegralOfSignStartingOnZeroIsTheTriangleWaveAtEveryTolerance) {
  for (double tol : {1e-8, 1e-10, 1e-12}) {
    char setting[32];
    std::snprintf(setting, sizeof setting, "rel_tol: %g", tol);
    RunResult r = RunYaml(SignOfSine(2, 0, setting));
    ASSERT_EQ(r.exit_status, 0) << r.error;
    const ScopeData& s = Scope(r);
    EXPECT_LT(MaxErrorAgainst(s, 2, 0), std::max(10 * tol, 1e-12)) << "rel_tol " << tol;
    EXPECT_EQ(s.Column("s").front(), 0) << "the threshold's value at the start instant";
  }
}

// sin(30 t) computed by a Fcn declares no time scale, and the integrand gives the solver no
// reason for short steps: the checks inside each step (max_step auto = 0.2 here, two zeros
// 0.105 apart fit in one step) find every crossing. Rows every 0.5 s, so the output times
// are not what finds them.
TEST(CrossingTest, FcnComputedSineWithNoTimeScaleIsCaughtInsideTheStep) {
  RunResult r = RunYaml(R"yaml(wiresim: 1
simulation: {stop_time: 10, output_interval: 0.5, rel_tol: 1e-10}
blocks:
  clock: {type: Clock}
  f: {type: Fcn, expr: "sin(30*u)"}
  sgn: {type: Sign}
  y: {type: Integrator}
  scope: {type: Scope, inputs: [y]}
connections:
  - clock -> f
  - f -> sgn
  - sgn -> y
  - y -> scope.y
)yaml");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_LT(MaxErrorAgainst(Scope(r), 30, 0), 1e-8);
  EXPECT_EQ(r.events, static_cast<long>(Corners(30, 0, 10).size()));
}

// The start rule in the other ZC blocks: an Abs whose input -sin(2t) starts at zero and
// leaves downwards gives |u| from the first step (its mode was +1, which gave -|u|); a
// Saturation whose input 0.5 + sin(2t) starts on its upper limit and leaves upwards is
// saturated from the first step (it was linear, giving u > upper).
TEST(CrossingTest, AbsAndSaturationStartingOnThresholdsFollowTheDirectionTheyLeave) {
  RunResult r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 3, rel_tol: 1e-10, abs_tol: 1e-12}
blocks:
  src: {type: Sine, frequency: 2, amplitude: -1}
  up: {type: Sine, frequency: 2, bias: 0.5}
  abs: {type: Abs}
  sat: {type: Saturation, upper: 0.5, lower: -0.5}
  ia: {type: Integrator}
  is: {type: Integrator}
  scope: {type: Scope, inputs: [abs, sat, ia, is]}
connections:
  - src -> abs
  - up -> sat
  - abs -> ia, scope.abs
  - sat -> is, scope.sat
  - ia -> scope.ia
  - is -> scope.is
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  std::vector<double> t = s.Column("time"), ia = s.Column("ia"), is = s.Column("is");
  for (size_t i = 0; i < t.size(); ++i) {
    // int_0^t |sin 2s| ds for t <= pi/2 is (1 - cos 2t)/2; then 1 + (1 - cos(2t - pi))/2.
    double abs_integral =
        t[i] <= kPi / 2 ? (1 - std::cos(2 * t[i])) / 2 : 1 + (1 - std::cos(2 * t[i] - kPi)) / 2;
    EXPECT_NEAR(ia[i], abs_integral, 1e-8) << "t=" << t[i];
    // 0.5 + sin 2t >= 0.5 on [0, pi/2]: saturated at 0.5 all along.
    if (t[i] <= kPi / 2) {
      EXPECT_NEAR(is[i], 0.5 * t[i], 1e-8) << "t=" << t[i];
    }
  }
}

}  // namespace
}  // namespace wiresim

namespace wiresim {
namespace {

// The start rule in the blocks with states or a stop: an Integrator starting on its upper
// limit with an input -sin t that leaves zero downwards is free from the start (it was held
// for the first step); a SlidingMode with s = sin 2t switches to -gain from the start; a Stop
// whose input sin t leaves zero upwards ends the run at the start.
TEST(CrossingTest, IntegratorLimitSlidingModeAndStopStartingOnThresholds) {
  RunResult r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 3, rel_tol: 1e-10, abs_tol: 1e-12}
blocks:
  down: {type: Sine, amplitude: -1}
  s: {type: Sine, frequency: 2}
  zero: {type: Constant, value: 0}
  x: {type: Integrator, upper: 0}
  free: {type: Integrator}
  smc: {type: SlidingMode, gain: 1}
  iu: {type: Integrator}
  scope: {type: Scope, inputs: [x, free, iu]}
connections:
  - down -> x, free
  - free -> scope.free
  - s -> smc.s
  - zero -> smc.ueq
  - smc -> iu
  - x -> scope.x
  - iu -> scope.iu
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  std::vector<double> t = s.Column("time"), x = s.Column("x"), iu = s.Column("iu");
  std::vector<double> free = s.Column("free");
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(x[i], std::cos(t[i]) - 1, 1e-8) << "t=" << t[i];
    // The same integration as an Integrator without limits, to the bit here (held for the
    // first step, CVODE's first tiny one, it was 8.7e-13 behind).
    EXPECT_NEAR(x[i], free[i], 1e-13) << "t=" << t[i];
    EXPECT_NEAR(iu[i], -TriangleIntegral(2, 0, t[i]), 1e-8) << "t=" << t[i];
  }
  RunResult stop = RunYaml(R"(wiresim: 1
blocks:
  s: {type: Sine}
  stop: {type: Stop}
  scope: {type: Scope, inputs: [s]}
connections:
  - s -> stop, scope.s
)");
  ASSERT_EQ(stop.exit_status, 0) << stop.error;
  EXPECT_EQ(stop.final_time, 0);
  EXPECT_EQ(Scope(stop).rows.size(), 1u);
}

}  // namespace
}  // namespace wiresim

namespace wiresim {
namespace {

// A PID (I = 1, upper 0) whose output starts on the limit with e = -sin t: I e leaves zero
// inwards, which releases the integrator; then the output leaves the limit downwards. Both
// crossings happen at the start, so the output is cos t - 1 from the first step on.
TEST(CrossingTest, PidStartingOnItsLimitIsReleasedAtTheStart) {
  RunResult r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 3, rel_tol: 1e-10, abs_tol: 1e-12}
blocks:
  e: {type: Sine, amplitude: -1}
  pid: {type: PID, P: 0, I: 1, upper: 0}
  free: {type: Integrator}
  scope: {type: Scope, inputs: [u, free]}
connections:
  - e -> pid, free
  - pid -> scope.u
  - free -> scope.free
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = Scope(r);
  std::vector<double> t = s.Column("time"), u = s.Column("u"), free = s.Column("free");
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(u[i], std::cos(t[i]) - 1, 1e-8) << "t=" << t[i];
    EXPECT_NEAR(u[i], free[i], 1e-13) << "t=" << t[i];
  }
}

}  // namespace
}  // namespace wiresim
