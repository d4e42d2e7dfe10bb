// `wiresim sweep-merge`: the shards of a sweep (each `--shard I/N` into its own directory)
// joined into one directory, byte for byte what one process writes.
#include <iostream>

#include "engine/diagnostics.h"
#include "engine/sweep_merge.h"
#include "tools/cli/commands.h"

namespace wiresim::cli {

int SweepMerge(const SweepMergeArgs& args) {
  try {
    const SweepFile sweep = LoadSweepFile(args.sweep);
    const long runs = MergeSweepShards(sweep, args.shard_dirs, args.output_dir);
    if (!args.quiet)
      std::cerr << "wiresim: " << runs << " run" << (runs == 1 ? "" : "s") << " from "
                << args.shard_dirs.size() << " shard" << (args.shard_dirs.size() == 1 ? "" : "s")
                << "; summary in " << args.output_dir << "/summary.csv\n";
    return 0;
  } catch (const DiagramError& e) {
    return ReportDiagramError(e);
  } catch (const std::exception& e) {
    std::cerr << "wiresim: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace wiresim::cli
