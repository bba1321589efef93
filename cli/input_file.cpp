#include "cli/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace dribble {

namespace {

std::string KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a plain file";
}

// Closes the descriptor on every path out.
class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

std::string FormatByteLimit(std::size_t bytes) {
  if (bytes >= (std::size_t{1} << 20) && bytes % (std::size_t{1} << 20) == 0) {
    return std::to_string(bytes >> 20) + " MiB";
  }
  if (bytes >= 1024 && bytes % 1024 == 0) return std::to_string(bytes >> 10) + " KiB";
  return std::to_string(bytes) + " bytes";
}

bool ReadInputFile(const std::string& path, std::size_t max_bytes, std::string* text,
                   std::string* error) {
  // O_NONBLOCK: opening a FIFO without a writer would otherwise wait forever.
  const Descriptor fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY));
  if (fd.get() < 0) {
    *error = std::string("cannot open (") + std::strerror(errno) + ")";
    return false;
  }
  struct stat info {};
  if (::fstat(fd.get(), &info) != 0) {
    *error = std::string("cannot read (") + std::strerror(errno) + ")";
    return false;
  }
  if (!S_ISREG(info.st_mode)) {
    *error = "not a regular file (" + KindOf(info.st_mode) + ")";
    return false;
  }
  const std::string limit = "larger than the limit of " + std::to_string(max_bytes) + " bytes (" +
                            FormatByteLimit(max_bytes) + ")";
  if (static_cast<unsigned long long>(info.st_size) > max_bytes) {
    *error = limit + ": " + std::to_string(info.st_size) + " bytes";
    return false;
  }
  // The file may grow while it is read: read at most one byte past the limit.
  text->assign(static_cast<std::size_t>(info.st_size), '\0');
  std::size_t size = 0;
  for (;;) {
    if (size == text->size()) text->resize(std::min(max_bytes + 1, size + 65536));
    if (size == text->size()) break;
    const ssize_t n = ::read(fd.get(), &(*text)[size], text->size() - size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      *error = std::string("cannot read (") + std::strerror(errno) + ")";
      return false;
    }
    if (n == 0) break;
    size += static_cast<std::size_t>(n);
  }
  text->resize(size);
  if (size > max_bytes) {
    *error = limit;
    return false;
  }
  return true;
}

}  // namespace dribble
