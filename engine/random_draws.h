// The draw rules that make random signals and Monte Carlo runs the same on every platform
// (blocks.md: UniformNoise and the normal draws; sweep-format.md: the sweep's draws).
//
// One generator, std::mt19937_64, whose output sequence the C++ standard fixes; a uniform in
// [0, 1) from the top 53 bits of one 64-bit output; a standard normal from two uniforms by the
// Box-Muller rule, cosine branch only. Nothing here depends on the library's distributions,
// whose algorithms the standard leaves open.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace wiresim {

// U in [0, 1): (b >> 11) * 2^-53 for one 64-bit output b.
inline double UniformDraw(std::mt19937_64& generator) {
  return static_cast<double>(generator() >> 11) * 0x1p-53;
}

// z = sqrt(-2 ln(1 - u1)) cos(2 pi u2), u1 drawn first. 1 - u1 is in (0, 1], so the log is
// finite.
inline double NormalDraw(std::mt19937_64& generator) {
  const double u1 = UniformDraw(generator);
  const double u2 = UniformDraw(generator);
  return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace wiresim
