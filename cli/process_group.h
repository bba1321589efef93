#pragma once
/// The processes one command is spread over: the MPI ranks of an `mpirun`
/// launch, else this process alone. Commands see only this interface, so the
/// cli library stays free of MPI; the executable hands them its MpiSession
/// (cli/mpi_session.h), tests and library users the single process below.
#include <string>
#include <vector>

namespace dribble {

class ProcessGroup {
 public:
  virtual ~ProcessGroup() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  bool root() const { return rank() == 0; }
  /// Collective (every rank calls it): rank 0 gets every rank's bytes in
  /// rank order, its own first; the other ranks get an empty vector.
  virtual std::vector<std::string> GatherToRoot(const std::string& bytes) const = 0;
  /// Collective: every rank returns rank 0's `bytes` (the others' are ignored).
  virtual std::string Broadcast(const std::string& bytes) const = 0;
};

/// A group of one process: gather and broadcast hand back what they get.
class SingleProcess final : public ProcessGroup {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  std::vector<std::string> GatherToRoot(const std::string& bytes) const override { return {bytes}; }
  std::string Broadcast(const std::string& bytes) const override { return bytes; }
};

}  // namespace dribble
