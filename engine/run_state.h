// The mutable state of one run that every block context points into.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace wiresim {

class DenseOutput;  // engine/stepper.h

struct RunState {
  double time = 0;
  const double* x = nullptr;    // continuous states of the whole diagram
  double* x_mutable = nullptr;  // non-null only where blocks may reset states (start, events)
  double* xdot = nullptr;       // derivatives, during CalcDerivatives
  bool major = false;
  // The state anywhere inside the last accepted step (set by the event loop; null before the
  // first step): for blocks that keep a history finer than the step ends.
  DenseOutput* dense_output = nullptr;
  // Where blocks report events (Context::ReportEvent): set by the event loop when the run
  // keeps an event log, else empty.
  std::function<void(int block, const std::string& event, const std::string& detail)> report_event;
  bool event = false;                     // during the major pass at an event (or the start)
  double rel_tol = 1e-6, abs_tol = 1e-8;  // the solver's, for blocks that keep a history
  std::vector<char> rate_hit;  // per sample rate: does it hit now (during a hit's output pass)

  // Stop requests, collected during a major step.
  bool stop_requested = false;
  bool stop_is_failure = false;
  std::string stop_message;
  int stop_block = -1;
};

}  // namespace wiresim
