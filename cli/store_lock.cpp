#include "cli/store_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <ctime>

namespace dribble {

namespace {

// What the lock file says about its holder ("" if it cannot be read).
std::string ReadHolder(int fd) {
  char buffer[512];
  const ssize_t n = ::pread(fd, buffer, sizeof buffer - 1, 0);
  if (n <= 0) return "";
  std::string text(buffer, static_cast<std::size_t>(n));
  while (!text.empty() && (text.back() == '\n' || text.back() == '\0')) text.pop_back();
  return text;
}

}  // namespace

std::string StoreLock::LockPath(const std::string& store_path) { return store_path + ".lock"; }

std::string DescribeThisProcess(const std::string& command) {
  char host[HOST_NAME_MAX + 1] = {};
  if (::gethostname(host, sizeof host - 1) != 0) std::strcpy(host, "?");
  char since[32] = "?";
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  if (::gmtime_r(&now, &utc) != nullptr)
    std::strftime(since, sizeof since, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return "pid " + std::to_string(::getpid()) + " on host " + host + ", since " + since + ": " +
         command;
}

StoreLock::StoreLock(const std::string& store_path, const std::string& holder) {
  const std::string path = LockPath(store_path);
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd_ < 0) {
    throw std::runtime_error("--store " + store_path + ": cannot create the lock file " + path +
                             " (" + std::strerror(errno) + ")");
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const std::string other = ReadHolder(fd_);
    ::close(fd_);
    fd_ = -1;
    throw StoreBusy("--store " + store_path + ": in use by another dribble (" +
                    (other.empty() ? std::string("process unknown") : other) +
                    "); one process writes a store at a time: wait for it to finish, or give "
                    "another --store");
  }
  const std::string text = holder + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, text.data(), text.size(), 0) < 0) {
    // The lock is held all the same; only the message to a second process is poorer.
  }
}

StoreLock::~StoreLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the flock
}

}  // namespace dribble
