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

/// Minimises from scaled start u0 with one NLopt algorithm.
NloptRun RunNlopt(DesignProblem& problem, const std::string& algorithm, const std::vector<double>& u0,
                  int max_evaluations, double xtol_rel, double ftol_rel, double failure_penalty,
                  unsigned seed);

bool IsNloptAlgorithm(const std::string& name);

}  // namespace dribble
