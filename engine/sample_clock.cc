#include "engine/sample_clock.h"

#include <algorithm>
#include <cmath>

#include "engine/stepper.h"

namespace wiresim {

void SampleClock::Start(double t) {
  for (size_t r = 0; r < rates_.size(); ++r) {
    const SampleTime& rate = rates_[r];
    long k = static_cast<long>(std::ceil((t - rate.offset_sec) / rate.period_sec - 1e-9));
    next_hit_[r] = std::max(k, 0L);
  }
}

double SampleClock::NextHit() const {
  double next = kInfinity;
  for (size_t r = 0; r < rates_.size(); ++r) next = std::min(next, HitTime(r, next_hit_[r]));
  return next;
}

bool SampleClock::HitsAt(double t, std::vector<char>* hit) const {
  bool any = false;
  for (size_t r = 0; r < rates_.size(); ++r) {
    (*hit)[r] = HitTime(r, next_hit_[r]) <= t + TimeTolerance(t);
    any = any || (*hit)[r];
  }
  return any;
}

void SampleClock::Consume(const std::vector<char>& hit, double t) {
  // More than one hit within the tolerance of t is one instant: all of them are consumed (a
  // period below the time resolution is refused before the run, so this loop is short).
  for (size_t r = 0; r < rates_.size(); ++r)
    if (hit[r])
      while (HitTime(r, next_hit_[r]) <= t + TimeTolerance(t)) ++next_hit_[r];
}

}  // namespace wiresim
