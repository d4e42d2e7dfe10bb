// CvodeIntegrator's statistics: the right-hand-side evaluations it reports are the calls of f
// it made, over any number of Resets.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/cvode_integrator.h"

namespace wiresim {
namespace {

struct Counted {
  long calls = 0;
};

// x' = -x (every component), counting the calls.
int Decay(void* user, double /*t*/, const double* x, double* xdot) {
  ++static_cast<Counted*>(user)->calls;
  for (int i = 0; i < 3; ++i) xdot[i] = -x[i];
  return 0;
}

// Integrates to `t_end` from `t` in one-steps, and returns where it got.
double StepTo(CvodeIntegrator& cvode, double t, double t_end) {
  while (t < t_end) {
    if (cvode.Step(t_end, &t) < 0) ADD_FAILURE() << "CVODE failed at t = " << t;
  }
  return t;
}

// CVodeReInit zeroes CVODE's own count of f but not the linear solver's count of the
// difference-quotient Jacobian's columns (that one is zeroed at the next CVode call): a Reset
// with no step after it (the simulator's at the stop time) counted those columns twice, so
// `wiresim run` reported 382 evaluations where the o1-style loop made 342.
TEST(CvodeCounts, RhsEvaluationsAreTheCallsOfTheRightHandSide) {
  SimulationSettings s;  // bdf, dense Jacobian by differences
  Counted counted;
  CvodeIntegrator cvode(3, 0, s, Decay, &counted, nullptr);
  const double x0[3] = {1, 2, 3};
  cvode.Reset(0, x0);
  double t = StepTo(cvode, 0, 1);
  EXPECT_NEAR(cvode.state()[0], std::exp(-1.0), 1e-5);
  EXPECT_EQ(cvode.rhs_evaluations(), counted.calls);
  cvode.Reset(t, cvode.state());  // a restart, as at an event
  EXPECT_EQ(cvode.rhs_evaluations(), counted.calls);
  t = StepTo(cvode, t, 2);
  EXPECT_EQ(cvode.rhs_evaluations(), counted.calls);
  cvode.Reset(t, cvode.state());  // the last one: no step follows
  EXPECT_EQ(cvode.rhs_evaluations(), counted.calls);
  EXPECT_GT(counted.calls, 10);
}

}  // namespace
}  // namespace wiresim
