#pragma once
/// The MPI environment of one `dribble` process, created once in main():
/// MPI_Init on construction, MPI_Finalize on destruction, and the rank, size
/// and collectives of MPI_COMM_WORLD as a ProcessGroup.
///
/// MPI is initialised only when an MPI launcher started the process (mpirun
/// sets OMPI_COMM_WORLD_SIZE, PMIx launchers PMIX_RANK, others PMI_RANK),
/// by the plug-in libdribble_mpi.so (cli/mpi_world.h), loaded then from
/// beside the executable (or ../lib/dribble/ when installed). A plain
/// `dribble ...` never loads MPI: it needs no MPI runtime at all and starts
/// without Open MPI's libraries. Built without MPI (CMake DRIBBLE_MPI=OFF) the
/// session is always a group of one, and refuses a launch of several ranks,
/// which would otherwise run the whole command once per rank.
#include <memory>
#include <string>
#include <vector>

#include "cli/mpi_world.h"
#include "cli/process_group.h"

namespace dribble {

class MpiSession final : public ProcessGroup {
 public:
  /// Throws std::runtime_error when launched as several ranks by a build
  /// without MPI, when the plug-in cannot be loaded, or when MPI_Init fails.
  MpiSession(int* argc, char*** argv);
  ~MpiSession() override;
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::vector<std::string> GatherToRoot(const std::string& bytes) const override;
  std::string Broadcast(const std::string& bytes) const override;

  /// Ends every rank with `code` (MPI_Abort): for an error on one rank that
  /// would leave the others waiting in a collective. Returns (does nothing)
  /// in a group of one.
  void Abort(int code) const;

  /// Whether this build can run on several ranks.
  static bool Supported();

 private:
  std::unique_ptr<MpiWorld> world_;  // null: a group of one, MPI never loaded
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace dribble
