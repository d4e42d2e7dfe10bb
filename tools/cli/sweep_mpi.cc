#include "tools/cli/sweep_mpi.h"

#include "engine/simulator.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

#ifdef WIRESIM_HAVE_MPI
#include <mpi.h>
#endif

namespace wiresim::cli {

namespace {

// The number of ranks mpirun (OpenMPI, MPICH/PMI, Slurm's srun) says it started, or 1.
int LaunchedRanks() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* v = std::getenv(var)) return std::max(1, std::atoi(v));
  return 1;
}

#ifdef WIRESIM_HAVE_MPI

constexpr int kResultTag = 1;  // rank > 0 -> 0: {run, status, summary length} + rows
constexpr int kRunTag = 2;     // 0 -> rank > 0: the next run, or -1 (stop)
constexpr std::int64_t kFirstRequest = -1, kLeaving = -2;

void SendResult(std::int64_t run, const RunResult* r, const SweepFile& sweep) {
  std::string summary = r ? SummaryRow(sweep, *r) : "", message = r ? MessageRow(*r) : "";
  std::vector<char> buf(3 * sizeof(std::int64_t) + summary.size() + message.size());
  const std::int64_t head[3] = {run, r ? static_cast<std::int64_t>(r->status) : 0,
                                static_cast<std::int64_t>(summary.size())};
  std::memcpy(buf.data(), head, sizeof head);
  std::memcpy(buf.data() + sizeof head, summary.data(), summary.size());
  std::memcpy(buf.data() + sizeof head + summary.size(), message.data(), message.size());
  MPI_Send(buf.data(), static_cast<int>(buf.size()), MPI_BYTE, 0, kResultTag, MPI_COMM_WORLD);
}

#endif

}  // namespace

#ifdef WIRESIM_HAVE_MPI

MpiWorld StartMpi() {
  MpiWorld world;
  if (LaunchedRanks() <= 1) return world;
  MPI_Init(nullptr, nullptr);
  MPI_Comm_rank(MPI_COMM_WORLD, &world.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &world.size);
  if (!world.active()) MPI_Finalize();
  return world;
}

void StopMpi() {
  int started = 0, finished = 0;
  MPI_Initialized(&started);
  MPI_Finalized(&finished);
  if (started && !finished) MPI_Finalize();
}

void AbortMpi(int status) {
  MPI_Abort(MPI_COMM_WORLD, status);
  std::exit(status);
}

bool ServeRank0(const SweepRunner& runner, const std::string& output_dir,
                const volatile std::sig_atomic_t* interrupt) {
  SweepWorker worker;
  std::int64_t done = kFirstRequest;
  RunResult result;
  bool have = false;
  while (true) {
    SendResult(have ? done : kFirstRequest, have ? &result : nullptr, runner.sweep());
    std::int64_t next = -1;
    MPI_Recv(&next, 1, MPI_INT64_T, 0, kRunTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (next < 0) return true;
    try {
      result = runner.Run(next, interrupt, &worker);
    } catch (const InterruptedError&) {
      SendResult(kLeaving, nullptr, runner.sweep());
      return false;
    }
    if (result.kept) result.kept->WriteCsv(output_dir + "/runs/" + std::to_string(next));
    done = next;
    have = true;
  }
}

bool MpiDispatcher::HandleOne(bool block, const std::function<long()>& take) {
  MPI_Status st;
  int flag = 1;
  if (block) {
    MPI_Probe(MPI_ANY_SOURCE, kResultTag, MPI_COMM_WORLD, &st);
  } else {
    MPI_Iprobe(MPI_ANY_SOURCE, kResultTag, MPI_COMM_WORLD, &flag, &st);
  }
  if (!flag) return false;
  int bytes = 0;
  MPI_Get_count(&st, MPI_BYTE, &bytes);
  std::vector<char> buf(static_cast<size_t>(bytes));
  MPI_Recv(buf.data(), bytes, MPI_BYTE, st.MPI_SOURCE, kResultTag, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  std::int64_t head[3];
  std::memcpy(head, buf.data(), sizeof head);
  if (head[0] == kLeaving) {
    --active_;
    return true;
  }
  if (head[0] >= 0) {
    const char* text = buf.data() + sizeof head;
    const size_t summary = static_cast<size_t>(head[2]);
    on_rows_(head[0], static_cast<RunStatus>(head[1]), std::string(text, summary),
             std::string(text + summary, buf.size() - sizeof head - summary));
  }
  const std::int64_t next = take();
  MPI_Send(&next, 1, MPI_INT64_T, st.MPI_SOURCE, kRunTag, MPI_COMM_WORLD);
  if (next < 0) --active_;
  return true;
}

void MpiDispatcher::Serve(const std::function<long()>& take) {
  while (active_ > 0 && HandleOne(false, take)) {
  }
}

void MpiDispatcher::Finish() {
  while (active_ > 0) HandleOne(true, [] { return -1L; });
}

#else  // no MPI at build time

MpiWorld StartMpi() {
  if (LaunchedRanks() > 1)
    throw std::runtime_error(
        "this wiresim was built without MPI, but mpirun started several copies (each would "
        "run the whole sweep into the same directory); build with libopenmpi-dev installed, "
        "or run shards (--shard I/N) and wiresim sweep-merge");
  return {};
}
void StopMpi() {}
void AbortMpi(int status) { std::exit(status); }
bool ServeRank0(const SweepRunner&, const std::string&, const volatile std::sig_atomic_t*) {
  return true;
}
void MpiDispatcher::Serve(const std::function<long()>&) {}
void MpiDispatcher::Finish() {}
bool MpiDispatcher::HandleOne(bool, const std::function<long()>&) { return false; }

#endif

}  // namespace wiresim::cli
