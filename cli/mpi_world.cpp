// The MPI plug-in (cli/mpi_world.h): the only code that calls MPI.
#include "cli/mpi_world.h"

#include <mpi.h>

#include <climits>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace dribble {

namespace {

void Check(int rc, const char* call) {
  // MPI's default error handler aborts first; this covers a handler that returns.
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string(call) + " failed");
}

class World final : public MpiWorld {
 public:
  World(int* argc, char*** argv) {
    Check(MPI_Init(argc, argv), "MPI_Init");
    Check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
    Check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
  }
  ~World() override { MPI_Finalize(); }

  int rank() const override { return rank_; }
  int size() const override { return size_; }

  std::vector<std::string> GatherToRoot(const std::string& bytes) const override {
    if (size_ == 1) return {bytes};
    // MPI counts are ints: the sizes first, then one Gatherv of the bytes.
    if (bytes.size() > static_cast<std::size_t>(INT_MAX)) {
      throw std::runtime_error("a rank's message exceeds 2 GiB");
    }
    const int count = static_cast<int>(bytes.size());
    std::vector<int> counts(root() ? size_ : 0);
    Check(MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD),
          "MPI_Gather");
    std::vector<int> offsets(counts.size());
    long long total = 0;
    for (std::size_t r = 0; r < counts.size(); ++r) {
      if (total > INT_MAX) throw std::runtime_error("the gathered messages exceed 2 GiB");
      offsets[r] = static_cast<int>(total);
      total += counts[r];
    }
    std::string all(static_cast<std::size_t>(total), '\0');
    Check(MPI_Gatherv(bytes.data(), count, MPI_BYTE, all.data(), counts.data(), offsets.data(),
                      MPI_BYTE, 0, MPI_COMM_WORLD),
          "MPI_Gatherv");
    std::vector<std::string> messages;
    for (std::size_t r = 0; r < counts.size(); ++r) {
      messages.push_back(
          all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(counts[r])));
    }
    return messages;
  }

  std::string Broadcast(const std::string& bytes) const override {
    if (size_ == 1) return bytes;
    if (root() && bytes.size() > static_cast<std::size_t>(INT_MAX)) {
      throw std::runtime_error("a broadcast message exceeds 2 GiB");
    }
    int count = root() ? static_cast<int>(bytes.size()) : 0;
    Check(MPI_Bcast(&count, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast");
    std::string message = root() ? bytes : std::string(static_cast<std::size_t>(count), '\0');
    Check(MPI_Bcast(message.data(), count, MPI_BYTE, 0, MPI_COMM_WORLD), "MPI_Bcast");
    return message;
  }

  void Abort(int code) const override {
    if (size_ > 1) MPI_Abort(MPI_COMM_WORLD, code);
  }

 private:
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace

}  // namespace dribble

extern "C" dribble::MpiWorld* dribble_mpi_world_create(int* argc, char*** argv, char* error,
                                                       int error_size) {
  try {
    return new dribble::World(argc, argv);
  } catch (const std::exception& e) {
    std::snprintf(error, static_cast<std::size_t>(error_size), "%s", e.what());
    return nullptr;
  }
}
