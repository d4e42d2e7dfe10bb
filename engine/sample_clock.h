// The discrete rates' sample hits: offset + k * period for every rate, each hit computed from
// its index (never accumulated), every hit consumed exactly once.
#pragma once

#include <vector>

#include "engine/block.h"

namespace wiresim {

class SampleClock {
 public:
  explicit SampleClock(const std::vector<SampleTime>& rates) : rates_(rates) {
    next_hit_.assign(rates.size(), 0);
  }

  // The first hit of every rate at or after t.
  void Start(double t);
  // The earliest hit not yet consumed (kInfinity without rates).
  double NextHit() const;
  // Marks in `hit` the rates with a hit at t (within the time tolerance); true if any.
  bool HitsAt(double t, std::vector<char>* hit) const;
  // Consumes every hit of the marked rates up to t (within the tolerance).
  void Consume(const std::vector<char>& hit, double t);

 private:
  double HitTime(size_t r, long k) const {
    return rates_[r].offset_sec + static_cast<double>(k) * rates_[r].period_sec;
  }
  std::vector<SampleTime> rates_;
  std::vector<long> next_hit_;
};

}  // namespace wiresim
