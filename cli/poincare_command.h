#pragma once
/// `dribble poincare STUDY [--json] [--perturb NAME=VALUE ...] [--jacobian sensitivity|fd]
/// [--cycles N]`:
/// the periodic orbit, its Floquet multipliers and the error evolution;
/// progress of finite-difference monodromies on stderr.
#include <ostream>
#include <string>
#include <vector>

namespace dribble {

struct PoincareCommandOptions {
  std::string study_path;
  bool json = false;
  std::vector<std::string> perturb;  ///< "NAME=VALUE", overrides the study's perturbation
  std::string jacobian;              ///< "" = the study's poincare.jacobian
  int cycles = 0;                    ///< error-evolution periods; 0 = the study's
  /// Progress of each finite-difference monodromy on stderr
  /// (cli/progress_reporter.h): the closed loop's takes 2 x 57-70 periods.
  bool progress = true;
};

int RunPoincare(const PoincareCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dribble
