// Tests of blocks/nonlinear.cc and blocks/nonlinear_memory.cc: DeadZone, Quantizer,
// RateLimiter, Backlash. Direct calls through the block harness; diagrams against closed forms
// (piecewise, with switching instants found by bisection on the closed form where they are not
// known in closed form), with the default simulation settings.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "tests/block_harness.h"
#include "tests/switching_util.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

using namespace testing;  // the block-test helpers: harness, runs, switching references
using V = std::vector<double>;

// ---- DeadZone ----

TEST(DeadZoneTest, RegionsDirect) {
  BlockHarness h("DeadZone", "start: -1, end: 2");
  h.SetInputWidths({5});
  ASSERT_EQ(h.block().num_zero_crossings(), 10);
  h.SetInput(0, {-3, -1, 0, 2, 5});
  h.Start(0);
  EXPECT_EQ(h.Output(), (V{-2, 0, 0, 0, 3}));
  h.SetInput(0, {-3, -1, 0, 2.5, 5});
  h.Minor();  // element 4 is still in the zone's mode: 0 until a major step or a crossing
  EXPECT_EQ(h.Output()[3], 0);
  h.Major();
  EXPECT_EQ(h.Output()[3], 0.5);
  EXPECT_NE(BlockHarness::BuildError("DeadZone", "start: 1, end: 0"), "");
}

