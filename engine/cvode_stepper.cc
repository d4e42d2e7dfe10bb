#include "engine/cvode_stepper.h"

#include <string>

#include "engine/diagnostics.h"

namespace wiresim {

SimulationSettings CvodeStepper::WithMaxStep(SimulationSettings s, double max_step) {
  s.max_step_auto = false;
  s.max_step = max_step;
  return s;
}

CvodeStepper::CvodeStepper(const SimulationSettings& s, int num_states, double max_step, Rhs rhs)
    : rhs_(std::move(rhs)),
      cvode_(num_states, 0, WithMaxStep(s, max_step), &CvodeStepper::GuardedRhs, this, nullptr) {}

int CvodeStepper::GuardedRhs(void* self, double t, const double* x, double* xdot) {
  auto* stepper = static_cast<CvodeStepper*>(self);
  try {
    stepper->rhs_(t, x, xdot);
    return 0;
  } catch (const NonFiniteDerivative&) {
    if (!stepper->non_finite_) stepper->non_finite_ = std::current_exception();
    stepper->segment_non_finite_ = std::current_exception();
    return 1;  // recoverable: CVODE retries with a smaller step
  } catch (...) {
    if (!stepper->callback_error_) stepper->callback_error_ = std::current_exception();
    return -1;
  }
}

void CvodeStepper::Reset(double t, const double* x) {
  cvode_.Reset(t, x);
  t_begin_ = t_end_ = t;
  steps_since_output_ = 0;
  segment_non_finite_ = nullptr;
}

void CvodeStepper::RethrowCallbackError() {
  if (!callback_error_) return;
  std::exception_ptr e = callback_error_;
  callback_error_ = nullptr;
  std::rethrow_exception(e);
}

double CvodeStepper::Step(double t_stop) {
  double tret = t_end_;
  int flag = cvode_.Step(t_stop, &tret);
  RethrowCallbackError();
  if (flag < 0 && non_finite_) std::rethrow_exception(non_finite_);
  non_finite_ = nullptr;
  if (flag < 0)
    throw SimulationError(tret, "CVODE gave up with " + CvodeIntegrator::FlagName(flag) +
                                    Advice(flag) + cvode_.TakeLastMessage());
  if (++steps_since_output_ > kMaxStepsWithoutOutput)
    throw SimulationError(tret, "CVODE gave up with CV_TOO_MUCH_WORK: more than " +
                                    std::to_string(kMaxStepsWithoutOutput) +
                                    " steps without reaching the next output time or event (a "
                                    "stiff problem for this solver, or a blow-up?)");
  if (flag == CV_TSTOP_RETURN || tret >= t_stop - TimeTolerance(t_stop)) tret = t_stop;
  t_begin_ = t_end_;
  t_end_ = tret;
  return tret;
}

void CvodeStepper::StateAt(double t, double* out) {
  if (t >= t_end_) {
    const double* x = cvode_.state();
    std::copy(x, x + cvode_.num_states(), out);
    return;
  }
  cvode_.Interpolate(t, out);
  RethrowCallbackError();
}

std::string CvodeStepper::Advice(int flag) {
  switch (flag) {
    case CV_TOO_MUCH_WORK:
      return " (too many steps: the solution may blow up in finite time, or the problem is "
             "stiff for the chosen solver)";
    case CV_TOO_CLOSE:
      return " (start and stop times too close)";
    case CV_ERR_FAILURE:
    case CV_CONV_FAILURE:
      return " (the step size fell to the minimum: a singularity or a finite-time blow-up?)";
    case CV_RHSFUNC_FAIL:
    case CV_RTFUNC_FAIL:
      return " (the right-hand side failed)";
    default:
      return "";
  }
}

}  // namespace wiresim
