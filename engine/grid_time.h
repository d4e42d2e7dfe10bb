// Output-grid times a person can compare: start_time + i * output_interval computed in
// decimal, from the shortest decimal forms of the two settings, and rounded to a double once.
//
// In binary floating point 6 * 0.1 is 0.6000000000000001 and 0.1 + 2 * 0.1 is
// 0.30000000000000004, so a CSV row would read `0.6000000000000001` and pandas'
// `d[d.time == 0.6]` would find nothing. Here the grid point is the double nearest to the
// decimal 0 + 6 * 0.1 = 0.6, which prints as `0.6` and compares equal to the literal, and the
// engine evaluates the diagram at exactly that double. When the decimal product would not fit
// in 127 bits (absurd exponents), the time falls back to the binary formula.
#pragma once

namespace wiresim {

class DecimalGrid {
 public:
  DecimalGrid(double start, double interval);
  // The double nearest to start + i * interval, both read as their shortest decimals.
  double Time(long i) const;

 private:
  double start_, interval_;
  bool decimal_ = false;
  __int128 start_digits_ = 0, interval_digits_ = 0;  // value = digits * 10^exponent_
  int exponent_ = 0;
  // The largest index whose decimal digits fit in 127 bits: divided once, here, not per point
  // (a 128-bit division is a library call of ~80 instructions).
  __int128 max_index_ = -1;
};

}  // namespace wiresim