TEST(DeadZoneTest, IntegralOfTheDeadZoneOfASine) {
  // dz(sin t) with [-0.5, 0.5]: sin t - 0.5 where sin t > 0.5, sin t + 0.5 where sin t < -0.5.
  // Its integral has the antiderivative -cos t -+ 0.5 t on those pieces; tolerance 3e-4, the
  // global error CVODE accumulates on a smooth integrand over 10 s with the default
  // tolerances (the integral of a bare sine is off by 3.3e-5 already); the output itself is
  // exact to rounding, and TheEdgeIsLocated checks the instants.
  RunResult r = RunYaml(Diagram(R"(  sine: {type: Sine}
  dz: {type: DeadZone}
  int: {type: Integrator}
  scope: {type: Scope, inputs: [y, F]}
)",
                                "  - sine -> dz\n  - dz -> int, scope.y\n  - int -> scope.F\n"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  std::vector<double> kinks = SineCrossings(0.5, 10);
  for (double t : SineCrossings(-0.5, 10)) kinks.push_back(t);
  std::sort(kinks.begin(), kinks.end());
  auto exact = [&](double t) {
    double sum = 0, from = 0;
    std::vector<double> ends = kinks;
    ends.push_back(t);
    for (double to : ends) {
      to = std::min(to, t);
      if (to <= from) continue;
      double s = std::sin(0.5 * (from + to));
      double shift = s > 0.5 ? -0.5 : (s < -0.5 ? 0.5 : 0);
      if (shift != 0) sum += (-std::cos(to) + shift * to) - (-std::cos(from) + shift * from);
      from = to;
    }
    return sum;
  };
  for (const auto& row : Scope(r).rows) {
    double s = std::sin(row[0]);
    EXPECT_NEAR(row[1], s > 0.5 ? s - 0.5 : (s < -0.5 ? s + 0.5 : 0), 1e-12) << row[0];
    EXPECT_NEAR(row[2], exact(row[0]), 3e-4) << "t=" << row[0];
  }
}

TEST(DeadZoneTest, TheEdgeIsLocated) {
  // A Stop on dz(sin t): the zone's output is exactly 0 until the located crossing of the edge
  // at t = asin(0.5) = pi/6, where the mode changes and the output becomes positive, which
  // stops the run at that instant. Tolerance 1e-9 s.
  RunResult r = RunYaml(Diagram(R"(  sine: {type: Sine}
  dz: {type: DeadZone}
  stop: {type: Stop}
)",
                                "  - sine -> dz\n  - dz -> stop\n"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  EXPECT_NEAR(r.final_time, kPi / 6, 1e-9);
}

// ---- Quantizer ----

TEST(QuantizerTest, HalvesAwayFromZeroDirect) {
  BlockHarness h("Quantizer", "interval: 0.5");
  h.SetInputWidths({6});
  h.SetInput(0, {0.25, -0.25, 0.74, 0.75, -0.75, 0.1});
  h.Start(0);
  EXPECT_EQ(h.Output(), (V{0.5, -0.5, 0.5, 1.0, -1.0, 0}));
  // The ZC functions are the boundaries of each element's level.
  std::vector<double> g = h.ZeroCrossings();
  EXPECT_DOUBLE_EQ(g[10], 0.1 - 0.25);
  EXPECT_DOUBLE_EQ(g[11], 0.1 + 0.25);
  std::string err = BlockHarness::BuildError("Quantizer", "interval: 0");
  EXPECT_TRUE(Contains(err, "parameter 'interval': must be finite and positive")) << err;
}

TEST(QuantizerTest, SwitchingInstantsOfASine) {
  // 0.5 round(4 sin t): levels switch where sin t = (k + 1/2)/4. Integrated, the output is
  // exact but for the switches: 1e-9 s each, of height 0.5.
  RunResult r = RunYaml(Diagram(R"(  sine: {type: Sine, amplitude: 2}
  q: {type: Quantizer}
  int: {type: Integrator}
  scope: {type: Scope, inputs: [y, F]}
)",
                                "  - sine -> q\n  - q -> int, scope.y\n  - int -> scope.F\n"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  std::vector<double> switches;
  for (int k = -4; k < 4; ++k)
    for (double t : SineCrossings((k + 0.5) / 4, 10)) switches.push_back(t);
  auto level = [](double m) { return 0.5 * std::round(4 * std::sin(m)); };
  const double tolerance = 0.5e-9 * static_cast<double>(switches.size());
  for (const auto& row : Scope(r).rows)
    EXPECT_NEAR(row[2], PiecewiseIntegral(level, switches, row[0]), tolerance) << row[0];
}

// A CLI run of `diagram` with --events: the rows of events.csv and the Scope's CSV.
struct EventRun {
  struct Row {
    double t;
    std::string event, detail;
  };
  std::vector<Row> rows;
  ScopeData scope;
  // The instants of the located zero crossings.
  std::vector<double> CrossingInstants() const {
    std::vector<double> t;
    for (const Row& r : rows)
      if (r.event == "zero_crossing") t.push_back(r.t);
    return t;
  }
  // The instants of the extremes that Backlash "release" rows report ("extreme U at t=T").
  std::vector<double> ReleaseInstants() const {
    std::vector<double> t;
    for (const Row& r : rows) {
      const size_t at = r.detail.find(" at t=");
      if (r.event == "release" && at != std::string::npos)
        t.push_back(std::stod(r.detail.substr(at + 6)));
    }
    return t;
  }
};

EventRun RunWithEvents(const std::string& diagram) {
  const std::string dir = TempDir();
  std::ofstream(dir + "/diagram.yaml") << diagram;
  CliResult r = RunCli("run diagram.yaml -o out --events", dir);
  EXPECT_EQ(r.exit_status, 0) << r.err;
  EventRun run;
  std::ifstream in(dir + "/out/events.csv");
  std::string line;
  std::getline(in, line);  // time,block,event,detail
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    size_t from = 0;
    for (int k = 0; k < 3; ++k) {
      const size_t comma = line.find(',', from);
      f.push_back(line.substr(from, comma - from));
      from = comma == std::string::npos ? line.size() : comma + 1;
    }
    run.rows.push_back({std::stod(f[0]), f[2], line.substr(from)});
  }
  run.scope = ReadCsv(dir + "/out/scope.csv");
  return run;
}

// ---- RateLimiter ----

// The exact output of a RateLimiter on u = sin t from y(0) = 0: tracking, y' = (u - y)/tau has
// the closed form y = p(t) + (y0 - p(t0)) exp(-(t - t0)/tau), p = (sin t - tau cos t)/(1 +
// tau^2); at a limit r, y = y0 + r (t - t0). The instants where the mode changes are found by
// bisection on these closed forms (to 1e-14 s), so the reference is exact to rounding.
class RateLimiterReference {
 public:
  RateLimiterReference(double rising, double falling, double tau, double t_end)
      : rising_(rising), falling_(falling), tau_(tau) {
    Segment seg{0, 0, 0};
    while (seg.t0 < t_end) {
      segments_.push_back(seg);
      double t1 = NextSwitch(seg, t_end);
      if (t1 >= t_end) break;
      seg = {t1, Y(seg, t1), ModeAfter(seg, t1)};
    }
  }
  double operator()(double t) const {
    size_t k = 0;
    while (k + 1 < segments_.size() && segments_[k + 1].t0 <= t) ++k;
    return Y(segments_[k], t);
  }
  size_t switches() const { return segments_.size() - 1; }
  // The instants where the mode changes.
  std::vector<double> SwitchTimes() const {
    std::vector<double> t;
    for (size_t k = 1; k < segments_.size(); ++k) t.push_back(segments_[k].t0);
    return t;
  }

 private:
  struct Segment {
    double t0, y0;
    int mode;  // +1 rising limit, -1 falling limit, 0 tracking
  };
  double P(double t) const { return (std::sin(t) - tau_ * std::cos(t)) / (1 + tau_ * tau_); }
  double Y(const Segment& s, double t) const {
    if (s.mode > 0) return s.y0 + rising_ * (t - s.t0);
    if (s.mode < 0) return s.y0 + falling_ * (t - s.t0);
    return P(t) + (s.y0 - P(s.t0)) * std::exp(-(t - s.t0) / tau_);
  }
  double Slope(const Segment& s, double t) const { return (std::sin(t) - Y(s, t)) / tau_; }
  // Positive while the segment's mode holds.
  double Margin(const Segment& s, double t) const {
    double x = Slope(s, t);
    if (s.mode > 0) return x - rising_;
    if (s.mode < 0) return falling_ - x;
    return std::min(rising_ - x, x - falling_);
  }
  int ModeAfter(const Segment& s, double t) const {
    if (s.mode != 0) return 0;
    return Slope(s, t) > 0.5 * (rising_ + falling_) ? 1 : -1;
  }
  double NextSwitch(const Segment& s, double t_end) const {
    const double h = 1e-3;
    double a = s.t0 + 1e-12;
    for (double b = a + h; a < t_end; a = b, b += h) {
      if (Margin(s, b) > 0) continue;
      for (int i = 0; i < 200 && b - a > 1e-14; ++i) {
        double m = 0.5 * (a + b);
        (Margin(s, m) > 0 ? a : b) = m;
      }
      return b;
    }
    return t_end;
  }

  double rising_, falling_, tau_;
  std::vector<Segment> segments_;
};

TEST(RateLimiterTest, ModesAndDerivativesDirect) {
  BlockHarness h("RateLimiter", "rising: 2, falling: -1, time_constant: 0.5, initial: 1");
  h.SetInputWidths({1});
  EXPECT_FALSE(h.block().inputs()[0].direct_feedthrough);
  ASSERT_EQ(h.block().num_zero_crossings(), 2);
  h.SetInput(0, {1.5});
  h.Start(0);
  EXPECT_EQ(h.state(), (V{1}));
  EXPECT_EQ(h.Derivatives(), (V{1}));  // (1.5 - 1)/0.5, within the limits
  h.SetInput(0, {5});
  EXPECT_EQ(h.Derivatives(), (V{8}));  // mode frozen: tracking until a major step
  EXPECT_EQ(h.ZeroCrossings(), (V{8 - 2, 8 + 1}));
  h.Major();
  EXPECT_EQ(h.Derivatives(), (V{2}));  // at the rising limit
  h.SetInput(0, {-5});
  h.Major();
  EXPECT_EQ(h.Derivatives(), (V{-1}));
}

TEST(RateLimiterTest, SineAgainstThePiecewiseClosedForm) {
  RunResult r = RunYaml(Diagram(R"(  sine: {type: Sine}
  rl: {type: RateLimiter, rising: 0.5, falling: -0.7, time_constant: 0.2}
  scope: {type: Scope, inputs: [y]}
)",
                                "  - sine -> rl\n  - rl -> scope.y\n"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  RateLimiterReference exact(0.5, -0.7, 0.2, 10);
  ASSERT_GE(exact.switches(), 5u);
  double worst = 0;
  for (const auto& row : Scope(r).rows) worst = std::max(worst, std::abs(row[1] - exact(row[0])));
  // The default rel_tol 1e-6 and abs_tol 1e-8 on values below 1.
  EXPECT_LT(worst, 1e-5);
  EXPECT_GE(r.events, static_cast<long>(exact.switches()));
}

TEST(RateLimiterTest, SwitchingInstantsAgainstTheBisectedClosedForm) {
  // The located instants (events.csv) where a slope limit engages or lets go, against the
  // instants bisected on the closed forms. The instants are as good as the integrated y they
  // depend on (an error dy moves one by dy / |u' - y'|): with the default tolerances they are
  // measured within 5.5e-6 s, at rel_tol 1e-10 within 3.1e-9 s; the bound follows the tolerance.
  RateLimiterReference exact(0.5, -0.7, 0.2, 10);
  const std::vector<double> want = exact.SwitchTimes();
  ASSERT_EQ(want.size(), 7u);
  for (const auto& [settings, tolerance] :
       {std::pair<std::string, double>{"stop_time: 10", 2e-5},
        {"stop_time: 10, rel_tol: 1e-10, abs_tol: 1e-12", 1e-8}}) {
    SCOPED_TRACE(settings);
    EventRun e = RunWithEvents(Diagram(R"(  sine: {type: Sine}
  rl: {type: RateLimiter, rising: 0.5, falling: -0.7, time_constant: 0.2}
  scope: {type: Scope, inputs: [y]}
)",
                                       "  - sine -> rl\n  - rl -> scope.y\n", settings));
    const std::vector<double> got = e.CrossingInstants();
    ASSERT_EQ(got.size(), want.size());
    for (size_t k = 0; k < want.size(); ++k) EXPECT_NEAR(got[k], want[k], tolerance) << k;
    // And the output between them, against the closed form of each piece.
    double worst = 0;
    for (const auto& row : e.scope.rows) worst = std::max(worst, std::abs(row[1] - exact(row[0])));
    EXPECT_LT(worst, 100 * tolerance);
  }
}

TEST(RateLimiterTest, StepWithTheDefaultTimeConstant) {
  // A unit step at t = 1 through rising 0.5: y = 0.5 (t - 1) until (1 - y)/tau = 0.5, i.e.
  // y = 1 - 5e-4 at t1 = 1 + (1 - 5e-4)/0.5; then y = 1 - 5e-4 exp(-(t - t1)/1e-3).
  RunResult r = RunYaml(Diagram(R"(  step: {type: Step}
  rl: {type: RateLimiter, rising: 0.5}
  scope: {type: Scope, inputs: [y]}
)",
                                "  - step -> rl\n  - rl -> scope.y\n", "stop_time: 5"));
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const double t1 = 1 + (1 - 5e-4) / 0.5;
  for (const auto& row : Scope(r).rows) {
    double t = row[0];
    double y = t < 1 ? 0 : (t < t1 ? 0.5 * (t - 1) : 1 - 5e-4 * std::exp(-(t - t1) / 1e-3));
    EXPECT_NEAR(row[1], y, 1e-6) << "t=" << t;
  }
}

TEST(RateLimiterTest, ImpossibleLimitsAreLocatedErrors) {
  std::string err = BlockHarness::BuildError("RateLimiter", "rising: -1");
  EXPECT_TRUE(Contains(err, "test.yaml:3:")) << err;
  EXPECT_TRUE(Contains(err, "parameter 'rising': must be positive")) << err;
  err = BlockHarness::BuildError("RateLimiter", "falling: 0.5");
  EXPECT_TRUE(Contains(err, "parameter 'falling': must be negative")) << err;
  err = BlockHarness::BuildError("RateLimiter", "time_constant: 0");
  EXPECT_TRUE(Contains(err, "parameter 'time_constant'")) << err;
}

// ---- Backlash ----

TEST(BacklashTest, EngageDriveAndReleaseAtTheExtremeDirect) {
  // u = 1 - (t - 1)^2 sampled at major steps: engages at 0.5 (u > 0 + 1/2), is driven up,
  // and the release located at 1.2 holds the output at the parabola's top (1) minus 1/2.
  BlockHarness h("Backlash", "deadband: 1");
  h.SetInputWidths({1});
  ASSERT_EQ(h.block().num_zero_crossings(), 2);
  auto u = [](double t) { return 1 - (t - 1) * (t - 1); };
  h.SetInput(0, {u(0)});
  h.Start(0);
  EXPECT_EQ(h.OutputScalar(), 0);
  for (double t : {0.5, 0.8, 1.1}) {
    h.SetTime(t);
    h.SetInput(0, {u(t)});
    h.Major();
    EXPECT_DOUBLE_EQ(h.OutputScalar(), u(t) - 0.5) << t;
  }
  h.SetTime(1.2);
  h.SetInput(0, {u(1.2)});
  // The ZC function is the input's slope from its samples (here the major steps' inputs):
  // the cubic through the parabola's samples is the parabola, whose slope at 1.2 is -0.4.
  EXPECT_NEAR(h.ZeroCrossings()[0], -0.4, 1e-12);
  h.Cross({-1, 0});
  EXPECT_NEAR(h.OutputScalar(), 0.5, 1e-14);  // the parabola's top (1) minus 1/2
}

// Backlash of sin t from 0, deadband 1: 0 until sin t = 1/2, then driven up to the top (1/2),
// held until the input is 1 below it (t = pi), driven down to -1/2, and so on.
double BacklashOfSine(double t) {
  if (t < kPi / 6) return 0;
  if (t < kPi / 2) return std::sin(t) - 0.5;
  double phase = std::fmod(t - kPi / 2, 2 * kPi);
  if (phase < kPi / 2) return 0.5;
  if (phase < kPi) return std::sin(t) + 0.5;
  if (phase < 1.5 * kPi) return -0.5;
  return std::sin(t) - 0.5;
}

TEST(BacklashTest, SineFromASourceAgainstTheClosedForm) {
  // u = sin t: engaged at pi/6 (sin t = 1/2), released at each extreme pi/2 + k pi, engaged
  // again where the input is a deadband past the held value (pi, 2 pi, 3 pi). The release is
  // located as the zero of the input's slope taken from its samples inside the solver's steps,
  // and the extreme from the polynomial through the samples around it.
  EventRun e = RunWithEvents(Diagram(R"(  x: {type: Sine}
  bl: {type: Backlash}
  scope: {type: Scope, inputs: [y]}
)",
                                     "  - x -> bl\n  - bl -> scope.y\n"));
  const std::vector<double> releases = e.ReleaseInstants();
  ASSERT_EQ(releases.size(), 3u);
  for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(releases[k], kPi / 2 + k * kPi, 1e-9) << k;
  // Engagements: pi/6, then pi, 2 pi, 3 pi (the other crossings are the releases' own).
  std::vector<double> engaged;
  for (double t : e.CrossingInstants())
    if (std::abs(std::remainder(t, kPi)) < 1e-3 || std::abs(t - kPi / 6) < 1e-3)
      engaged.push_back(t);
  ASSERT_EQ(engaged.size(), 4u);
  EXPECT_NEAR(engaged[0], kPi / 6, 1e-9);
  for (size_t k = 1; k < 4; ++k) EXPECT_NEAR(engaged[k], k * kPi, 1e-9) << k;
  // The output everywhere, the held values included (measured: 0 difference on the grid).
  double worst = 0;
  for (const auto& row : e.scope.rows)
    worst = std::max(worst, std::abs(row[1] - BacklashOfSine(row[0])));
  EXPECT_LT(worst, 1e-9);
}

