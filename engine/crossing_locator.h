// Zero crossings of the diagram's ZC functions along a step, on the stepper's dense output.
//
// The event loop samples the functions at the end of every accepted step and at check points
// inside it (the output times, and more points where the step is long), comparing each
// sample with the one before (the "left" point). The first interval in which any function
// changed sign is narrowed by the Illinois method (regula falsi, CVODE's own choice), to the
// earliest crossing of any function; the loop restarts the stepper there.
#pragma once

#include <functional>
#include <vector>

namespace wiresim {

class CrossingLocator {
 public:
  // Evaluates every ZC function at t, on the dense output, with the modes frozen.
  using Functions = std::function<void(double t, double* g)>;

  explicit CrossingLocator(int num_functions);
  int size() const { return static_cast<int>(left_.size()); }

  // The values where the comparison starts (a restart, or the last sample).
  void SetLeft(double t, const double* g);
  double left_time() const { return t_left_; }
  const std::vector<double>& left() const { return left_; }

  // Did any function change sign between the left point and these values?
  bool CrossedSince(const double* g) const;
  // With CrossedSince(g_right): the earliest crossing in (left_time(), t_right], to the time
  // resolution. directions() then says which functions crossed there and which way.
  double Locate(double t_right, const double* g_right, const Functions& g_at);
  const std::vector<int>& directions() const { return directions_; }

  static bool Crossed(double before, double after) {
    return (before < 0 && after >= 0) || (before > 0 && after <= 0);
  }

 private:
  double NextTrial(double t_lo, double t_hi, double alpha, double tol) const;

  double t_left_ = 0;
  std::vector<double> left_, lo_, hi_, mid_;
  std::vector<int> directions_;
};

}  // namespace wiresim
