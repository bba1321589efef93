#pragma once
/// Runs a DesignProblem with a back-end: NLopt (local derivative-free,
/// global, or a global+local chain) or Ipopt (finite-difference or
/// parameter-sensitivity gradients in the scaled coordinates, limited-memory
/// Hessian). Multistart from seeded
/// random points. A failed evaluation reaches NLopt as a penalty objective
/// with every constraint violated, and Ipopt as a failed evaluation (false),
/// so Ipopt cuts its step; it is recorded in the problem's history either way.
#include <string>
#include <vector>

#include "optim/design_problem.h"

namespace dribble {

struct OptimizerOptions {
  /// NLopt algorithm name (LN_COBYLA, LN_BOBYQA, LN_NELDERMEAD, LN_SBPLX,
  /// GN_DIRECT_L, GN_ISRES, GN_CRS2_LM), a chain "GLOBAL+LOCAL", or "ipopt".
  std::string backend = "LN_COBYLA";
  int max_evaluations = 300;      ///< per start (the chain splits it evenly)
  double xtol_rel = 1e-6;         ///< on the scaled design
  double ftol_rel = 1e-10;
  int multistart = 0;             ///< random starts besides the initial design
  unsigned seed = 1;              ///< for the random starts and NLopt's stochastic algorithms
  double failure_penalty = 1e3;   ///< NLopt: f = worst finite f so far + this
  double fd_step = 0.0;           ///< Ipopt: scaled FD step; 0 = cbrt(solver rtol) clipped to [1e-4, 1e-2]
  double ipopt_tolerance = 1e-6;
  /// Ipopt's gradients: "fd" (central differences of whole evaluations,
  /// 2n per gradient, each journalled), "sensitivity" (CVODES parameter
  /// sensitivities and the orbit tangent, optim/sensitivity_gradient.h), or
  /// "auto": sensitivity where the problem has it (open loop, nominal
  /// evaluation), else fd.
  std::string gradient = "auto";
  double active_tolerance = 1e-3; ///< |g| below this (scaled) marks a constraint active
};

/// The NLopt back-end names this build offers.
const std::vector<std::string>& NloptAlgorithmNames();
/// Paths as "optimize.backend" etc.
ValidationReport Validate(const OptimizerOptions& options);

struct ConstraintReport {
  std::string label, metric;
  double value = 0.0, bound = 0.0;
  double g = 0.0;      ///< scaled: <= 0 is satisfied
  bool active = false;
  bool satisfied = true;
};

struct OptimizationResult {
  std::string termination;  ///< "converged", "max_evaluations", "failed", "infeasible", "interrupted", ...
  std::string message;
  bool feasible = false;
  std::vector<std::string> names;
  std::vector<double> design;  ///< best feasible (else least violating) design, physical units
  DesignEvaluation evaluation;
  double objective = 0.0;
  std::vector<ConstraintReport> constraints;
  long evaluations = 0, replayed = 0, failed = 0;
  bool interrupted = false;  ///< the problem's stop_requested stopped the run
  double wall_time_s = 0.0;
  std::string backend;
  std::string gradient;  ///< Ipopt's gradients, "sensitivity" or "fd"; empty without Ipopt
};

OptimizationResult Optimize(DesignProblem& problem, const OptimizerOptions& options,
                            double solver_rtol);

}  // namespace dribble
