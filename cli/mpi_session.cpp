#include "cli/mpi_session.h"

#include <climits>
#include <cstdlib>
#include <stdexcept>

#ifdef DRIBBLE_HAVE_MPI
#include <mpi.h>
#endif

namespace dribble {

namespace {

// The number of ranks an MPI launcher announced in the environment, 0 when
// none started this process (or it announced no size).
int LaunchedRanks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    if (const char* value = std::getenv(name)) return std::atoi(value);
  }
  return 0;
}

bool LaunchedByMpi() {
  return LaunchedRanks() > 0 || std::getenv("PMIX_RANK") != nullptr ||
         std::getenv("PMI_RANK") != nullptr;
}

#ifdef DRIBBLE_HAVE_MPI
void Check(int rc, const char* call) {
  // MPI's default error handler aborts first; this covers a handler that returns.
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string(call) + " failed");
}
#endif

}  // namespace

#ifdef DRIBBLE_HAVE_MPI

bool MpiSession::Supported() { return true; }

MpiSession::MpiSession(int* argc, char*** argv) {
  if (!LaunchedByMpi()) return;
  Check(MPI_Init(argc, argv), "MPI_Init");
  initialized_ = true;
  Check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
  Check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
}

MpiSession::~MpiSession() {
  if (initialized_) MPI_Finalize();
}

std::vector<std::string> MpiSession::GatherToRoot(const std::string& bytes) const {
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
    messages.push_back(all.substr(static_cast<std::size_t>(offsets[r]),
                                  static_cast<std::size_t>(counts[r])));
  }
  return messages;
}

std::string MpiSession::Broadcast(const std::string& bytes) const {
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

void MpiSession::Abort(int code) const {
  if (size_ > 1) MPI_Abort(MPI_COMM_WORLD, code);
}

#else  // built without MPI: always a group of one

bool MpiSession::Supported() { return false; }

MpiSession::MpiSession(int*, char***) {
  if (LaunchedRanks() > 1) {
    throw std::runtime_error(
        "this dribble was built without MPI (CMake DRIBBLE_MPI=OFF): run it without mpirun, "
        "or rebuild with libopenmpi-dev installed");
  }
}

MpiSession::~MpiSession() = default;

std::vector<std::string> MpiSession::GatherToRoot(const std::string& bytes) const {
  return {bytes};
}

std::string MpiSession::Broadcast(const std::string& bytes) const { return bytes; }

void MpiSession::Abort(int) const {}

#endif

}  // namespace dribble
