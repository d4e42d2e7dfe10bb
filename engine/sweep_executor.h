// Runs of a sweep on worker threads. Results come back on the calling thread, in the order the
// runs finish (the SweepOutput puts them in run order); nothing of a run depends on which
// thread carried it out.
#pragma once

#include <csignal>
#include <functional>
#include <vector>

#include "engine/sweep_runner.h"

namespace wiresim {

struct ExecuteOptions {
  int jobs = 1;
  // Each worker thread compiles the diagram once and re-binds it per run (engine/rebind.h);
  // false compiles every run anew (the same results, slower: a check of re-binding).
  bool rebind = true;
  // Set by a signal handler: running runs stop (their results are dropped), no new one starts.
  const volatile std::sig_atomic_t* interrupt = nullptr;
  // Called on the calling thread about ten times a second (progress bars).
  std::function<void()> tick;
  // Called on the calling thread about every millisecond while the workers run (an MPI rank 0
  // answering other ranks): `take` hands out the next run not yet taken (-1: none is left),
  // from the same queue as the worker threads.
  std::function<void(const std::function<long()>& take)> serve;
};

// Carries out `runs`. Returns false when interrupted (every result handed over is complete).
bool ExecuteRuns(const SweepRunner& runner, const std::vector<long>& runs,
                 const ExecuteOptions& options, const std::function<void(RunResult)>& on_result);

}  // namespace wiresim
