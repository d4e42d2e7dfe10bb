// The output grid: start_time + i * output_interval for i = 0, 1, ..., closed by the stop time
// itself, each time computed from its index (never accumulated).
#pragma once

#include <algorithm>
#include <cmath>

#include "engine/stepper.h"

namespace wiresim {

class OutputGrid {
 public:
  OutputGrid(double start, double stop, double interval)
      : start_(start), stop_(stop), interval_(interval) {
    last_ = static_cast<long>(std::floor((stop - start) / interval + 1e-9));
    if (start + static_cast<double>(last_) * interval < stop - TimeTolerance(stop))
      ++last_;  // the stop time itself closes the grid
  }

  double Time(long i) const { return std::min(start_ + static_cast<double>(i) * interval_, stop_); }
  bool Left() const { return next_ <= last_; }
  long next() const { return next_; }
  double NextTime() const { return Time(next_); }
  void Advance() { ++next_; }

 private:
  double start_, stop_, interval_;
  long next_ = 0, last_ = 0;
};

}  // namespace wiresim
