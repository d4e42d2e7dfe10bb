// The output grid: start_time + i * output_interval for i = 0, 1, ..., closed by the stop time
// itself, each time computed from its index (never accumulated), in decimal
// (engine/grid_time.h): the row at 0.6 is at the double 0.6, not at 6 * 0.1.
#pragma once

#include <algorithm>
#include <cmath>

#include "engine/grid_time.h"
#include "engine/stepper.h"

namespace wiresim {

class OutputGrid {
 public:
  OutputGrid(double start, double stop, double interval) : stop_(stop), decimal_(start, interval) {
    last_ = static_cast<long>(std::floor((stop - start) / interval + 1e-9));
    if (decimal_.Time(last_) < stop - TimeTolerance(stop)) ++last_;  // the stop time closes it
    next_time_ = Time(0);
  }

  double Time(long i) const { return std::min(decimal_.Time(i), stop_); }
  bool Left() const { return next_ <= last_; }
  long next() const { return next_; }
  double NextTime() const { return next_time_; }
  void Advance() { next_time_ = Time(++next_); }

 private:
  double stop_;
  DecimalGrid decimal_;
  long next_ = 0, last_ = 0;
  double next_time_ = 0;
};

}  // namespace wiresim
