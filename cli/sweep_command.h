#pragma once
/// `dribble sweep STUDY [--param PATH --from A --to B --steps N] [--threads N]
/// [--out DIR] [--json]`: periodic orbit and multipliers over a parameter range.
/// Progress on stderr; Ctrl-C stops it with exit code 130 (nothing written).
#include <functional>
#include <ostream>
#include <string>

namespace dribble {

struct SweepCommandOptions {
  std::string study_path;
  std::string param;  ///< "" = the study's sweep section
  double from = 0.0, to = 0.0;
  int steps = 0;
  bool log_scale = false;
  int threads = 0;  ///< 0 = the study's (default 1)
  std::string out_dir;
  bool json = false;
  bool progress = true;  ///< progress on stderr (cli/progress_reporter.h)
  /// Test hook: called after every point with the points done (thread-safe
  /// callers only); e.g. RequestInterrupt() to simulate Ctrl-C.
  std::function<void(int)> on_point;
};

int RunSweepCommand(const SweepCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dribble