TEST(BacklashTest, SineFromAnOscillatorToTheSolversAccuracy) {
  // x'' = -x from x'(0) = 1: the input is integrated (global error about 2e-5 by t = 10 at the
  // default tolerances), so releases and held values are as good as the input: 1e-4.
  EventRun e = RunWithEvents(Diagram(R"(  v: {type: Integrator, initial: 1}
  x: {type: Integrator}
  neg: {type: Gain, gain: -1}
  bl: {type: Backlash}
  scope: {type: Scope, inputs: [y]}
)",
                                     "  - v -> x\n  - x -> neg\n  - neg -> v\n"
                                     "  - x -> bl\n  - bl -> scope.y\n"));
  const std::vector<double> releases = e.ReleaseInstants();
  ASSERT_EQ(releases.size(), 3u);
  for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(releases[k], kPi / 2 + k * kPi, 1e-4) << k;
  double worst = 0;
  for (const auto& row : e.scope.rows)
    worst = std::max(worst, std::abs(row[1] - BacklashOfSine(row[0])));
  EXPECT_LT(worst, 1e-4);
}

TEST(BacklashTest, WithoutZeroCrossingsThePlayOperatorAtMajorSteps) {
  BlockHarness h("Backlash", "deadband: 2, initial: 0.5, zero_crossing: false");
  h.SetInputWidths({1});
  EXPECT_EQ(h.block().num_zero_crossings(), 0);
  h.SetInput(0, {0});
  h.Start(0);
  EXPECT_EQ(h.OutputScalar(), 0.5);
  h.SetInput(0, {3});
  h.Major();
  EXPECT_EQ(h.OutputScalar(), 2);
  h.SetInput(0, {2});
  h.Major();
  EXPECT_EQ(h.OutputScalar(), 2);  // held within the play
  EXPECT_NE(BlockHarness::BuildError("Backlash", "deadband: -1"), "");
}

}  // namespace
}  // namespace wiresim
