#pragma once
/// Pareto fronts of two or three metrics by epsilon-constraint sweeps: the
/// first metric is optimised while each other one is bounded by a level
/// between its anchors (its best value from single-objective runs and its
/// value at the first metric's optimum); the non-dominated designs are kept.
#include <functional>
#include <string>
#include <vector>

#include "optim/design_problem.h"
#include "optim/optimizer.h"

namespace dribble {

struct ParetoMetric {
  std::string metric;
  bool maximize = false;
  double scale = 1.0;  ///< for the epsilon constraints and the objective
};

struct ParetoOptions {
  std::vector<ParetoMetric> metrics;  ///< 2 or 3
  int levels = 6;                     ///< epsilon levels per bounded metric (>= 2)
};

ValidationReport Validate(const ParetoOptions& options);

struct ParetoPoint {
  std::vector<double> design;
  std::vector<double> values;  ///< of the Pareto metrics, in order
  DesignEvaluation evaluation;
  bool dominated = false;
};

struct ParetoFront {
  std::vector<std::string> names;   ///< design variable names
  std::vector<ParetoPoint> points;  ///< every feasible run result; `dominated` marks the rest
  long evaluations = 0;
};

/// `make_problem(objective)` builds a problem with the study's constraints
/// plus `objective` (its terms and extra constraints replace/extend the
/// study's). Each epsilon run is an independent problem (run index k); the
/// multistart starts of run k are store runs k + s * ParetoRuns(options).
using ProblemFactory = std::function<DesignProblem(const ObjectiveSpec& objective, int run)>;

/// An upper bound of the epsilon runs of a front: the anchors and the grid.
int ParetoRuns(const ParetoOptions& options);

/// The runs follow each other (levels derive from the anchors); `threads`
/// run each one's multistart starts in parallel.
ParetoFront ComputeParetoFront(const ProblemFactory& make_problem, const ObjectiveSpec& base,
                               const ParetoOptions& options, const OptimizerOptions& optimizer,
                               double solver_rtol, int threads = 1);

}  // namespace dribble
