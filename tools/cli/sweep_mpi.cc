#include "tools/cli/sweep_mpi.h"

#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <stdexcept>
#include <thread>
#include <vector>

#include "engine/simulator.h"
#include "tools/cli/mpi/mpi_ops.h"

namespace wiresim::cli {

int LaunchedRanks() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* v = std::getenv(var)) return std::max(1, std::atoi(v));
  return 1;
}

namespace {

const WiresimMpiOps* g_mpi = nullptr;  // the loaded module, once StartMpi found several ranks

#ifdef WIRESIM_MPI_MODULE

// The module lives next to the executable (the build directory, or an installed bin/).
std::string ModulePath() {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  return (error ? std::filesystem::path(WIRESIM_MPI_MODULE)
                : exe.parent_path() / WIRESIM_MPI_MODULE)
      .string();
}

const WiresimMpiOps* LoadMpiModule() {
  const std::string path = ModulePath();
  // RTLD_GLOBAL: OpenMPI loads its own components later, which look for libmpi's symbols.
  void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
  const char* why = module ? nullptr : dlerror();
  auto ops_of = module
                    ? reinterpret_cast<WiresimMpiOpsFunction>(dlsym(module, WIRESIM_MPI_OPS_SYMBOL))
                    : nullptr;
  const WiresimMpiOps* ops = ops_of ? ops_of() : nullptr;
  if (ops == nullptr || ops->version != WIRESIM_MPI_OPS_VERSION)
    throw std::runtime_error(
        "mpirun started several copies of wiresim, but its MPI module " + path +
        (why ? " cannot be loaded (" + std::string(why) + ")" : " is not this wiresim's") +
        "; each copy would run the whole sweep into the same directory. Rebuild wiresim "
        "(CMake targets wiresim_mpi and wiresim_mpi_executable), or run shards (--shard I/N) and "
        "wiresim sweep-merge");
  return ops;
}

#else  // no MPI at build time

const WiresimMpiOps* LoadMpiModule() {
  throw std::runtime_error(
      "this wiresim was built without MPI, but mpirun started several copies (each would "
      "run the whole sweep into the same directory); build with libopenmpi-dev installed, "
      "or run shards (--shard I/N) and wiresim sweep-merge");
}

#endif

// rank > 0 -> 0: {run, status, summary length, message length}, the rows, then the run's
// RunResult::files_read, each ending in a newline.
constexpr int kResultTag = 1;
constexpr int kRunTag = 2;  // 0 -> rank > 0: the next run, or -1 (stop)
// A message to rank 0 is a run's result (run >= 0) or a request without one; every one but
// kLeaving is answered with one run (or -1). kLeaving: the rank asks for nothing more.
constexpr std::int64_t kRequest = -1, kLeaving = -2;
// Runs a rank asks for ahead: with two, the answer to "next" arrives while it computes the
// run it holds, so it never waits for rank 0 between runs.
constexpr int kRunsAhead = 2;

void SendResult(std::int64_t run, const RunResult* r, const SweepFile& sweep) {
  std::string summary = r ? SummaryRow(sweep, *r) : "", message = r ? MessageRow(*r) : "";
  std::string files;
  if (r)
    for (const std::string& f : r->files_read) files += f + "\n";
  const std::int64_t head[4] = {run, r ? static_cast<std::int64_t>(r->status) : 0,
                                static_cast<std::int64_t>(summary.size()),
                                static_cast<std::int64_t>(message.size())};
  std::vector<char> buf(sizeof head + summary.size() + message.size() + files.size());
  char* at = buf.data();
  std::memcpy(at, head, sizeof head);
  std::memcpy(at += sizeof head, summary.data(), summary.size());
  std::memcpy(at += summary.size(), message.data(), message.size());
  std::memcpy(at + message.size(), files.data(), files.size());
  g_mpi->send(buf.data(), static_cast<int>(buf.size()), 0, kResultTag);
}

// Waits for a message without spinning: OpenMPI's blocking calls poll a core at 100 % while
// they wait, which on a machine with as many ranks as cores takes the core from a worker.
// Short sleeps first (an answer usually comes within a millisecond), then up to 1 ms.
void WaitForMessage(int source, int tag, int* from, int* bytes) {
  auto pause = std::chrono::microseconds(20);
  while (!g_mpi->iprobe(source, tag, from, bytes)) {
    std::this_thread::sleep_for(pause);
    pause = std::min(2 * pause, std::chrono::microseconds(1000));
  }
}

std::int64_t ReceiveRun() {
  int from = 0, bytes = 0;
  WaitForMessage(0, kRunTag, &from, &bytes);
  std::int64_t next = -1;
  g_mpi->recv(&next, sizeof next, 0, kRunTag);
  return next;
}

}  // namespace

