#pragma once
/// One writer per study store. `dribble optimize --store FILE` holds an
/// exclusive lock on `FILE.lock` for its whole run; a second process asking
/// for the same store is refused at once, with a message naming the process
/// that holds it (docs/study_store.md, Concurrency). The lock is the
/// kernel's (flock): it goes with its process, so a killed run leaves no
/// stale lock, and the next run on the store resumes it.
#include <stdexcept>
#include <string>

namespace dribble {

class StoreLock {
 public:
  /// Takes the lock of the store at `store_path`, and writes who holds it
  /// (`holder`: process id, host, start time and command) into the lock
  /// file. Throws StoreBusy when another process holds it, naming that
  /// process; std::runtime_error when the lock file cannot be created.
  StoreLock(const std::string& store_path, const std::string& holder);
  ~StoreLock();  // releases the lock (the file stays: removing it would race)
  StoreLock(const StoreLock&) = delete;
  StoreLock& operator=(const StoreLock&) = delete;

  /// `<store_path>.lock`.
  static std::string LockPath(const std::string& store_path);

 private:
  int fd_ = -1;
};

/// Another process writes the store.
class StoreBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "pid 4242 on host robotlab, since 2025-03-01T12:34:56Z: dribble optimize
/// study.json" for the current process.
std::string DescribeThisProcess(const std::string& command);

}  // namespace dribble
