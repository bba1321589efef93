#pragma once
/// Running a helper program (the Python plotting script) without a shell:
/// posix_spawn with an argument vector, so no path or argument is ever
/// parsed by /bin/sh (spaces, quotes or ';' in a result folder are safe).
#include <ostream>
#include <string>
#include <vector>

namespace dribble {

struct ProcessResult {
  bool started = false;  ///< false: the program could not be run (see spawn_error)
  int spawn_error = 0;   ///< errno of the failed start (ENOENT, EACCES, ...)
  int exit_code = -1;    ///< exit status when it exited normally, else -1
  int signal = 0;        ///< the signal that ended it, 0 if it exited
  bool exited() const { return started && signal == 0 && exit_code >= 0; }
};

/// Runs argv[0] (an absolute path, not looked up on PATH) with `argv` and
/// this process's environment, and waits for it. Its standard output and
/// error are read through pipes and copied to `out` and `err` as they come,
/// so callers (and tests) see them on their own streams. `argv` must not be
/// empty.
ProcessResult RunProcess(const std::vector<std::string>& argv, std::ostream& out,
                         std::ostream& err);

/// The interpreter for the plotting script: $DRIBBLE_PYTHON when set and
/// non-empty, else /usr/bin/python3 (Debian's, where python3-matplotlib
/// installs; a python3 found first on PATH, e.g. pyenv's, may lack it).
std::string PythonInterpreter();

/// This process's executable (/proc/self/exe), or "" when unknown.
std::string CurrentExecutable();

/// A script of dribble's: `<executable's folder>/../share/dribble/<file_name>`
/// when it exists (an installed dribble uses its own copy), else
/// `build_tree_script` (the source tree's, fixed at build time) when it
/// exists, else "".
std::string LocateScript(const std::string& executable, const std::string& file_name,
                         const std::string& build_tree_script);

}  // namespace dribble
