#pragma once
/// `dribble sweep STUDY [--param PATH --from A --to B --steps N] [--threads N]
/// [--out DIR] [--json]`: periodic orbit and multipliers over a parameter range.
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
};

int RunSweepCommand(const SweepCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dribble
