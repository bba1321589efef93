#include "cli/mpi_session.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <stdexcept>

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
// The folder of this executable (/proc/self/exe), with its trailing '/'.
std::string ExecutableDirectory() {
  std::string path(4096, '\0');
  const ssize_t n = readlink("/proc/self/exe", path.data(), path.size() - 1);
  if (n <= 0) return "./";
  path.resize(static_cast<std::size_t>(n));
  return path.substr(0, path.rfind('/') + 1);
}

// libdribble_mpi.so beside the executable (the build tree) or in
// ../lib/dribble/ (an installation). No RTLD_DEEPBIND: Open MPI's memory
// hooks do not survive it (free(): invalid pointer at the first collective).
// The dummy MPI_Init of the sequential MUMPS that Debian's Ipopt links
// cannot shadow libmpi's either: the Ipopt plug-in is loaded RTLD_LOCAL
// (optim/ipopt_backend.cpp), so its symbols never enter the global scope.
MpiWorld* LoadWorld(int* argc, char*** argv) {
  const std::string dir = ExecutableDirectory();
  std::string errors;
  for (const std::string& path :
       {dir + "libdribble_mpi.so", dir + DRIBBLE_MPI_PLUGIN_RELATIVE_DIR "/libdribble_mpi.so"}) {
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      errors += std::string("\n  ") + dlerror();
      continue;
    }
    // Never closed: MPI's own exit handlers live in the libraries it loaded.
    using Create = decltype(&dribble_mpi_world_create);
    auto create = reinterpret_cast<Create>(dlsym(handle, "dribble_mpi_world_create"));
    if (create == nullptr) throw std::runtime_error("MPI plug-in " + path + ": " + dlerror());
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
