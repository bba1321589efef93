#pragma once
/// NLopt adapter (solver headers stay in the .cpp).
#include <string>
#include <vector>

#include "optim/design_problem.h"

namespace dribble {

struct NloptRun {
  std::string result;  ///< NLopt's return code name
  bool ok = false;
  std::vector<double> u;  ///< final scaled point
};

/// One NLopt minimisation: the algorithm, where it starts and its stopping rules.
/// The settings are OptimizerOptions' (optimizer.h), which holds their defaults.
struct NloptRequest {
  std::string algorithm;   ///< an NLopt name (IsNloptAlgorithm)
  std::vector<double> u0;  ///< scaled start
  int max_evaluations = 0;
  double xtol_rel = 0.0;  ///< on the scaled design
  double ftol_rel = 0.0;
  double failure_penalty = 0.0;  ///< a failed evaluation's f = worst finite f so far + this
  unsigned seed = 0;             ///< for the stochastic algorithms (ISRES, CRS2)
};

/// Minimises the problem from request.u0 with one NLopt algorithm.
NloptRun RunNlopt(DesignProblem& problem, const NloptRequest& request);

bool IsNloptAlgorithm(const std::string& name);

}  // namespace dribble
