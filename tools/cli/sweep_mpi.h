// `mpirun -n K wiresim sweep`: rank 0 writes the output and hands out runs one at a time, from
// the queue its own worker threads take from; every other rank asks for a run, carries it out
// (writing a kept run's CSVs itself, into the shared DIR/runs/), sends back its summary and
// message rows, and asks again. Rows go through rank 0's SweepOutput, so the summary is the one
// `--jobs 1` writes. Built with MPI when CMake finds it (WIRESIM_HAVE_MPI); without, a process
// started by mpirun refuses to run.
#pragma once

#include <csignal>
#include <functional>
#include <string>

#include "engine/sweep_runner.h"

namespace wiresim::cli {

struct MpiWorld {
  int rank = 0;
  int size = 1;
  bool active() const { return size > 1; }
};

// Starts MPI when mpirun (or srun) started this process with more than one rank; otherwise
// returns one rank and leaves MPI alone. Throws std::runtime_error when several ranks were
// started but this wiresim was built without MPI (they would all write DIR).
MpiWorld StartMpi();
void StopMpi();
[[noreturn]] void AbortMpi(int status);

// Ranks other than 0: carries out the runs rank 0 hands out until it says stop. Returns false
// when interrupted.
bool ServeRank0(const SweepRunner& runner, const std::string& output_dir,
                const volatile std::sig_atomic_t* interrupt);

// Rank 0: answers the other ranks.
class MpiDispatcher {
 public:
  using OnRows =
      std::function<void(long run, RunStatus status, std::string summary, std::string message)>;
  MpiDispatcher(int size, OnRows on_rows) : active_(size - 1), on_rows_(std::move(on_rows)) {}
  // Answers every message waiting (ExecuteOptions::serve).
  void Serve(const std::function<long()>& take);
  // After the local workers: waits for every other rank's last rows and tells it to stop.
  void Finish();

 private:
  bool HandleOne(bool block, const std::function<long()>& take);
  int active_;
  OnRows on_rows_;
};

}  // namespace wiresim::cli
