#pragma once
/// `dribble sweep STUDY [--param PATH --from A --to B --steps N] [--threads N]
/// [--out DIR] [--json]`: periodic orbit and multipliers over a parameter range.
/// Progress on stderr; Ctrl-C stops it with exit code 130 (nothing written).
/// Spread over a ProcessGroup (MPI ranks), each rank solves its share of the
/// chunks; rank 0 gathers the points, locates the bifurcations, writes and
/// prints exactly what a single process would; the other ranks stay silent.
#include <functional>
#include <ostream>
#include <string>

namespace dribble {

class ProcessGroup;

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
  /// The processes sharing the sweep (every rank calls RunSweepCommand with
  /// the same options); nullptr = this process alone. On rank 0 the
  /// progress and on_point count its own share of the points.
  const ProcessGroup* group = nullptr;
};

/// Returns the same exit code on every rank (rank 0's).
int RunSweepCommand(const SweepCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dribble
