// Joining the shards of a sweep (`wiresim sweep --shard I/N`, each into its own directory) into
// one directory whose summary.csv and messages.csv are byte for byte those one process would
// have written: for schedulers without MPI (Slurm job arrays, Kubernetes Jobs).
#pragma once

#include <string>
#include <vector>

#include "engine/sweep_file.h"

namespace wiresim {

// Checks every shard (its inputs.sha256 against the files now, its header against the sweep's,
// no run in two shards, every run of the sweep present) and writes DIR/summary.csv,
// DIR/messages.csv, DIR/inputs.sha256 and the shards' kept runs under DIR/runs/. Throws a
// DiagramError, writing nothing, when a check fails; a std::runtime_error when DIR cannot be
// written. Returns the number of runs merged.
long MergeSweepShards(const SweepFile& sweep, const std::vector<std::string>& shard_dirs,
                      const std::string& dir);

}  // namespace wiresim
