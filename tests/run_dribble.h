#pragma once
/// Runs the dribble executable (DRIBBLE_EXECUTABLE) as a child process with
/// what a hostile-input test measures: its exit code or signal, stdout and
/// stderr, wall time and peak memory (the child's own, from wait4), under an
/// optional file-size limit, working folder or SIGTERM.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/test_support.h"

#ifndef DRIBBLE_EXECUTABLE
#error "DRIBBLE_EXECUTABLE (the dribble executable) must be defined by the build"
#endif

namespace dribble::testing {

struct DribbleRun {
  int exit_code = -1;  ///< when it exited, else -1
  int signal = 0;      ///< the signal that ended it, else 0
  std::string out, err;
  double wall_s = 0.0;
  double cpu_s = 0.0;        ///< user + system time of the child [s]: unlike the
                             ///< wall time, not inflated by a loaded machine
  double max_rss_mib = 0.0;  ///< peak resident memory of the child [MiB]
};

struct RunSettings {
  std::string cwd;                 ///< "" = this process's
  long long file_size_limit = -1;  ///< RLIMIT_FSIZE [bytes], < 0 = none
  /// Polled every 10 ms while the child runs: true sends it SIGTERM (once).
  std::function<bool()> terminate_when;
  double kill_after_s = 120.0;  ///< SIGKILL: a hang must not hang the suite
};

/// A fresh empty folder under the temporary folder, named after the test.
inline std::string FreshTempDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("dribble_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

/// studies/default.json, as a path and as a document to edit.
inline std::string DefaultStudyPath() { return SourceDir() + "/studies/default.json"; }
inline nlohmann::json DefaultStudy() {
  std::ifstream in(DefaultStudyPath());
  return nlohmann::json::parse(in);
}

inline std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline DribbleRun RunDribble(const std::vector<std::string>& args,
                             const RunSettings& settings = {}) {
  std::vector<std::string> words = {DRIBBLE_EXECUTABLE};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  char out_path[] = "/tmp/dribble_run_out_XXXXXX";
  char err_path[] = "/tmp/dribble_run_err_XXXXXX";
  const int out_fd = mkstemp(out_path), err_fd = mkstemp(err_path);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {  // only async-signal-safe calls until exec
    dup2(out_fd, 1);
    dup2(err_fd, 2);
    if (!settings.cwd.empty() && chdir(settings.cwd.c_str()) != 0) _exit(127);
    if (settings.file_size_limit >= 0) {
      const rlimit limit{static_cast<rlim_t>(settings.file_size_limit),
                         static_cast<rlim_t>(settings.file_size_limit)};
      setrlimit(RLIMIT_FSIZE, &limit);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  DribbleRun run;
  int status = 0;
  rusage usage{};
  bool terminated = false;
  for (;;) {
    const pid_t done = wait4(pid, &status, WNOHANG, &usage);
    if (done == pid) break;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!terminated && settings.terminate_when && settings.terminate_when()) {
      kill(pid, SIGTERM);
      terminated = true;
    }
    if (elapsed > settings.kill_after_s) kill(pid, SIGKILL);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.max_rss_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB
  const auto seconds = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  run.cpu_s = seconds(usage.ru_utime) + seconds(usage.ru_stime);
  if (WIFEXITED(status)) run.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) run.signal = WTERMSIG(status);
  close(out_fd);
  close(err_fd);
  run.out = ReadWholeFile(out_path);
  run.err = ReadWholeFile(err_path);
  std::remove(out_path);
  std::remove(err_path);
  return run;
}

}  // namespace dribble::testing
