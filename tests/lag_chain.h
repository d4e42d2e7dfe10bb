// The closed form the chain tests compare with: a chain of first-order lags x' = u - x, each fed
// by the one before, the first by a unit step.
#pragma once

#include <cmath>

namespace wiresim::testing {

// x_k(t) = 1 - e^-t sum_{j<k} t^j / j!: the step response of k lags in series (the regularised
// lower incomplete gamma function).
inline double LagChainStage(int k, double t) {
  double term = 1, sum = 0;
  for (int j = 0; j < k; ++j) {
    sum += term;
    term *= t / (j + 1);
  }
  return 1 - std::exp(-t) * sum;
}

}  // namespace wiresim::testing
