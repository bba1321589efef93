#pragma once
/// `dribble simulate STUDY [--cycles N] [--out DIR] [--json]`
#include <ostream>
#include <string>

namespace dribble {

struct SimulateOptions {
  std::string study_path;
  int cycles = 0;       ///< 0: the study's simulate.cycles
  std::string out_dir;  ///< "" : no files
  bool json = false;
};

/// Runs the command; returns the process exit code (0, 1 or 2).
int RunSimulate(const SimulateOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dribble
