/* wiresim-mpi.so: the MPI calls of `mpirun -n K wiresim sweep` (tools/cli/sweep_mpi.cc), in a
 * module the executable loads only under an MPI launcher (mpi_ops.h says why). */
#include <mpi.h>

#include "tools/cli/mpi/mpi_ops.h"

static int Init(int* rank, int* size) {
  int provided = 0;
  if (MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) return 1;
  MPI_Comm_rank(MPI_COMM_WORLD, rank);
  MPI_Comm_size(MPI_COMM_WORLD, size);
  return 0;
}

static void Finalize(void) {
  int started = 0, finished = 0;
  MPI_Initialized(&started);
  MPI_Finalized(&finished);
  if (started && !finished) MPI_Finalize();
}

static void Abort(int status) { MPI_Abort(MPI_COMM_WORLD, status); }

static int Send(const void* data, int bytes, int dest, int tag) {
  return MPI_Send(data, bytes, MPI_BYTE, dest, tag, MPI_COMM_WORLD) != MPI_SUCCESS;
}

static int Recv(void* data, int bytes, int source, int tag) {
  return MPI_Recv(data, bytes, MPI_BYTE, source, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE) !=
         MPI_SUCCESS;
}

static int Iprobe(int source, int tag, int* from, int* bytes) {
  MPI_Status status;
  int flag = 0;
  MPI_Iprobe(source < 0 ? MPI_ANY_SOURCE : source, tag, MPI_COMM_WORLD, &flag, &status);
  if (!flag) return 0;
  *from = status.MPI_SOURCE;
  MPI_Get_count(&status, MPI_BYTE, bytes);
  return 1;
}

static const struct WiresimMpiOps kOps = {
    WIRESIM_MPI_OPS_VERSION, Init, Finalize, Abort, Send, Recv, Iprobe};

__attribute__((visibility("default"))) const struct WiresimMpiOps* wiresim_mpi_ops(void) {
  return &kOps;
}
