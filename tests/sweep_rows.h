// A made-up sweep run result for the SweepOutput tests: run `run`, status ok, end time 1, zero
// steps, one metric `x`.
#pragma once

#include "engine/sweep_runner.h"

namespace wiresim::testing {

inline wiresim::RunResult DoneRun(long run, double x) {
  wiresim::RunResult r;
  r.run = run;
  r.end_time = 1;
  r.metrics = {x};
  return r;
}

}  // namespace wiresim::testing
