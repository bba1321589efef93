#include "cli/mpi_session.h"

#include <cstdlib>
#include <stdexcept>

#include "optim/plugin_loader.h"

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

// libdribble_mpi.so beside the executable (the build tree) or in
// ../lib/dribble/ (an installation). No RTLD_DEEPBIND: Open MPI's memory
// hooks do not survive it (free(): invalid pointer at the first collective).
// The dummy MPI_Init of the sequential MUMPS that Debian's Ipopt links
// cannot shadow libmpi's either: the Ipopt plug-in is loaded RTLD_LOCAL
// (optim/ipopt_backend.cpp), so its symbols never enter the global scope.
MpiWorld* LoadWorld(int* argc, char*** argv) {
  const std::string dir = ExecutableDirectory();
  std::string errors;
  // Never closed: MPI's own exit handlers live in the libraries it loaded.
  using Create = decltype(&dribble_mpi_world_create);
  const auto create = reinterpret_cast<Create>(LoadPluginSymbol(
      {dir + "libdribble_mpi.so", dir + DRIBBLE_MPI_PLUGIN_RELATIVE_DIR "/libdribble_mpi.so"},
      "dribble_mpi_world_create", &errors));
  if (create != nullptr) {
    char error[512] = "";
    MpiWorld* world = create(argc, argv, error, sizeof error);
    if (world == nullptr) throw std::runtime_error(error);
    return world;
  }
  throw std::runtime_error("launched by an MPI launcher, but the MPI plug-in could not be loaded:" +
                           errors);
}
#endif

}  // namespace

#ifdef DRIBBLE_HAVE_MPI

bool MpiSession::Supported() { return true; }

MpiSession::MpiSession(int* argc, char*** argv) {
  if (!LaunchedByMpi()) return;
  world_.reset(LoadWorld(argc, argv));
  rank_ = world_->rank();
  size_ = world_->size();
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

#endif

MpiSession::~MpiSession() = default;  // the world's destructor calls MPI_Finalize

std::vector<std::string> MpiSession::GatherToRoot(const std::string& bytes) const {
  return world_ ? world_->GatherToRoot(bytes) : std::vector<std::string>{bytes};
}

std::string MpiSession::Broadcast(const std::string& bytes) const {
  return world_ ? world_->Broadcast(bytes) : bytes;
}

void MpiSession::Abort(int code) const {
  if (world_) world_->Abort(code);
}

}  // namespace dribble
