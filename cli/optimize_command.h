#pragma once
/// `dribble optimize STUDY [--store FILE] [--json] [--out DIR]`: the finger
/// design that minimises the study's objective within its constraints.
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

namespace dribble {

struct OptimizeCommandOptions {
  std::string study_path;
  std::string store_path;  ///< "" = no journal
  std::string out_dir;     ///< writes optimization_result.json (input of `dribble export`)
  bool json = false;
  bool progress = true;    ///< progress lines on stderr
  bool pareto = false;     ///< compute the study's optimize.pareto front instead
  int threads = 1;         ///< material candidates optimised in parallel (each its own solver)
};

int RunOptimize(const OptimizeCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dribble
