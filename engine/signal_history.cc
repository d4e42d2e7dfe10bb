#include "engine/signal_history.h"

#include <algorithm>
#include <cmath>
#include <new>
#include <string>

namespace wiresim {

SignalHistory::SignalHistory(int width, std::size_t max_doubles)
    : width_(width),
      max_entries_(std::max<std::size_t>(max_doubles / (static_cast<std::size_t>(width) + 1),
                                         kStencil + 2)) {}

void SignalHistory::Clear() {
  head_ = 0;
  size_ = 0;
}

void SignalHistory::Grow() {
  if (capacity_ >= max_entries_)
    throw HistoryLimitError("the history would hold more than " + std::to_string(max_entries_) +
                            " samples");
  const std::size_t capacity = std::min(std::max<std::size_t>(2 * capacity_, 16), max_entries_);
  try {
    std::vector<double> times(capacity), values(capacity * width_);
    for (std::size_t k = 0; k < size_; ++k) {
      times[k] = time_at(k);
      std::copy(value_at(k), value_at(k) + width_, &values[k * width_]);
    }
    times_.swap(times);
    values_.swap(values);
  } catch (const std::bad_alloc&) {
    throw HistoryLimitError("out of memory for a history of " + std::to_string(capacity) +
                            " samples");
  }
  capacity_ = capacity;
  head_ = 0;
}

void SignalHistory::Append(double t, std::span<const double> u, double min_gap) {
  const bool broadcast = u.size() == 1;
  while (size_ > 0 && time_at(size_ - 1) > t) --size_;
  if (size_ > 0 && time_at(size_ - 1) == t) {
    const double* last = value_at(size_ - 1);
    bool same = true;
    for (int i = 0; i < width_; ++i) same &= last[i] == u[broadcast ? 0 : i];
    if (same) return;
    // Several events at one instant: keep the value before and the latest value after.
    if (size_ >= 2 && time_at(size_ - 2) == t) --size_;
  } else if (size_ >= 2 && time_at(size_ - 1) - time_at(size_ - 2) < min_gap &&
             time_at(size_ - 2) < time_at(size_ - 1)) {
    --size_;  // the last sample is too close to the one before it (and starts no run): replace
  }
  if (size_ == capacity_) Grow();
  times_[Slot(size_)] = t;
  double* slot = &values_[Slot(size_) * width_];
  for (int i = 0; i < width_; ++i) slot[i] = u[broadcast ? 0 : i];
  ++size_;
}

void SignalHistory::MarkBreak() {
  if (size_ == 0 || (size_ >= 2 && time_at(size_ - 2) == time_at(size_ - 1))) return;
  if (size_ == capacity_) Grow();
  times_[Slot(size_)] = time_at(size_ - 1);
  std::copy(value_at(size_ - 1), value_at(size_ - 1) + width_, &values_[Slot(size_) * width_]);
  ++size_;
}

void SignalHistory::DropBefore(double horizon) {
  // A lookup at tau >= horizon uses the samples from two before the last one at or before tau.
  while (size_ > 4 && time_at(3) <= horizon) {
    head_ = (head_ + 1) % capacity_;
    --size_;
  }
}

std::size_t SignalHistory::RunStart(std::size_t k, std::size_t max_back) const {
  std::size_t j = k;
  while (j > 0 && k - j < max_back && time_at(j - 1) < time_at(j)) --j;
  return j;
}

std::size_t SignalHistory::RunEnd(std::size_t k, std::size_t max_ahead) const {
  std::size_t j = k;
  while (j + 1 < size_ && j - k < max_ahead && time_at(j + 1) > time_at(j)) ++j;
  return j;
}

void SignalHistory::Lookup(double tau, std::span<double> y) const {
  // k: the last sample with time <= tau (right-continuous at a jump).
  std::size_t lo = 0, hi = size_;
  while (lo < hi) {
    std::size_t mid = (lo + hi) / 2;
    if (time_at(mid) <= tau) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  if (lo == 0) {
    std::copy(value_at(0), value_at(0) + width_, y.begin());
    return;
  }
  const std::size_t k = lo - 1;
  if (k + 1 == size_) {
    // At or past the newest sample (a fixed-step stage asking inside the current step).
    if (tau == time_at(k) || k == 0 || time_at(k - 1) == time_at(k)) {
      std::copy(value_at(k), value_at(k) + width_, y.begin());
      return;
    }
    const double dt = time_at(k) - time_at(k - 1);
    const double frac = std::min((tau - time_at(k)) / dt, 1.0);
    const double *a = value_at(k - 1), *b = value_at(k);
    for (int i = 0; i < width_; ++i) y[i] = b[i] + frac * (b[i] - a[i]);
    return;
  }
  // A stencil of kStencil samples, centred on [t_k, t_k+1] where the jump-free run allows.
  const std::size_t before_avail = k - RunStart(k, kStencil);
  const std::size_t after_avail = RunEnd(k + 1, kStencil) - k;  // >= 1
  std::size_t before = std::min<std::size_t>(before_avail, kStencil / 2 - 1);
  std::size_t after = std::min<std::size_t>(after_avail, kStencil / 2);
  if (before < kStencil / 2 - 1) after = std::min<std::size_t>(after_avail, kStencil - 1 - before);
  if (after < kStencil / 2) before = std::min<std::size_t>(before_avail, kStencil - 1 - after);
  Interpolate(k - before, before + after + 1, tau, y);
}

void SignalHistory::Interpolate(std::size_t first, std::size_t count, double tau,
                                std::span<double> y) const {
  double w[kStencil];
  for (std::size_t j = 0; j < count; ++j) {
    const double tj = time_at(first + j);
    double wj = 1;
    for (std::size_t m = 0; m < count; ++m)
      if (m != j) wj *= (tau - time_at(first + m)) / (tj - time_at(first + m));
    w[j] = wj;
  }
  for (int i = 0; i < width_; ++i) {
    double sum = 0;
    for (std::size_t j = 0; j < count; ++j) sum += w[j] * value_at(first + j)[i];
    y[i] = sum;
  }
}

double SignalHistory::SuggestSpacing(double rel_tol, double abs_tol) const {
  constexpr std::size_t kPoints = kStencil + 1;
  if (size_ < kPoints) return 0;
  const std::size_t first = size_ - kPoints;
  if (RunStart(size_ - 1, kPoints) > first) return 0;  // a jump among them
  double t[kPoints], gap = 0;
  for (std::size_t j = 0; j < kPoints; ++j) t[j] = time_at(first + j);
  for (std::size_t j = 1; j < kPoints; ++j) gap = std::max(gap, t[j] - t[j - 1]);
  // Interpolation error of degree 5 on samples `gap` apart: |omega| * |f[t0..t6]|, where
  // |omega| <= 3.6 gap^6 in the stencil's middle and ~15 gap^6 at its ends (next to a jump).
  const double gap6 = std::pow(gap, 6);
  double ratio = 0;
  for (int i = 0; i < width_; ++i) {
    double c[kPoints];
    for (std::size_t j = 0; j < kPoints; ++j) c[j] = value_at(first + j)[i];
    for (std::size_t level = 1; level < kPoints; ++level)
      for (std::size_t j = kPoints - 1; j >= level; --j)
        c[j] = (c[j] - c[j - 1]) / (t[j] - t[j - level]);
    const double estimate = 16 * std::abs(c[kPoints - 1]) * gap6;
    const double tol = abs_tol + rel_tol * std::abs(value_at(size_ - 1)[i]);
    ratio = std::max(ratio, estimate / tol);
  }
  if (!std::isfinite(ratio)) return gap * 0.2;
  // Aim at half the tolerance; change the spacing by at most 5x down and 2x up at a time.
  const double factor = ratio > 0 ? 0.9 * std::pow(0.5 / ratio, 1.0 / 6) : 2.0;
  return gap * std::clamp(factor, 0.2, 2.0);
}

}  // namespace wiresim
