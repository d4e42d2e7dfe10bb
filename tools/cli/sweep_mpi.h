// `mpirun -n K wiresim sweep`: rank 0 writes the output and hands out runs one at a time, from
// the queue its own worker threads take from; every other rank asks for a run, carries it out
// (writing a kept run's CSVs itself, into the shared DIR/runs/), sends back its summary and
// message rows, and asks again. Rows go through rank 0's SweepOutput, so the summary is the one
// `--jobs 1` writes. The MPI calls live in a module next to the executable (wiresim-mpi.so,
// tools/cli/mpi/), loaded only here: no other command loads OpenMPI. Without the module (or
// built without MPI), a process started by mpirun with several ranks refuses to run.
#pragma once

#include <csignal>
#include <functional>
#include <string>
#include <vector>

#include "engine/sweep_runner.h"

namespace wiresim::cli {

struct MpiWorld {
  int rank = 0;
  int size = 1;
  bool active() const { return size > 1; }
};

// The number of ranks mpirun (OpenMPI, MPICH/PMI, Slurm's srun) says it started, or 1.
int LaunchedRanks();

// Loads the MPI module and starts MPI when mpirun (or srun) started this process with more than
// one rank; otherwise returns one rank and loads nothing. Throws std::runtime_error when several
// ranks were started but there is no MPI module (they would all write DIR).
MpiWorld StartMpi();
void StopMpi();
[[noreturn]] void AbortMpi(int status);

// Ranks other than 0: carries out the runs rank 0 hands out until it says stop, holding two at a
// time so that the next one is there when a run ends. Returns false when interrupted.
bool ServeRank0(const SweepRunner& runner, const std::string& output_dir,
                const volatile std::sig_atomic_t* interrupt);

// Rank 0: answers the other ranks.
class MpiDispatcher {
 public:
  using OnRows =
      std::function<void(long run, RunStatus status, std::string summary, std::string message,
                         const std::vector<std::string>& files_read)>;
  MpiDispatcher(int size, OnRows on_rows);
  // Answers every message waiting (ExecuteOptions::serve).
  void Serve(const std::function<long()>& take);
  // After the local workers: waits for every other rank's last rows and tells it to stop.
  void Finish();
  // Whether a rank left (interrupted) with runs it had been handed and not carried out: the
  // summary then misses them, and only --resume completes it.
  bool lost() const { return lost_; }

 private:
  bool HandleOne(bool block, const std::function<long()>& take);
  int active_;                // ranks that have not left
  std::vector<long> handed_;  // by rank: runs handed out, their results not yet back
  bool lost_ = false;
  OnRows on_rows_;
};

}  // namespace wiresim::cli
