#pragma once
/// The boundary between the dribble executable and its MPI plug-in
/// (libdribble_mpi.so, cli/mpi_world.cpp): MPI_COMM_WORLD as a
/// ProcessGroup. The executable does not link MPI; MpiSession loads the
/// plug-in only when an MPI launcher started the process, so a plain
/// command does not pay for loading Open MPI's libraries (about 1.5 ms of
/// the start-up, docs/performance.md).
#include "cli/process_group.h"

namespace dribble {

class MpiWorld : public ProcessGroup {
 public:
  /// Ends every rank with `code` (MPI_Abort).
  virtual void Abort(int code) const = 0;
};

}  // namespace dribble

/// The plug-in's one entry point: MPI_Init and the world (delete it to
/// MPI_Finalize), or nullptr with a message in `error` (`error_size` bytes).
extern "C" dribble::MpiWorld* dribble_mpi_world_create(int* argc, char*** argv, char* error,
                                                       int error_size);
