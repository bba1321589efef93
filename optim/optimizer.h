#pragma once
/// Runs a DesignProblem with a back-end: NLopt (local derivative-free,
/// global, or a global+local chain) or Ipopt (finite-difference or
/// parameter-sensitivity gradients in the scaled coordinates, limited-memory
/// Hessian). Multistart from seeded random points; each start is an
/// independent run (its own chain, history and store run), so starts can run
/// on several threads or processes and the best is picked by start index on
/// ties. A failed evaluation reaches NLopt as a penalty objective
/// with every constraint violated, and Ipopt as a failed evaluation (false),
/// so Ipopt cuts its step; it is recorded in the problem's history either way.
#include <optional>
#include <string>
#include <vector>

#include "model/core/enum_names.h"
#include "optim/design_problem.h"

namespace dribble {

/// Ipopt's gradients (optimize.gradient).
enum class GradientMethod {
  kAuto,              ///< sensitivity where the problem has it (open loop, nominal), else fd
  kFiniteDifference,  ///< central differences of whole evaluations, 2n per gradient, journalled
  kSensitivity,       ///< CVODES parameter sensitivities and the orbit tangent
};
inline constexpr EnumName<GradientMethod> kGradientMethodNames[] = {
    {GradientMethod::kAuto, "auto"},
    {GradientMethod::kFiniteDifference, "fd"},
    {GradientMethod::kSensitivity, "sensitivity"},
};
inline std::string ToString(GradientMethod m) { return NameOf(kGradientMethodNames, m); }

/// How an optimisation ended.
enum class Termination {
  kConverged,    ///< a back-end reported success and the best design is feasible
  kStopped,      ///< feasible, but every back-end stopped short (its status is the name)
  kInfeasible,   ///< no design met every constraint
  kFailed,       ///< no evaluation produced a periodic orbit
  kInterrupted,  ///< stopped on request
};
inline constexpr EnumName<Termination> kTerminationNames[] = {
    {Termination::kConverged, "converged"},     {Termination::kStopped, "stopped"},
    {Termination::kInfeasible, "infeasible"},   {Termination::kFailed, "failed"},
    {Termination::kInterrupted, "interrupted"},
};

struct OptimizerOptions {
  /// NLopt algorithm name (LN_COBYLA, LN_BOBYQA, LN_NELDERMEAD, LN_SBPLX,
  /// GN_DIRECT_L, GN_ISRES, GN_CRS2_LM), a chain "GLOBAL+LOCAL", or "ipopt".
  std::string backend = "LN_COBYLA";
  int max_evaluations = 300;  ///< per start (the chain splits it evenly)
  double xtol_rel = 1e-6;     ///< on the scaled design
  double ftol_rel = 1e-10;
  int multistart = 0;            ///< random starts besides the initial design
  unsigned seed = 1;             ///< for the random starts and NLopt's stochastic algorithms
  double failure_penalty = 1e3;  ///< NLopt: f = worst finite f so far + this
  double fd_step = 0.0;  ///< Ipopt: scaled FD step; 0 = cbrt(solver rtol) clipped to [1e-4, 1e-2]
  double ipopt_tolerance = 1e-6;
  /// Ipopt's gradients (optim/sensitivity_gradient.h for kSensitivity).
  GradientMethod gradient = GradientMethod::kAuto;
  double active_tolerance = 1e-3;  ///< |g| below this (scaled) marks a constraint active
};

/// The NLopt back-end names this build offers.
const std::vector<std::string>& NloptAlgorithmNames();
/// Paths as "optimize.backend" etc.
ValidationReport Validate(const OptimizerOptions& options);

struct ConstraintReport {
  std::string label, metric;
  double value = 0.0, bound = 0.0;
  double g = 0.0;  ///< scaled: <= 0 is satisfied
  bool active = false;
  bool satisfied = true;
};

/// A failed evaluation (no periodic orbit, invalid parameters, ...): its
/// DesignEvaluation outcome and where it was (physical units).
struct FailedEvaluation {
  std::string reason;
  std::vector<double> design;
};

struct OptimizationResult {
  Termination termination = Termination::kFailed;
  /// The last back-end status (NLopt result, Ipopt status): kStopped's name.
  std::string backend_status;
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
  /// Ipopt's gradients (kSensitivity or kFiniteDifference); none without Ipopt.
  std::optional<GradientMethod> gradient;
  std::vector<FailedEvaluation> failures;  ///< every failed evaluation, by start then order
  /// The external name (JSON, the summary): the termination's, or for
  /// kStopped the back-end's own status ("roundoff_limited", ...).
  std::string TerminationName() const {
    return termination == Termination::kStopped ? backend_status
                                                : NameOf(kTerminationNames, termination);
  }
};

/// The failed evaluations of a result counted by reason (in order of first
/// appearance), and how many lie within `radius` (max norm, scaled
/// coordinates of `space`) of the result's design.
struct FailureSummary {
  std::vector<std::pair<std::string, long>> by_reason;
  long near_optimum = 0;
  double radius = 0.0;
};
FailureSummary SummariseFailures(const OptimizationResult& result, const DesignSpace& space,
                                 double radius);

/// What one multistart start found: its best evaluation and its counts.
/// A start depends on its index alone, never on the other starts, so the
/// outcomes can be computed anywhere (thread, MPI rank) and combined.
struct StartOutcome {
  int start = 0;           ///< 0 = the initial design, k = the k-th random start
  bool has_best = false;   ///< some evaluation succeeded
  ProblemEvaluation best;  ///< the start's DesignProblem::best()
  long evaluations = 0, replayed = 0, failed = 0;
  bool interrupted = false;
  bool ok = false;     ///< a stage's back-end reported success
  std::string status;  ///< the last stage's status (NLopt result, Ipopt status)
  double wall_time_s = 0.0;
  std::vector<FailedEvaluation> failures;  ///< the start's failed evaluations, in order
};

/// Number of starts: the initial design plus `multistart` random ones.
int NumStarts(const OptimizerOptions& options);

/// Whether a stage of the back-end is Ipopt. Its linear solver, Debian's
/// sequential MUMPS, is not thread-safe (two Ipopt runs at once crash in
/// dmumps_gather_solution), so such starts run one at a time in a process;
/// MPI ranks, separate processes, still share them out.
bool UsesIpopt(const OptimizerOptions& options);

/// The store run of start `start` of the problem whose own run is `run`:
/// run + start * run_stride. Start 0 keeps the problem's run, so a store of a
/// single-start study keeps its keys; run_stride is the number of runs the
/// caller numbers (material candidates, Pareto levels), so keys never collide.
int StartRun(int run, int start, int run_stride);

/// Runs start `start` on `problem`, which must be fresh (no evaluations yet)
/// and carry the start's store run (StartRun). Throws std::runtime_error
/// when a completed start leaves evaluations of its run in the store that it
/// did not ask for: the store was written by another sequence (e.g. by a
/// dribble whose multistart starts shared one run).
StartOutcome RunStart(DesignProblem& problem, const OptimizerOptions& options, double solver_rtol,
                      int start);

/// The result of a problem's starts: the best over every start (feasible
/// first, then the lowest objective or violation; ties go to the lower start
/// index), counts and wall times summed. `outcomes` may come in any order. `problem` gives
/// the variable names and constraint labels only.
OptimizationResult CombineStarts(const DesignProblem& problem, const OptimizerOptions& options,
                                 std::vector<StartOutcome> outcomes);

/// Every start of `problem`, on up to `threads` threads (each start its own
/// DesignProblem copy and solver memory; start 0 runs on `problem` itself, so
/// its history() is start 0's). The result is the same for any thread count.
/// With Ipopt (UsesIpopt) the starts run on one thread.
OptimizationResult Optimize(DesignProblem& problem, const OptimizerOptions& options,
                            double solver_rtol, int threads = 1, int run_stride = 1);

}  // namespace dribble
