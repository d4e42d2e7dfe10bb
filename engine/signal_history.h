// The recorded past of a signal, for blocks that read their input at an earlier time (delays).
//
// Samples (t, u) are appended in time order: at the end of every major step and, for the
// variable-step solvers, at points inside each step taken from the solver's interpolated state
// (Block::SampleHistory), so that the history knows the signal to the order of the integration.
// Two samples at one instant mark a jump (an event: the value before, then the value after); a
// lookup never interpolates across one. Between jumps the value at tau is the Lagrange
// polynomial through up to kStencil samples around tau (degree 5), which is far more accurate than
// the solver's own error when the samples are as dense as SuggestSpacing asks.
//
// Memory: DropBefore forgets what no lookup can need any more, and Append throws
// HistoryLimitError instead of growing past its limit.
#pragma once

#include <cstddef>
#include <span>
#include <stdexcept>
#include <vector>

namespace wiresim {

class HistoryLimitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SignalHistory {
 public:
  static constexpr int kStencil = 6;  // samples per interpolation: degree 5

  // `max_doubles`: the most memory the history may hold, in doubles (times and values).
  SignalHistory(int width, std::size_t max_doubles);

  void Clear();
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  double back_time() const { return time_at(size_ - 1); }
  std::size_t max_entries() const { return max_entries_; }

  // Appends u (width values, or one broadcast to all) at t >= back_time(). At t == back_time()
  // an equal value is ignored; a different one makes a jump (several at one instant keep the
  // first and the latest). Samples after t (a run that went back) are forgotten first.
  // When the last sample lies closer than `min_gap` to the one before it, the new sample
  // replaces it (unless it starts a run after a jump): clustered nodes, as a solver restarting
  // with tiny steps makes, would turn the interpolation's weights large and amplify the
  // samples' errors.
  void Append(double t, std::span<const double> u, double min_gap = 0);
  // Makes the last sample a jump of size zero: lookups do not interpolate across it (an event,
  // where the signal may kink).
  void MarkBreak();
  // The value at tau into y: interpolated between samples, the first sample's value before it,
  // and beyond the last sample extrapolated linearly by at most the last spacing.
  void Lookup(double tau, std::span<double> y) const;
  // Forgets samples that no lookup at tau >= horizon needs.
  void DropBefore(double horizon);

  // The sample spacing that keeps the interpolation error of the recent samples below
  // abs_tol + rel_tol*|u| (estimated from their 6th divided difference), or 0 when the recent
  // samples do not tell (too few since the last jump).
  double SuggestSpacing(double rel_tol, double abs_tol) const;

 private:
  std::size_t Slot(std::size_t k) const { return (head_ + k) % capacity_; }
  double time_at(std::size_t k) const { return times_[Slot(k)]; }
  const double* value_at(std::size_t k) const { return &values_[Slot(k) * width_]; }
  double* value_at(std::size_t k) { return &values_[Slot(k) * width_]; }
  void Grow();
  // The first and last index of the jump-free run of samples that contains k.
  std::size_t RunStart(std::size_t k, std::size_t max_back) const;
  std::size_t RunEnd(std::size_t k, std::size_t max_ahead) const;
  void Interpolate(std::size_t first, std::size_t count, double tau, std::span<double> y) const;

  int width_;
  std::size_t max_entries_;
  std::vector<double> times_, values_;  // a ring of capacity_ entries
  std::size_t capacity_ = 0, head_ = 0, size_ = 0;
};

}  // namespace wiresim
