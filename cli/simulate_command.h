#pragma once
/// `dribble simulate STUDY [--cycles N] [--out DIR] [--json]`
#include <optional>
#include <ostream>
#include <string>

namespace dribble {

struct SimulateOptions {
  std::string study_path;
  /// Hand periods, in [1, kMaxStudyPeriods] (cli/study.h); absent: the study's
  /// simulate.cycles. 0 or less is bad input (it used to mean "absent").
  std::optional<int> cycles;
  std::string out_dir;  ///< "" : no files
  bool json = false;
};

/// Runs the command; returns the process exit code (0, 1 or 2).
int RunSimulate(const SimulateOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dribble
