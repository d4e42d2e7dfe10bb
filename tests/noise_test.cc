// Tests of the random sources (blocks/noise.cc): GaussianNoise and BandLimitedWhiteNoise draw
// bit for bit by the rule of blocks.md, computed here independently of the engine's helper:
// std::mt19937_64 seeded with `seed`, two 53-bit uniforms per normal, Box-Muller's cosine
// branch, `width` normals per hit, element 1 first, held between hits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace wiresim {
namespace {

using testing::RunResult;
using testing::RunYaml;
using testing::ScopeData;

double Normal(std::mt19937_64& g) {
  const double u1 = static_cast<double>(g() >> 11) / 9007199254740992.0;  // 2^53
  const double u2 = static_cast<double>(g() >> 11) / 9007199254740992.0;
  return std::sqrt(-2 * std::log(1 - u1)) * std::cos(2 * 3.141592653589793 * u2);
}

// Runs `block` (width 2) for 3 s, recorded every 0.01 s; hits every 0.1 s.
ScopeData RunNoise(const std::string& block) {
  RunResult r = RunYaml("wiresim: 1\nsimulation: {stop_time: 3}\nblocks:\n  n: " + block +
                        "\n  scope: {type: Scope, inputs: [n]}\nconnections:\n  - n -> scope.n\n");
  EXPECT_EQ(r.exit_status, 0) << r.error;
  return testing::Scope(r);
}

// Row i of the grid 0.01 i shows the draws of hit floor(i / 10) (the grid and the hits are
// both exact multiples; integer division decides).
void ExpectHeldDraws(const ScopeData& s, double mean, double scale, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::vector<std::vector<double>> hits;
  for (int k = 0; k <= 30; ++k) {
    double a = Normal(g);
    double b = Normal(g);
    hits.push_back({mean + scale * a, mean + scale * b});
  }
  std::vector<double> e1 = s.Column("n[1]"), e2 = s.Column("n[2]");
  ASSERT_EQ(e1.size(), 301u);
  for (size_t i = 0; i < e1.size(); ++i) {
    EXPECT_EQ(e1[i], hits[i / 10][0]) << "row " << i;
    EXPECT_EQ(e2[i], hits[i / 10][1]) << "row " << i;
  }
}

TEST(NoiseTest, GaussianNoiseBitExactAndHeld) {
  ScopeData s = RunNoise("{type: GaussianNoise, mean: 1.5, variance: 4, seed: 11, width: 2}");
  ExpectHeldDraws(s, 1.5, 2, 11);
}

TEST(NoiseTest, BandLimitedWhiteNoiseScalesByPowerOverSampleTime) {
  ScopeData s = RunNoise("{type: BandLimitedWhiteNoise, noise_power: 0.4, seed: 5, width: 2}");
  ExpectHeldDraws(s, 0, std::sqrt(0.4 / 0.1), 5);
}

TEST(NoiseTest, GaussianMomentsOverManyDraws) {
  // 20000 draws: the sample mean and variance within 4 standard errors of 0.3 and 2.
  RunResult r = RunYaml(R"(wiresim: 1
simulation: {stop_time: 1, output_interval: 0.01}
blocks:
  n: {type: GaussianNoise, mean: 0.3, variance: 2, seed: 1, width: 200, sample_time: 0.01}
  scope: {type: Scope, inputs: [n]}
connections:
  - n -> scope.n
)");
  ASSERT_EQ(r.exit_status, 0) << r.error;
  const ScopeData& s = testing::Scope(r);
  double sum = 0, sum2 = 0;
  long n = 0;
  for (const auto& row : s.rows)
    for (size_t c = 1; c < row.size(); ++c) {
      sum += row[c];
      sum2 += row[c] * row[c];
      ++n;
    }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.3, 4 * std::sqrt(2.0 / n));
  EXPECT_NEAR(var, 2, 4 * 2 * std::sqrt(2.0 / n));
}

TEST(NoiseTest, RejectsNegativeVarianceAndPower) {
  const std::string head = "wiresim: 1\nblocks:\n  p: ";
  const std::string tail = "\n  t: {type: Terminator}\nconnections:\n  - p -> t\n";
  EXPECT_NE(
      testing::CompileError(head + "{type: GaussianNoise, variance: -1}" + tail).find("variance"),
      std::string::npos);
  EXPECT_NE(testing::CompileError(head + "{type: BandLimitedWhiteNoise, noise_power: -1}" + tail)
                .find("noise_power"),
            std::string::npos);
  EXPECT_NE(
      testing::CompileError(head + "{type: UniformNoise, minimum: -1e308, maximum: 1e308}" + tail)
          .find("overflows"),
      std::string::npos);
}

}  // namespace
}  // namespace wiresim
