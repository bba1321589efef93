#include "cli/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace dribble {

namespace {

std::atomic<unsigned> g_temporary_count{0};

[[noreturn]] void Fail(const std::string& path, const std::string& step, int error) {
  throw std::runtime_error("cannot write " + path + ": " + step + " (" + std::strerror(error) +
                           ")");
}

// A new temporary file beside `path`; its name in *temporary.
int CreateTemporary(const std::string& path, std::string* temporary) {
  for (;;) {
    *temporary = path + ".tmp-" + std::to_string(::getpid()) + "-" +
                 std::to_string(g_temporary_count.fetch_add(1));
    const int fd = ::open(temporary->c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
}

// Writes every byte; errno is kept on failure.
bool WriteAll(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// The rename is durable once the folder's entry is on the disk too.
void SyncFolderOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::string folder = slash == std::string::npos ? "." : path.substr(0, slash + 1);
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // the file itself is written; only durability is weaker
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& text) {
  std::string temporary;
  const int fd = CreateTemporary(path, &temporary);
  if (fd < 0) Fail(path, "cannot create a temporary file in its folder", errno);
  const bool written = WriteAll(fd, text) && ::fsync(fd) == 0;
  const int write_error = errno;
  const bool closed = ::close(fd) == 0;
  const int close_error = errno;
  if (!written || !closed) {
    ::unlink(temporary.c_str());
    Fail(path, "the new content could not be written", written ? close_error : write_error);
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    const int rename_error = errno;
    ::unlink(temporary.c_str());
    Fail(path, "cannot replace the old file", rename_error);
  }
  SyncFolderOf(path);
}

}  // namespace dribble
