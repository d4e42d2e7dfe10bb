// The variable-step methods (bdf, adams): CVODE in one-step mode, its stop time set to the
// event loop's next landing point, its own interpolant (CVodeGetDky) as the dense output.
#pragma once

#include <exception>

#include "engine/cvode_integrator.h"
#include "engine/stepper.h"

namespace wiresim {

class CvodeStepper : public Stepper {
 public:
  CvodeStepper(const SimulationSettings& s, int num_states, double max_step, Rhs rhs);

  void Reset(double t, const double* x) override;
  double Step(double t_stop) override;
  const double* state() const override { return cvode_.state(); }
  double step_begin() const override { return t_begin_; }
  double step_end() const override { return t_end_; }
  void StateAt(double t, double* out) override;
  bool lands_on_output_times() const override { return false; }
  void OutputReached() override { steps_since_output_ = 0; }
  long steps() const override { return cvode_.steps(); }
  long rhs_evaluations() const override { return cvode_.rhs_evaluations(); }
  std::exception_ptr recent_failure() const override { return segment_non_finite_; }

  // CVODE's own limit counts steps per call, and one-step mode makes every call one step:
  // they are counted here between output rows and restarts, as CVODE would in normal mode.
  static constexpr long kMaxStepsWithoutOutput = 100000;

 private:
  static SimulationSettings WithMaxStep(SimulationSettings s, double max_step);
  // The right-hand side as CVODE calls it. Exceptions must not cross CVODE's C frames: this is
  // the one place they are caught, the first kept and rethrown from Step().
  static int GuardedRhs(void* self, double t, const double* x, double* xdot);
  void RethrowCallbackError();
  static std::string Advice(int flag);

  Rhs rhs_;
  std::exception_ptr callback_error_;
  std::exception_ptr non_finite_;          // the last non-finite derivative CVODE stepped back from
  std::exception_ptr segment_non_finite_;  // the same, since the last restart
  CvodeIntegrator cvode_;
  double t_begin_ = 0, t_end_ = 0;
  long steps_since_output_ = 0;
};

}  // namespace wiresim
