// `wiresim sweep`: the runs of a sweep file on all cores, one summary row per run.
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <thread>

#include "engine/diagnostics.h"
#include "engine/sweep_executor.h"
#include "engine/sweep_output.h"
#include "engine/sweep_runner.h"
#include "tools/cli/commands.h"
#include "tools/cli/sweep_mpi.h"

namespace wiresim::cli {

namespace {

volatile std::sig_atomic_t g_sweep_interrupt = 0;
extern "C" void OnSweepSignal(int sig) { g_sweep_interrupt = sig; }

std::string Duration(double seconds) {
  long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, s / 60 % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  }
  return buf;
}

// Runs done of total, failures, ETA; on stderr, redrawn at most ten times a second.
class SweepProgress {
 public:
  SweepProgress(long total, long already) : total_(total), already_(already) {}
  void Count(RunStatus s) {
    ++done_;
    if (s == RunStatus::kFailed || s == RunStatus::kInvalid) ++failed_;
  }
  void Draw() {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const long done = already_ + done_;
    const double f = total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 1;
    const int filled = static_cast<int>(f * 30);
    std::string eta =
        done_ > 0
            ? Duration(elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done))
            : "?";
    std::fprintf(stderr, "\r[%.*s%*s] %ld/%ld runs, %ld failed, ETA %s   ", filled,
                 "##############################", 30 - filled, "", done, total_, failed_,
                 eta.c_str());
    drawn_ = true;
  }
  void Clear() {
    if (drawn_) std::fprintf(stderr, "\r%*s\r", 78, "");
  }
  long failed() const { return failed_; }

 private:
  long total_, already_, done_ = 0, failed_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  bool drawn_ = false;
};

bool ParseShard(const std::string& text, long* index, long* count) {
  const size_t slash = text.find('/');
  if (slash == std::string::npos) return false;
  try {
    size_t used = 0;
    *index = std::stol(text.substr(0, slash), &used);
    if (used != slash) return false;
    *count = std::stol(text.substr(slash + 1), &used);
    if (used != text.size() - slash - 1) return false;
  } catch (const std::exception&) {
    return false;
  }
  return *count >= 1 && *index >= 0 && *index < *count;
}

int DryRun(const SweepFile& sweep, long shard, long shards) {
  for (long i = 0; i < sweep.total_runs(); ++i)
    if (i % shards == shard) std::cout << DryRunLine(sweep, MakeRunPoint(sweep, i)) << "\n";
  return 0;
}

// An error on one rank of several: rank 0 words it; every rank ends the whole job, the others
// a moment later, so that rank 0's message comes out first.
int FailRank(const MpiWorld& mpi, int status) {
  if (!mpi.active()) return status;
  if (mpi.rank > 0) std::this_thread::sleep_for(std::chrono::seconds(1));
  AbortMpi(status);
}

int SweepOnRank(const SweepArgs& args, const MpiWorld& mpi, long shard, long shards) {
  // Under MPI each rank runs one worker thread unless told otherwise.
  const int jobs = args.jobs > 0 ? args.jobs
                   : mpi.active()
                       ? 1
                       : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  try {
    const SweepFile sweep = LoadSweepFile(args.sweep);
    SweepRunner runner(sweep);
    runner.Validate();
    if (args.dry_run) return mpi.rank == 0 ? DryRun(sweep, shard, shards) : 0;
    if (mpi.rank > 0) {
      std::signal(SIGINT, OnSweepSignal);
      std::signal(SIGTERM, OnSweepSignal);
      return ServeRank0(runner, args.output_dir, &g_sweep_interrupt)
                 ? 0
                 : 128 + static_cast<int>(g_sweep_interrupt);
    }

    // Before the output is opened: a signal from here on ends the sweep at its first run with
    // the summary written whole, never by the default action half way through Begin.
    std::signal(SIGINT, OnSweepSignal);
    std::signal(SIGTERM, OnSweepSignal);
    auto expected = [shard, shards](long run) { return run % shards == shard; };
    SweepOutput output(sweep, args.output_dir, expected);
    if (args.resume) output.LoadExisting();
    output.Begin();
    output.WriteDigests(runner.InputPaths());

    std::vector<long> todo;
    for (long i = 0; i < sweep.total_runs(); ++i)
      if (expected(i) && !output.Done(i)) todo.push_back(i);
    SweepProgress progress(sweep.total_runs() / shards + (shard < sweep.total_runs() % shards),
                           output.done_count());
    const bool bar = !args.quiet && isatty(STDERR_FILENO);
    ExecuteOptions options;
    options.jobs = jobs;
    options.rebind = !args.recompile;
    options.interrupt = &g_sweep_interrupt;
    options.tick = [&progress, &output, bar] {
      output.FlushIfDue();
      if (bar) progress.Draw();
    };
    MpiDispatcher dispatcher(
        mpi.size, [&](long run, RunStatus status, std::string summary, std::string message,
                      const std::vector<std::string>& files_read) {
          progress.Count(status);
          output.AddRows(run, std::move(summary), std::move(message), files_read);
        });
    if (mpi.active())
      options.serve = [&dispatcher](const std::function<long()>& take) { dispatcher.Serve(take); };
    bool complete = ExecuteRuns(runner, todo, options, [&](RunResult r) {
      progress.Count(r.status);
      output.Add(r);
    });
    if (mpi.active()) {
      dispatcher.Finish();
      complete = complete && !dispatcher.lost();  // a rank stopped with runs it held
    }
    output.Finish();
    // Diagram files a run's values named (a grid over a subsystem's file) were read too.
    output.WriteDigests(runner.InputPaths());
    if (bar) progress.Clear();
    if (!complete) {
      std::cerr << "wiresim: sweep interrupted; " << args.output_dir
                << "/summary.csv holds the runs done (--resume finishes the sweep)\n";
      return g_sweep_interrupt ? 128 + static_cast<int>(g_sweep_interrupt) : 1;
    }
    if (!args.quiet)
      std::cerr << "wiresim: " << todo.size() << " run" << (todo.size() == 1 ? "" : "s")
                << " carried out, " << progress.failed() << " failed or invalid; summary in "
                << args.output_dir << "/summary.csv\n";
    return 0;
  } catch (const DiagramError& e) {
    return FailRank(mpi, mpi.rank == 0 ? ReportDiagramError(e) : 2);
  } catch (const std::exception& e) {
    if (mpi.rank == 0) std::cerr << "wiresim: error: " << e.what() << "\n";
    return FailRank(mpi, 1);
  }
}

}  // namespace

int Sweep(const SweepArgs& args) {
  long shard = 0, shards = 1;
  if (!args.shard.empty() && !ParseShard(args.shard, &shard, &shards)) {
    std::cerr << "wiresim: error: --shard expects I/N with 0 <= I < N, got '" << args.shard
              << "'\n";
    return 2;
  }
  MpiWorld mpi;
  try {
    mpi = StartMpi();
  } catch (const std::exception& e) {
    std::cerr << "wiresim: error: " << e.what() << "\n";
    return 2;
  }
  const int status = SweepOnRank(args, mpi, shard, shards);
  StopMpi();
  return status;
}

}  // namespace wiresim::cli
