// The integration methods behind the event loop (engine/simulator.cc): each takes one step at
// a time, never past a given stop time, and knows the state anywhere inside its last step.
// The event loop owns everything else (events, zero crossings, recording), so that a new
// method is a new Stepper and nothing more.
#pragma once

#include <cmath>
#include <exception>
#include <functional>
#include <memory>

#include "engine/diagnostics.h"
#include "engine/settings.h"

namespace wiresim {

// The state at any instant of the last accepted step. The event loop checks zero crossings
// and records output rows on it; a block that keeps a history (a delay line) can read it
// through RunState::dense_output.
class DenseOutput {
 public:
  virtual ~DenseOutput() = default;
  virtual double step_begin() const = 0;
  virtual double step_end() const = 0;
  // x(t) for t in [step_begin(), step_end()], to the order of the method.
  virtual void StateAt(double t, double* out) = 0;
};

// Thrown by the right-hand side for a derivative that is NaN or infinite. A variable-step
// method treats it as recoverable (a trial point of its Newton iteration may be out of the
// model's domain) and reports it only if it cannot step past it.
class NonFiniteDerivative : public SimulationError {
 public:
  using SimulationError::SimulationError;
};

class Stepper : public DenseOutput {
 public:
  // x' = f(t, x). It may throw; a stepper that calls it from C frames (CVODE) keeps the
  // exception and rethrows it from Step().
  using Rhs = std::function<void(double t, const double* x, double* xdot)>;

  // (Re)starts at t from x: at the start and after every discontinuity.
  virtual void Reset(double t, const double* x) = 0;
  // One accepted step from step_end() towards t_stop, never past it; returns the new
  // step_end() (exactly t_stop when the step reached it). Throws SimulationError when the
  // method gives up.
  virtual double Step(double t_stop) = 0;
  // x(step_end()).
  virtual const double* state() const = 0;
  // Fixed-step methods land on every output time; the others interpolate.
  virtual bool lands_on_output_times() const = 0;
  // An output row was recorded: the work limit counts steps between output rows and restarts.
  virtual void OutputReached() {}
  virtual long steps() const = 0;
  virtual long rhs_evaluations() const = 0;
  // A failure the method recovered from since its last restart (a non-finite derivative at a
  // trial point), or null: the likely cause when the steps then shrink to nothing.
  virtual std::exception_ptr recent_failure() const { return nullptr; }
};

// The stepper of `s.solver` for `num_states` states; `max_step` bounds the variable-step
// methods' steps (kInfinity: unbounded).
std::unique_ptr<Stepper> MakeStepper(const SimulationSettings& s, int num_states, double max_step,
                                     Stepper::Rhs rhs);

// Two instants closer than this are one instant (a grid point and a sample hit computed by
// different multiplications, say): 64 ulp at t, and at 1.
inline double TimeTolerance(double t) {
  return 64 * 2.220446049250313e-16 * (std::abs(t) > 1 ? std::abs(t) : 1.0);
}

}  // namespace wiresim
