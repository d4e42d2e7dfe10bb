// The benchmark loops written by hand on CVODE, as a user would without wiresim: one
// right-hand-side function over a flat state vector, BDF with the dense linear solver, one
// step at a time to the stop time, the state interpolated at every point of the output grid.
// The same CVODE settings as the engine's (rel_tol, abs_tol, 100,000 steps, one-step mode).
#pragma once

#include <cstdio>

namespace wiresim::bench {

struct HandRun {
  long steps = 0;
  long rhs_evaluations = 0;  // including the finite-difference Jacobian's
  double checksum = 0;       // sum of the loop's output over the grid (keeps the work alive)
};

// A 4-state linear plant (two masses on springs) under a PID with derivative filter, a unit
// reference, 10 s, output grid 0.01 s: bench/engine_overhead_bench.cc's pid4 diagram.
HandRun RunPid4ByHand();

// The TWBMR under the two PIDs of bench/twbmr_pid_loop.yaml, 5 s, grid 0.01 s. With `csv`,
// every grid row (time, x, theta, Va) is written to it as `wiresim run` writes its Scope.
HandRun RunTwbmrPidByHand(std::FILE* csv = nullptr);

}  // namespace wiresim::bench