MpiWorld StartMpi() {
  MpiWorld world;
  if (LaunchedRanks() <= 1) return world;
  g_mpi = LoadMpiModule();
  if (g_mpi->init(&world.rank, &world.size) != 0)
    throw std::runtime_error("MPI_Init_thread failed");
  if (!world.active()) g_mpi->finalize();
  return world;
}

void StopMpi() {
  if (g_mpi) g_mpi->finalize();
}

void AbortMpi(int status) {
  if (g_mpi) g_mpi->abort(status);
  std::exit(status);
}

bool ServeRank0(const SweepRunner& runner, const std::string& output_dir,
                const volatile std::sig_atomic_t* interrupt) {
  SweepWorker worker;
  std::deque<std::int64_t> runs;  // handed to this rank, not yet carried out
  int asked = 0;                  // messages rank 0 has not answered yet
  for (int i = 0; i < kRunsAhead; ++i, ++asked) SendResult(kRequest, nullptr, runner.sweep());
  int from = 0, bytes = 0;
  bool interrupted = false;
  while (!interrupted) {
    // Every answer that has arrived; wait for one only when there is nothing to run.
    while (asked > 0 && (runs.empty() || g_mpi->iprobe(0, kRunTag, &from, &bytes))) {
      const std::int64_t next = ReceiveRun();
      --asked;
      if (next >= 0) runs.push_back(next);
    }
    if (runs.empty()) break;  // rank 0 answered every request with "stop"
    const std::int64_t run = runs.front();
    runs.pop_front();
    try {
      const RunResult result = runner.Run(run, interrupt, &worker);
      if (result.kept) result.kept->WriteCsv(output_dir + "/runs/" + std::to_string(run));
      SendResult(run, &result, runner.sweep());
      ++asked;
    } catch (const InterruptedError&) {
      interrupted = true;
    }
  }
  for (; asked > 0; --asked) ReceiveRun();  // so that no answer is left in flight
  SendResult(kLeaving, nullptr, runner.sweep());
  return !interrupted;
}

MpiDispatcher::MpiDispatcher(int size, OnRows on_rows)
    : active_(size - 1), handed_(static_cast<size_t>(size), 0), on_rows_(std::move(on_rows)) {}

bool MpiDispatcher::HandleOne(bool block, const std::function<long()>& take) {
  int from = 0, bytes = 0;
  if (block) {
    WaitForMessage(-1, kResultTag, &from, &bytes);
  } else if (!g_mpi->iprobe(-1, kResultTag, &from, &bytes)) {
    return false;
  }
  std::vector<char> buf(static_cast<size_t>(bytes));
  g_mpi->recv(buf.data(), bytes, from, kResultTag);
  std::int64_t head[4];
  std::memcpy(head, buf.data(), sizeof head);
  long& handed = handed_[static_cast<size_t>(from)];
  if (head[0] == kLeaving) {
    --active_;
    if (handed > 0) lost_ = true;  // it was interrupted: its runs are not in the summary
    return true;
  }
  if (head[0] >= 0) {
    --handed;
    const char* text = buf.data() + sizeof head;
    const size_t summary = static_cast<size_t>(head[2]), message = static_cast<size_t>(head[3]);
    std::vector<std::string> files;
    const char* end = buf.data() + buf.size();
    for (const char* f = text + summary + message; f < end;) {
      const char* nl = std::find(f, end, '\n');
      files.emplace_back(f, nl);
      f = nl + 1;
    }
    on_rows_(head[0], static_cast<RunStatus>(head[1]), std::string(text, summary),
             std::string(text + summary, message), files);
  }
  const std::int64_t next = take();
  g_mpi->send(&next, sizeof next, from, kRunTag);
  if (next >= 0) ++handed;
  return true;
}

void MpiDispatcher::Serve(const std::function<long()>& take) {
  while (active_ > 0 && HandleOne(false, take)) {
  }
}

void MpiDispatcher::Finish() {
  while (active_ > 0) HandleOne(true, [] { return -1L; });
}

}  // namespace wiresim::cli
