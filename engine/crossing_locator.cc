#include "engine/crossing_locator.h"

#include <algorithm>
#include <cmath>

namespace wiresim {

CrossingLocator::CrossingLocator(int num_functions)
    : left_(num_functions, 0.0),
      lo_(num_functions, 0.0),
      hi_(num_functions, 0.0),
      mid_(num_functions, 0.0),
      directions_(num_functions, 0) {}

void CrossingLocator::SetLeft(double t, const double* g) {
  t_left_ = t;
  std::copy(g, g + left_.size(), left_.begin());
}

bool CrossingLocator::CrossedSince(const double* g) const {
  for (size_t i = 0; i < left_.size(); ++i)
    if (Crossed(left_[i], g[i])) return true;
  return false;
}

// The secant estimate of the earliest crossing among the functions that change sign in
// [t_lo, t_hi], kept a little inside the interval so that it always shrinks (CVODE's rule).
double CrossingLocator::NextTrial(double t_lo, double t_hi, double alpha, double tol) const {
  double best_fraction = 0;
  for (size_t i = 0; i < lo_.size(); ++i) {
    if (!Crossed(lo_[i], hi_[i])) continue;
    double denom = hi_[i] - alpha * lo_[i];
    double fraction = denom != 0 ? std::abs(hi_[i] / denom) : 0.5;
    best_fraction = std::max(best_fraction, std::min(fraction, 1.0));
  }
  const double width = t_hi - t_lo;
  const double inset = width > 5 * tol ? 0.1 * width : 0.5 * width;
  double t = t_hi - best_fraction * width;
  if (t - t_lo < 0.5 * tol) t = t_lo + inset;
  if (t_hi - t < 0.5 * tol) t = t_hi - inset;
  return t;
}

double CrossingLocator::Locate(double t_right, const double* g_right, const Functions& g_at) {
  const size_t n = left_.size();
  double t_lo = t_left_, t_hi = t_right;
  lo_ = left_;
  std::copy(g_right, g_right + n, hi_.begin());
  const double tol =
      100 * 2.220446049250313e-16 * (std::abs(t_hi) + std::abs(t_hi - t_lo)) + 1e-300;
  double alpha = 1;
  int side = 0, previous_side = 0;
  for (int iter = 0; iter < 200 && t_hi - t_lo > tol; ++iter) {
    const double t_mid = NextTrial(t_lo, t_hi, alpha, tol);
    g_at(t_mid, mid_.data());
    bool crossed_left = false;
    for (size_t i = 0; i < n; ++i) crossed_left = crossed_left || Crossed(lo_[i], mid_[i]);
    if (crossed_left) {
      t_hi = t_mid;
      hi_.swap(mid_);
      side = 1;
    } else {
      t_lo = t_mid;
      lo_.swap(mid_);
      side = 2;
    }
    // Illinois: an end kept twice in a row has its value's weight halved (or doubled).
    alpha = side == previous_side ? (side == 2 ? alpha * 2 : alpha * 0.5) : 1;
    previous_side = side;
  }
  for (size_t i = 0; i < n; ++i)
    directions_[i] = Crossed(lo_[i], hi_[i]) ? (hi_[i] > lo_[i] ? 1 : -1) : 0;
  return t_hi;
}

}  // namespace wiresim
