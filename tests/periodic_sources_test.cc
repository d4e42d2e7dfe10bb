// Tests of the periodic sources (blocks/periodic_sources.cc): PulseGenerator, SignalGenerator
// and Chirp against their closed forms. The discontinuous ones are also integrated: with every
// edge a time event the solver lands on, the integral of a piecewise-constant (or piecewise-
// linear) signal is exact up to rounding, whatever the tolerance; an edge stepped across, or
// hit late, shows as an error of the order of a step.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::RunResult;
using testing::RunYaml;
using testing::ScopeData;

constexpr double kPi = std::numbers::pi;

// `source` (a block entry) -> scope.y and -> an Integrator -> scope.integral, default settings.
RunResult RunSource(const std::string& source, double stop_time) {
  return RunYaml("wiresim: 1\nsimulation: {stop_time: " + std::to_string(stop_time) +
                 "}\nblocks:\n  src: " + source +
                 "\n  int: {type: Integrator}\n  scope: {type: Scope, inputs: [y, integral]}\n"
                 "connections:\n  - src -> scope.y, int\n  - int -> scope.integral\n");
}

// Pulse train: amplitude on [delay + k p, delay + k p + d p).
double Pulse(double t, double a, double p, double d, double delay) {
  if (t < delay) return 0;
  const double phase = std::fmod(t - delay, p);
  return phase < d * p ? a : 0;
}
double PulseIntegral(double t, double a, double p, double d, double delay) {
  if (t <= delay) return 0;
  const double periods = std::floor((t - delay) / p);
  const double phase = t - delay - periods * p;
  return a * (periods * d * p + std::min(phase, d * p));
}

TEST(PeriodicSourcesTest, PulseGeneratorLevelsAndExactIntegral) {
  const double a = 2, p = 0.7, d = 0.3, delay = 0.25;
  RunResult r =
      RunSource("{type: PulseGenerator, amplitude: 2, period: 0.7, duty: 0.3, delay: 0.25}", 10);
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = testing::Scope(r);
  std::vector<double> t = s.Column("time"), y = s.Column("y"), q = s.Column("integral");
  ASSERT_EQ(t.size(), 1001u);
  for (size_t i = 0; i < t.size(); ++i) {
    // Rows within 1e-9 s of an edge are left out: which level they show is a matter of the
    // last bit of the grid time.
    const double phase = std::fmod(t[i] - delay, p);
    if (std::abs(phase) < 1e-9 || std::abs(phase - d * p) < 1e-9 || std::abs(phase - p) < 1e-9)
      continue;
    EXPECT_EQ(y[i], Pulse(t[i], a, p, d, delay)) << "t = " << t[i];
    EXPECT_NEAR(q[i], PulseIntegral(t[i], a, p, d, delay), 1e-9) << "t = " << t[i];
  }
}

TEST(PeriodicSourcesTest, PulseGeneratorZeroAndFullDuty) {
  RunResult off = RunSource("{type: PulseGenerator, duty: 0}", 3);
  RunResult on = RunSource("{type: PulseGenerator, duty: 1, amplitude: 3}", 3);
  ASSERT_EQ(off.exit_status, 0) << off.error;
  ASSERT_EQ(on.exit_status, 0) << on.error;
  for (double y : testing::Scope(off).Column("y")) EXPECT_EQ(y, 0);
  for (double y : testing::Scope(on).Column("y")) EXPECT_EQ(y, 3);
  EXPECT_NEAR(testing::Scope(on).Column("integral").back(), 9, 1e-9);
}

TEST(PeriodicSourcesTest, PulseGeneratorRejectsBadParameters) {
  const std::string head = "wiresim: 1\nblocks:\n  p: ";
  const std::string tail = "\n  t: {type: Terminator}\nconnections:\n  - p -> t\n";
  EXPECT_NE(testing::CompileError(head + "{type: PulseGenerator, period: 0}" + tail).find("period"),
            std::string::npos);
  EXPECT_NE(testing::CompileError(head + "{type: PulseGenerator, duty: 1.5}" + tail).find("duty"),
            std::string::npos);
  EXPECT_NE(testing::CompileError(head + "{type: PulseGenerator, delay: -1}" + tail).find("delay"),
            std::string::npos);
}

// Square wave of amplitude a, angular frequency w: +a from each rising zero of sin(w t).
double SquareIntegral(double t, double a, double w) {
  const double half = kPi / w;
  const double k = std::floor(t / half);
  const double rest = t - k * half;
  // Whole half periods cancel in pairs; an odd one leaves a * half.
  const double whole = std::fmod(k, 2) == 1 ? a * half : 0;
  return whole + (std::fmod(k, 2) == 0 ? a * rest : -a * rest);
}

