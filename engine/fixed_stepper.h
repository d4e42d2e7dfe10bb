// The fixed-step methods (rk4, euler): steps of `step` on the grid start_time + k*step,
// shortened to land on events and output times. The dense output re-takes a shorter step
// from the last step's start, which is the method's own value at that instant.
#pragma once

#include <vector>

#include "engine/stepper.h"

namespace wiresim {

class FixedStepper : public Stepper {
 public:
  FixedStepper(const SimulationSettings& s, int num_states, Rhs rhs);

  void Reset(double t, const double* x) override;
  double Step(double t_stop) override;
  const double* state() const override { return x_end_.data(); }
  double step_begin() const override { return t_begin_; }
  double step_end() const override { return t_end_; }
  void StateAt(double t, double* out) override;
  bool lands_on_output_times() const override { return true; }
  long steps() const override { return steps_; }
  long rhs_evaluations() const override { return rhs_evaluations_; }

 private:
  // One step of the method of length h from (t, x) into out.
  void Advance(double t, const double* x, double h, double* out);

  Rhs rhs_;
  bool euler_;
  int n_;
  double t0_, h_;
  double t_begin_ = 0, t_end_ = 0;
  std::vector<double> x_begin_, x_end_, k1_, k2_, k3_, k4_, stage_;
  long steps_ = 0, rhs_evaluations_ = 0;
};

}  // namespace wiresim
