#include "engine/grid_time.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

namespace wiresim {

namespace {

constexpr __int128 kMax = std::numeric_limits<__int128>::max();

// x's shortest round-trip decimal as digits * 10^exponent; false if it does not fit.
bool ShortestDecimal(double x, __int128* digits, int* exponent) {
  if (!std::isfinite(x)) return false;
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  std::string text(buf, res.ptr);
  bool negative = false;
  size_t k = 0;
  if (k < text.size() && text[k] == '-') {
    negative = true;
    ++k;
  }
  __int128 m = 0;
  int exp = 0;
  bool after_point = false;
  for (; k < text.size() && text[k] != 'e'; ++k) {
    if (text[k] == '.') {
      after_point = true;
      continue;
    }
    if (m > (kMax - 9) / 10) return false;
    m = 10 * m + (text[k] - '0');
    if (after_point) --exp;
  }
  if (k < text.size()) exp += std::atoi(text.c_str() + k + 1);
  *digits = negative ? -m : m;
  *exponent = exp;
  return true;
}

// digits * 10^shift, or false on overflow.
bool Scale(__int128* digits, int shift) {
  for (int s = 0; s < shift; ++s) {
    if (*digits > kMax / 10 || *digits < -kMax / 10) return false;
    *digits *= 10;
  }
  return true;
}

std::string ToString(__int128 v) {
  if (v == 0) return "0";
  const bool negative = v < 0;
  unsigned __int128 u =
      negative ? static_cast<unsigned __int128>(-(v + 1)) + 1 : static_cast<unsigned __int128>(v);
  std::string s;
  while (u > 0) {
    s.insert(s.begin(), static_cast<char>('0' + static_cast<int>(u % 10)));
    u /= 10;
  }
  return negative ? "-" + s : s;
}

}  // namespace

DecimalGrid::DecimalGrid(double start, double interval) : start_(start), interval_(interval) {
  int es = 0, ei = 0;
  if (!ShortestDecimal(start, &start_digits_, &es) ||
      !ShortestDecimal(interval, &interval_digits_, &ei))
    return;
  exponent_ = std::min(es, ei);
  decimal_ = Scale(&start_digits_, es - exponent_) && Scale(&interval_digits_, ei - exponent_);
  if (decimal_ && interval_digits_ > 0)
    max_index_ = (kMax - (start_digits_ < 0 ? -start_digits_ : start_digits_)) / interval_digits_;
}

double DecimalGrid::Time(long i) const {
  const double binary = start_ + static_cast<double>(i) * interval_;
  if (!decimal_ || i < 0 || interval_digits_ <= 0) return binary;
  if (static_cast<__int128>(i) > max_index_) return binary;
  const __int128 digits = start_digits_ + static_cast<__int128>(i) * interval_digits_;
  // Clinger's fast path: digits and the power of ten both exact in a double, so one IEEE
  // multiplication or division is the correctly rounded decimal, as from_chars would give
  // (the output grid asks for every point: formatting and parsing cost ~700 instructions).
  constexpr __int128 kExact = __int128{1} << 53;
  if (digits > -kExact && digits < kExact && exponent_ >= -22 && exponent_ <= 22) {
    static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                        1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                        1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    const double d = static_cast<double>(digits);
    return exponent_ >= 0 ? d * kPow10[exponent_] : d / kPow10[-exponent_];
  }
  const std::string text = ToString(digits) + "e" + std::to_string(exponent_);
  double t = binary;
  std::from_chars(text.data(), text.data() + text.size(), t);  // correctly rounded, once
  return t;
}

}  // namespace wiresim