TEST(PeriodicSourcesTest, SquareWaveIntegralIsTheTriangleWave) {
  const double a = 1.5, w = 3;
  RunResult r =
      RunSource("{type: SignalGenerator, waveform: square, amplitude: 1.5, frequency: 3}", 10);
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = testing::Scope(r);
  std::vector<double> t = s.Column("time"), y = s.Column("y"), q = s.Column("integral");
  for (size_t i = 0; i < t.size(); ++i) {
    const double sn = std::sin(w * t[i]);
    if (std::abs(sn) > 1e-9) {
      EXPECT_EQ(y[i], sn > 0 ? a : -a) << "t = " << t[i];
    }
    EXPECT_NEAR(q[i], SquareIntegral(t[i], a, w), 1e-9) << "t = " << t[i];
  }
}

TEST(PeriodicSourcesTest, SawtoothValuesAndIntegral) {
  const double a = 2, w = 5, period = 2 * kPi / w;
  RunResult r =
      RunSource("{type: SignalGenerator, waveform: sawtooth, amplitude: 2, frequency: 5}", 10);
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = testing::Scope(r);
  std::vector<double> t = s.Column("time"), y = s.Column("y"), q = s.Column("integral");
  for (size_t i = 0; i < t.size(); ++i) {
    const double frac = t[i] / period - std::floor(t[i] / period);
    if (frac < 1e-9 || frac > 1 - 1e-9) continue;  // on a drop
    EXPECT_NEAR(y[i], a * (2 * frac - 1), 1e-12) << "t = " << t[i];
    // Each whole tooth integrates to 0; the current one to a (frac^2 - frac) period. The teeth
    // are linear, so the integral is quadratic: BDF's low-order steps after each drop leave
    // errors of the order of the tolerances (rel_tol 1e-6 on values up to 1.3, accumulating
    // over the teeth), where one missed or late edge would leave about 1e-2.
    EXPECT_NEAR(q[i], a * (frac * frac - frac) * period, 1e-6) << "t = " << t[i];
  }
}

TEST(PeriodicSourcesTest, SineWaveformAndChirpFollowTheirFormulas) {
  RunResult r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 20}
blocks:
  sine: {type: SignalGenerator, amplitude: 0.5, frequency: 7}
  chirp: {type: Chirp, initial_frequency: 0.2, target_time: 10, target_frequency: 1.5}
  scope: {type: Scope, inputs: [sine, chirp]}
connections:
  - sine -> scope.sine
  - chirp -> scope.chirp
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = testing::Scope(r);
  std::vector<double> t = s.Column("time"), sine = s.Column("sine"), chirp = s.Column("chirp");
  ASSERT_EQ(t.size(), 2001u);
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(sine[i], 0.5 * std::sin(7 * t[i]), 1e-15);
    const double phase = 2 * kPi * (0.2 + (1.5 - 0.2) * t[i] / 20) * t[i];
    EXPECT_NEAR(chirp[i], std::sin(phase), 1e-12) << "t = " << t[i];
  }
}

TEST(PeriodicSourcesTest, SineWaveformBoundsTheStep) {
  // A fast sine integrated, against (1 - cos(w t)) / w (amplitude 5e-3; the tolerance 2e-5 is
  // the drift that abs_tol 1e-8 per step allows over 5 s), and the step count showing the bound
  // (a quarter period) in force.
  RunResult r = RunSource("{type: SignalGenerator, frequency: 200}", 5);
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = testing::Scope(r);
  std::vector<double> t = s.Column("time"), q = s.Column("integral");
  for (size_t i = 0; i < t.size(); ++i)
    EXPECT_NEAR(q[i], (1 - std::cos(200 * t[i])) / 200, 2e-5) << "t = " << t[i];
  EXPECT_GE(r.steps, static_cast<long>(5 / (2 * kPi / 200 / 4)));
}

TEST(PeriodicSourcesTest, SignalGeneratorRejectsBadParameters) {
  const std::string head = "wiresim: 1\nblocks:\n  p: ";
  const std::string tail = "\n  t: {type: Terminator}\nconnections:\n  - p -> t\n";
  EXPECT_NE(testing::CompileError(head + "{type: SignalGenerator, waveform: triangle}" + tail)
                .find("'triangle' is not one of 'sine', 'square', 'sawtooth'"),
            std::string::npos);
  EXPECT_NE(
      testing::CompileError(head + "{type: SignalGenerator, waveform: square, frequency: 0}" + tail)
          .find("frequency"),
      std::string::npos);
  EXPECT_NE(
      testing::CompileError(head + "{type: Chirp, target_time: 0}" + tail).find("target_time"),
      std::string::npos);
}

}  // namespace
}  // namespace wiresim
