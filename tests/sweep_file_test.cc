// The sweep file: located errors, the run table, the draws bit for bit, the metrics.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/diagnostics.h"
#include "engine/sweep_file.h"
#include "engine/sweep_metrics.h"
#include "engine/sweep_table.h"
#include "engine/value.h"

namespace wiresim {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseSweepText(text, "s.yaml");
  } catch (const DiagramError& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kHead = "wiresim_sweep: 1\ndiagram: d.yaml\n";

TEST(SweepFile, ErrorsAreLocatedInTheSweepFile) {
  EXPECT_EQ(ErrorOf(std::string(kHead) + "grdi: {a: [1]}\n"),
            "s.yaml:3:1: error: unknown key 'grdi' in the sweep file (known: wiresim_sweep, "
            "diagram, description, simulation, set, grid, random, metrics, keep)");
  EXPECT_EQ(ErrorOf(std::string(kHead) + "set: {a: 1}\ngrid:\n  b: [1, 2]\n  a: [3]\n"),
            "s.yaml:6:3: error: 'a' is given twice (first in set at line 3)");
  EXPECT_EQ(ErrorOf(std::string(kHead) + "grid:\n  a: {from: 0, to: 1, count: 0}\n"),
            "s.yaml:4:30: error: grid 'a': 'count' must be a whole number from 1 to 10000000, "
            "not '0'");
  EXPECT_EQ(ErrorOf(std::string(kHead) + "random: {runs: 2, draw: {m: {uniform: [2, 1]}}}\n"),
            "s.yaml:3:39: error: draw 'm': uniform [a, b] needs a <= b");
  EXPECT_EQ(ErrorOf(std::string(kHead) + "metrics:\n  e: finl(scope.x)\n"),
            "s.yaml:4:6: error: metric 'e': unknown function 'finl' (known: final, initial, min, "
            "max, max_abs, mean, rms, integral, integral_abs, integral_square, at, "
            "settling_time, crossing_time)");
  EXPECT_EQ(ErrorOf(std::string(kHead) + "metrics:\n  e: settling_time(scope.x, 1)\n"),
            "s.yaml:4:6: error: metric 'e': settling_time takes 3 arguments, not 2");
  EXPECT_EQ(ErrorOf(std::string(kHead) + "metrics:\n  e: final(x)\n"),
            "s.yaml:4:6: error: metric 'e': 'x' is not SCOPE.COLUMN or SCOPE.COLUMN[k] (k from 1)");
  EXPECT_EQ(ErrorOf("wiresim_sweep: 2\ndiagram: d.yaml\n"),
            "s.yaml:1:16: error: unsupported sweep format version '2' (this wiresim reads "
            "version 1)");
  EXPECT_EQ(ErrorOf(std::string(kHead) + "keep: some\n"),
            "s.yaml:3:7: error: 'keep' must be none, failed or all, not 'some'");
  EXPECT_EQ(ErrorOf(std::string(kHead) + "grid: {a: []}\n"),
            "s.yaml:3:11: error: grid 'a' has no values");
}

TEST(SweepFile, RunTableIsTheGridInOrderLastNameFastestThenTheDraws) {
  SweepFile s = ParseSweepText(std::string(kHead) +
                                   "grid:\n  a: [1, 2, 3]\n  b.c: [x, [1, 2]]\n"
                                   "random: {runs: 2, seed: 5}\n",
                               "s.yaml");
  ASSERT_EQ(s.total_runs(), 12);
  // Run 7: grid point 3 = (a index 1, b index 1), draw 1.
  RunPoint p = MakeRunPoint(s, 7);
  EXPECT_EQ(p.grid_point, 3);
  EXPECT_EQ(p.draw, 1);
  EXPECT_EQ(DryRunLine(s, p), "7 a=2 b.c=[1, 2]");
  EXPECT_EQ(DryRunLine(s, MakeRunPoint(s, 0)), "0 a=1 b.c=x");
  EXPECT_EQ(DryRunLine(s, MakeRunPoint(s, 11)), "11 a=3 b.c=[1, 2]");
  EXPECT_EQ(ValueField(*p.grid_values[1]), "\"[1, 2]\"");
}

TEST(SweepFile, LinspaceIsFromPlusStepTimesK) {
  SweepFile s =
      ParseSweepText(std::string(kHead) + "grid: {d: {from: 0, to: 0.1, count: 11}}\n", "s.yaml");
  ASSERT_EQ(s.total_runs(), 11);
  for (long k = 0; k < 11; ++k) {
    RunPoint p = MakeRunPoint(s, k);
    EXPECT_EQ(p.grid_values[0]->scalar(), FormatDouble(0 + (0.1 - 0) * k / 10.0));
  }
  EXPECT_EQ(MakeRunPoint(s, 3).grid_values[0]->scalar(), "0.030000000000000006");
}

TEST(SweepFile, DrawsAreBitExact) {
  // Expected values from an independent mt19937_64 (a Python transcription of the reference
  // algorithm, checked against the standard's 10000th output), seeds 7, 8, 9 for runs 0, 1, 2.
  SweepFile s = ParseSweepText(std::string(kHead) +
                                   "random:\n  runs: 3\n  seed: 7\n  draw:\n"
                                   "    Mp: {uniform: [0.9, 1.36]}\n"
                                   "    noise_seed: {integer: [0, 1000000]}\n"
                                   "    l: {normal: [0.07, 0.005]}\n",
                               "s.yaml");
  const double expected[3][3] = {{1.2470172399103148, 949302, 0.07194451617352679},
                                 {1.1227049459142557, 917607, 0.07634882424567337},
                                 {1.1385187868683169, 499607, 0.07478783755753954}};
  for (long run = 0; run < 3; ++run) {
    RunPoint p = MakeRunPoint(s, run);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(p.drawn[k], expected[run][k]) << run << " " << k;
  }
  // The first output of mt19937_64 seeded 5489 is 14514284786278117030 (its default seed).
  std::mt19937_64 gen(5489);
  EXPECT_EQ(UniformDraw(gen), static_cast<double>(14514284786278117030ull >> 11) * 0x1.0p-53);
}

TEST(SweepMetrics, ClosedFormsOnALineAndAParabola) {
  std::vector<double> t, y, sq;
  for (int i = 0; i <= 10; ++i) {
    t.push_back(i * 0.1);
    y.push_back(2 * i * 0.1 - 0.5);  // y = 2t - 0.5
  }
  auto m = [&](MetricFunction f, std::vector<double> args = {}) {
    return ComputeMetric(f, t, y, args);
  };
  EXPECT_DOUBLE_EQ(*m(MetricFunction::kFinal), 1.5);
  EXPECT_DOUBLE_EQ(*m(MetricFunction::kInitial), -0.5);
  EXPECT_DOUBLE_EQ(*m(MetricFunction::kMin), -0.5);
  EXPECT_DOUBLE_EQ(*m(MetricFunction::kMaxAbs), 1.5);
  EXPECT_NEAR(*m(MetricFunction::kMean), 0.5, 1e-15);
  EXPECT_NEAR(*m(MetricFunction::kIntegral), 0.5, 1e-15);  // exact for a line
  // |2t - 0.5| over [0, 1] by the trapezoid on the rows: the kink at 0.25 sits mid-interval.
  EXPECT_NEAR(*m(MetricFunction::kIntegralAbs), 0.0625 + 0.5625 + 0.005, 1e-12);
  EXPECT_NEAR(*m(MetricFunction::kAt, {0.25}), 0, 1e-15);
  EXPECT_FALSE(m(MetricFunction::kAt, {1.01}));
  EXPECT_NEAR(*m(MetricFunction::kCrossingTime, {1}), 0.75, 1e-15);
  EXPECT_DOUBLE_EQ(*m(MetricFunction::kCrossingTime, {-0.5}), 0);  // starts at the level
  EXPECT_FALSE(m(MetricFunction::kCrossingTime, {2}));
  // Within 10 % of 1.5 (|y - 1.5| <= 0.15) from t = 0.95 on: the first row inside is t = 1.
  EXPECT_DOUBLE_EQ(*m(MetricFunction::kSettlingTime, {1.5, 0.1}), 1.0);
  EXPECT_DOUBLE_EQ(*m(MetricFunction::kSettlingTime, {1.5, 0.2}), 0.9);
  EXPECT_FALSE(m(MetricFunction::kSettlingTime, {3, 0.1}));
  EXPECT_NEAR(*m(MetricFunction::kRms), std::sqrt(7.15 / 11), 1e-12);  // squares sum to 7.15
  EXPECT_FALSE(ComputeMetric(MetricFunction::kFinal, {}, {}, {}));
}

}  // namespace
}  // namespace wiresim
