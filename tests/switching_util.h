// Independent references for the tests of switching blocks: diagram texts, the instants where
// a sine crosses a level, and exact integrals of piecewise-constant signals.
//
// The end-to-end tests integrate a block's piecewise-constant output with an Integrator: every
// solver integrates a constant exactly, so all the error of the integral is where the switches
// were located. A switch of height H misplaced by d seconds moves the integral by H*d, so an
// integral within H * 1e-9 per switch means every switch located to within 1e-9 s.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace wiresim::testing {

constexpr double kPi = 3.14159265358979323846;

// A diagram from its block and connection lines, with `settings` inside `simulation:`.
inline std::string Diagram(const std::string& blocks, const std::string& connections,
                           const std::string& settings = "stop_time: 10") {
  return "wiresim: 1\nsimulation: {" + settings + "}\nblocks:\n" + blocks + "connections:\n" +
         connections;
}

// The instants in [0, t_end] where sin(t) = c (|c| < 1), sorted.
inline std::vector<double> SineCrossings(double c, double t_end) {
  std::vector<double> t;
  const double a = std::asin(c);
  for (int k = 0; 2 * kPi * k - kPi <= t_end; ++k)
    for (double x : {a + 2 * kPi * k, kPi - a + 2 * kPi * k})
      if (x >= 0 && x <= t_end) t.push_back(x);
  std::sort(t.begin(), t.end());
  return t;
}

// The integral over [0, t] of a piecewise-constant signal that switches only at `switches` and
// whose value on each piece is `level` at the piece's midpoint.
inline double PiecewiseIntegral(const std::function<double(double)>& level,
                                std::vector<double> switches, double t) {
  switches.push_back(t);
  std::sort(switches.begin(), switches.end());
  double sum = 0, from = 0;
  for (double to : switches) {
    to = std::min(to, t);
    if (to > from) sum += level(0.5 * (from + to)) * (to - from);
    from = std::max(from, to);
  }
  return sum;
}

}  // namespace wiresim::testing
