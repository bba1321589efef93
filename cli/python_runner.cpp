#include "cli/python_runner.h"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

extern char** environ;

namespace dribble {

namespace {

// Closes a descriptor once, on every path out of RunProcess.
class Fd {
 public:
  Fd() = default;
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() { Close(); }
  int get() const { return fd_; }
  int* receive() { return &fd_; }
  void Close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
};

// Both ends close on exec: the child keeps only the copies dup2 puts on 1
// and 2, so the parent sees end-of-file as soon as the child exits.
void MakePipe(Fd* read_end, Fd* write_end) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
  *read_end->receive() = fds[0];
  *write_end->receive() = fds[1];
}

// Copies both pipes to the streams until the child has closed both; poll
// keeps a child that fills one pipe from blocking while we wait on the other.
void Drain(Fd* out_fd, Fd* err_fd, std::ostream& out, std::ostream& err) {
  char buffer[4096];
  while (out_fd->get() >= 0 || err_fd->get() >= 0) {
    pollfd fds[2] = {{out_fd->get(), POLLIN, 0}, {err_fd->get(), POLLIN, 0}};
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("poll failed");
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      Fd* fd = i == 0 ? out_fd : err_fd;
      const ssize_t n = ::read(fd->get(), buffer, sizeof buffer);
      if (n > 0) {
        (i == 0 ? out : err).write(buffer, n);
        (i == 0 ? out : err).flush();
      } else if (n == 0 || errno != EINTR) {
        fd->Close();
      }
    }
  }
}

}  // namespace

ProcessResult RunProcess(const std::vector<std::string>& argv, std::ostream& out,
                         std::ostream& err) {
  if (argv.empty()) throw std::invalid_argument("RunProcess: empty argv");
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  Fd out_read, out_write, err_read, err_write;
  MakePipe(&out_read, &out_write);
  MakePipe(&err_read, &err_write);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out_write.get(), STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err_write.get(), STDERR_FILENO);
  pid_t pid = 0;
  // posix_spawn, not posix_spawnp: the interpreter is an absolute path, and
  // a PATH search would find pyenv's python3 first on this kind of machine.
  const int rc = ::posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ProcessResult result;
  if (rc != 0) {
    result.spawn_error = rc;
    return result;
  }
  result.started = true;
  out_write.Close();
  err_write.Close();
  Drain(&out_read, &err_read, out, err);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error("waitpid failed");
  }
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  return result;
}

std::string PythonInterpreter() {
  const char* env = std::getenv("DRIBBLE_PYTHON");
  return env != nullptr && *env != '\0' ? env : "/usr/bin/python3";
}

std::string CurrentExecutable() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : self.string();
}

std::string LocateScript(const std::string& executable, const std::string& file_name,
                         const std::string& build_tree_script) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!executable.empty()) {
    const fs::path installed =
        fs::path(executable).parent_path() / ".." / "share" / "dribble" / file_name;
    if (fs::is_regular_file(installed, ec)) return installed.lexically_normal().string();
  }
  if (!build_tree_script.empty() && fs::is_regular_file(build_tree_script, ec)) {
    return build_tree_script;
  }
  return "";
}

}  // namespace dribble
