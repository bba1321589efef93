#pragma once
/// `dribble optimize STUDY [--store FILE] [--json] [--out DIR]`: the finger
/// design that minimises the study's objective within its constraints.
/// Progress on stderr (cli/progress_reporter.h). Ctrl-C stops between
/// evaluations with exit code 130; every finished evaluation is already in
/// the store, so a rerun with the same --store resumes.
#include <functional>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

namespace dribble {

class ProcessGroup;

struct OptimizeCommandOptions {
  std::string study_path;
  std::string store_path;  ///< "" = no journal
  std::string out_dir;     ///< writes optimization_result.json (input of `dribble export`)
  bool json = false;
  bool progress = true;  ///< progress lines on stderr
  bool pareto = false;   ///< compute the study's optimize.pareto front instead
  /// Threads for the work items (every multistart start of every material
  /// candidate, each its own solver); threads left over solve a design's
  /// robustness samples in parallel. The result is the same for any count.
  int threads = 1;
  /// Test hook: called after every evaluation (replayed ones too) with the
  /// evaluations done so far, serialised; e.g. RequestInterrupt() to simulate Ctrl-C.
  std::function<void(long)> on_evaluation;
  /// Called with on_evaluation, with the best objective so far of the
  /// evaluation's material candidate (NaN before a successful evaluation):
  /// what the progress line shows, for callers that show it their own way
  /// (the Python module's optimize(progress=...)).
  std::function<void(long, double)> on_progress;
  /// The processes sharing the optimisation (every rank calls RunOptimize
  /// with the same options); nullptr = this process alone.
  const ProcessGroup* group = nullptr;
};

int RunOptimize(const OptimizeCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dribble
