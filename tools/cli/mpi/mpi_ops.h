/* The interface between the wiresim executable and its MPI module (wiresim-mpi.so, built from
 * mpi_module.c next to the executable). The executable links no MPI: it dlopen()s the module
 * only when a launcher started several ranks of `wiresim sweep`, so that every other command
 * (`wiresim run` above all) starts without loading OpenMPI and the seven libraries it brings.
 * Plain C types only; the version changes whenever this table does. */
#ifndef WIRESIM_TOOLS_CLI_MPI_MPI_OPS_H
#define WIRESIM_TOOLS_CLI_MPI_MPI_OPS_H

#ifdef __cplusplus
extern "C" {
#endif

#define WIRESIM_MPI_OPS_VERSION 1
#define WIRESIM_MPI_OPS_SYMBOL "wiresim_mpi_ops"

struct WiresimMpiOps {
  int version; /* WIRESIM_MPI_OPS_VERSION */
  /* MPI_Init_thread (MPI called from the main thread only); 0 on success. */
  int (*init)(int* rank, int* size);
  void (*finalize)(void); /* when initialized and not yet finalized */
  void (*abort)(int status);
  /* Blocking sends and receives of bytes in MPI_COMM_WORLD; 0 on success. */
  int (*send)(const void* data, int bytes, int dest, int tag);
  int (*recv)(void* data, int bytes, int source, int tag);
  /* Whether a message with `tag` from `source` (-1: any rank) has arrived, without waiting; when
   * one has, its source and size in bytes. */
  int (*iprobe)(int source, int tag, int* from, int* bytes);
};

typedef const struct WiresimMpiOps* (*WiresimMpiOpsFunction)(void);

#ifdef __cplusplus
}
#endif

#endif
