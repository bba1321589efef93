#include "optim/optimizer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <random>

#include "optim/ipopt_backend.h"
#include "optim/nlopt_backend.h"
#include "optim/parallel_for.h"

namespace dribble {

const std::vector<std::string>& NloptAlgorithmNames() {
  static const std::vector<std::string> names = {"LN_COBYLA", "LN_BOBYQA",   "LN_NELDERMEAD",
                                                 "LN_SBPLX",  "GN_DIRECT_L", "GN_ISRES",
                                                 "GN_CRS2_LM"};
  return names;
}

namespace {

// "GLOBAL+LOCAL" -> {"GLOBAL", "LOCAL"}; anything else -> {name}.
std::vector<std::string> Stages(const std::string& backend) {
  const auto plus = backend.find('+');
  if (plus == std::string::npos) return {backend};
  return {backend.substr(0, plus), backend.substr(plus + 1)};
}

}  // namespace

ValidationReport Validate(const OptimizerOptions& o) {
  ValidationReport report;
  const std::vector<std::string> stages = Stages(o.backend);
  for (const std::string& s : stages) {
    if (s != "ipopt" && !IsNloptAlgorithm(s)) {
      std::string list = "ipopt";
      for (const auto& n : NloptAlgorithmNames()) list += ", " + n;
      report.Add("optimize.backend",
                 "unknown back-end '" + s + "' (expected one of: " + list + ", or GLOBAL+LOCAL)");
    }
  }
  if (stages.size() == 2 && (stages[0] == "ipopt")) {
    report.Add("optimize.backend",
               "ipopt can only be the local stage of a chain, got '" + o.backend + "'");
  }
  if (o.max_evaluations < 1) {
    report.Add("optimize.max_evaluations",
               "must be >= 1, got " + std::to_string(o.max_evaluations));
  }
  report.RequirePositive("optimize.xtol_rel", o.xtol_rel);
  report.RequirePositive("optimize.ftol_rel", o.ftol_rel);
  if (o.multistart < 0) {
    report.Add("optimize.multistart", "must be >= 0, got " + std::to_string(o.multistart));
  }
  report.RequirePositive("optimize.failure_penalty", o.failure_penalty);
  report.RequireNonNegative("optimize.fd_step", o.fd_step);
  report.RequirePositive("optimize.ipopt_tolerance", o.ipopt_tolerance);
  return report;
}

int NumStarts(const OptimizerOptions& options) { return options.multistart + 1; }

bool UsesIpopt(const OptimizerOptions& options) {
  const std::vector<std::string> stages = Stages(options.backend);
  return std::find(stages.begin(), stages.end(), "ipopt") != stages.end();
}

int StartRun(int run, int start, int run_stride) { return run + start * run_stride; }

namespace {

// Start 0 is the initial design; start k >= 1 is the k-th block of n uniform
// draws of one seeded generator, so a start's point depends on its index alone.
std::vector<double> StartPoint(const DesignSpace& space, const OptimizerOptions& options,
                               int start) {
  if (start == 0) return space.ToScaled(space.Initial());
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> u(space.size());
  for (int k = 0; k < start; ++k) {
    for (double& v : u) v = uniform(rng);
  }
  return u;
}

// Whether Ipopt takes the parameter-sensitivity gradient (optimize.gradient).
bool UseSensitivityGradient(const DesignProblem& problem, const OptimizerOptions& options) {
  if (options.gradient == GradientMethod::kSensitivity && !problem.has_sensitivity_gradient()) {
    throw std::invalid_argument(
        "optimize.gradient: 'sensitivity' needs the nominal open-loop evaluation on the time "
        "section (not a robustness aggregate, the closed loop, an event section, a variable "
        "that moves the hand period or a custom evaluator); use 'fd' or 'auto'");
  }
  return options.gradient == GradientMethod::kSensitivity ||
         (options.gradient == GradientMethod::kAuto && problem.has_sensitivity_gradient());
}

double FdStep(const OptimizerOptions& options, double solver_rtol) {
  return options.fd_step > 0.0 ? options.fd_step
                               : std::min(1e-2, std::max(1e-4, std::cbrt(solver_rtol)));
}

// Ipopt and NLopt's LD_/GD_ algorithms need f(u) to be a function of u
// alone (DesignProblem::set_continuation).
bool UsesGradients(const std::string& stage) {
  return stage == "ipopt" || stage.rfind("LD_", 0) == 0 || stage.rfind("GD_", 0) == 0;
}

}  // namespace

StartOutcome RunStart(DesignProblem& problem, const OptimizerOptions& options, double solver_rtol,
                      int start) {
  const ValidationReport report = Validate(options);
  if (!report.ok()) throw InvalidParameters(report);
  const auto start_time = std::chrono::steady_clock::now();
  StartOutcome outcome;
  outcome.start = start;
  const int n = problem.NumVariables();
  const std::vector<std::string> stages = Stages(options.backend);
  const int budget = std::max(1, options.max_evaluations / static_cast<int>(stages.size()));
  const bool sensitivity_gradient = UseSensitivityGradient(problem, options);
  std::vector<double> u = StartPoint(problem.space(), options, start);
  for (std::size_t s = 0; s < stages.size() && !problem.StopRequested(); ++s) {
    problem.set_backend(stages[s]);
    problem.set_continuation(!UsesGradients(stages[s]));
    // A chain's next stage starts from this start's own best design.
    if (s > 0 && problem.best() != nullptr) u = problem.space().ToScaled(problem.best()->design);
    if (stages[s] == "ipopt") {
      // Each Ipopt iteration costs about 2n + 1 evaluations with central
      // differences of f and g, one with sensitivity gradients: the budget
      // in evaluations sets max_iter.
      const int iterations = std::max(1, sensitivity_gradient ? budget : budget / (2 * n + 1));
      const IpoptRun run = RunIpopt(problem, u, iterations, options.ipopt_tolerance,
                                    FdStep(options, solver_rtol), sensitivity_gradient);
      outcome.status = run.status;
      outcome.ok = outcome.ok || run.ok;
      u = run.u;
    } else {
      NloptRequest request;
      request.algorithm = stages[s];
      request.u0 = u;
      request.max_evaluations = budget;
      request.xtol_rel = options.xtol_rel;
      request.ftol_rel = options.ftol_rel;
      request.failure_penalty = options.failure_penalty;
      request.seed = options.seed;
      const NloptRun run = RunNlopt(problem, request);
      outcome.status = run.result;
      outcome.ok = outcome.ok || run.ok;
      u = run.u;
    }
  }
  outcome.interrupted = problem.StopRequested();
  if (!outcome.interrupted) problem.CheckNoStoredEvaluationBeyondHistory();
  outcome.evaluations = static_cast<long>(problem.history().size());
  outcome.replayed = problem.replayed_count();
  for (const auto& pe : problem.history()) {
    if (pe.evaluation.ok()) continue;
    ++outcome.failed;
    outcome.failures.push_back({ToString(pe.evaluation.outcome), pe.design});
  }
  if (const ProblemEvaluation* best = problem.best()) {
    outcome.has_best = true;
    outcome.best = *best;
  }
  outcome.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return outcome;
}

OptimizationResult CombineStarts(const DesignProblem& problem, const OptimizerOptions& options,
                                 std::vector<StartOutcome> outcomes) {
  std::sort(outcomes.begin(), outcomes.end(),
            [](const StartOutcome& a, const StartOutcome& b) { return a.start < b.start; });
  OptimizationResult result;
  result.backend = options.backend;
  result.names = problem.space().names();
  if (UsesIpopt(options)) {
    // RunStart refused an unavailable "sensitivity" already.
    result.gradient =
        options.gradient != GradientMethod::kFiniteDifference && problem.has_sensitivity_gradient()
            ? GradientMethod::kSensitivity
            : GradientMethod::kFiniteDifference;
  }
  std::string& last_status = result.backend_status;
  bool any_ok = false;
  const StartOutcome* best_start = nullptr;
  for (const StartOutcome& o : outcomes) {
    result.evaluations += o.evaluations;
    result.replayed += o.replayed;
    result.failed += o.failed;
    result.failures.insert(result.failures.end(), o.failures.begin(), o.failures.end());
    result.interrupted = result.interrupted || o.interrupted;
    result.wall_time_s += o.wall_time_s;
    any_ok = any_ok || o.ok;
    if (!o.status.empty()) last_status = o.status;
    if (o.has_best && (best_start == nullptr || IsBetter(o.best, best_start->best))) {
      best_start = &o;
    }
  }
  if (best_start == nullptr) {
    result.termination = Termination::kFailed;
    result.message = "no evaluation produced a periodic orbit (" + last_status + ")";
  } else {
    const ProblemEvaluation& best = best_start->best;
    result.design = best.design;
    result.evaluation = best.evaluation;
    result.objective = best.objective;
    result.feasible = best.feasible;
    const auto& labels = problem.constraint_labels();
    for (std::size_t j = 0; j < labels.size(); ++j) {
      ConstraintReport c;
      c.label = labels[j].text;
      c.metric = labels[j].metric;
      c.bound = labels[j].bound;
      c.value = ConstraintMetric(best.evaluation, labels[j].metric);
      c.g = best.constraints[j];
      c.satisfied = c.g <= DesignProblem::kFeasibilityTolerance;
      c.active = std::abs(c.g) <= options.active_tolerance;
      result.constraints.push_back(c);
    }
    if (!best.feasible) {
      result.termination = Termination::kInfeasible;
      std::string violated;
      for (const auto& c : result.constraints) {
        if (!c.satisfied) {
          violated +=
              (violated.empty() ? "" : "; ") + c.label + " (value " + FormatNumber(c.value) + ")";
        }
      }
      result.message = "no feasible design found; violated: " + violated;
    } else {
      result.termination = any_ok ? Termination::kConverged : Termination::kStopped;
      result.message = last_status;
    }
  }
  if (result.interrupted) {
    result.termination = Termination::kInterrupted;
    result.message =
        "stopped on request after " + std::to_string(result.evaluations) + " evaluations";
  }
  return result;
}

OptimizationResult Optimize(DesignProblem& problem, const OptimizerOptions& options,
                            double solver_rtol, int threads, int run_stride) {
  const ValidationReport report = Validate(options);
  if (!report.ok()) throw InvalidParameters(report);
  const auto start_time = std::chrono::steady_clock::now();
  const int starts = NumStarts(options);
  // Start 0 on the problem itself; the others on copies with their own run.
  std::vector<DesignProblem> copies;
  copies.reserve(static_cast<std::size_t>(starts - 1));
  for (int s = 1; s < starts; ++s) {
    copies.push_back(problem.WithRun(StartRun(problem.run(), s, run_stride)));
  }
  // A start that throws (a store that does not match) stops the others at
  // their next evaluation; ParallelFor rethrows it.
  std::atomic<bool> failed{false};
  auto stop_on_failure = [&failed](DesignProblem& p) {
    std::function<bool()> outer = p.stop_requested;
    p.stop_requested = [outer, &failed] { return failed.load() || (outer && outer()); };
  };
  // The caller's own stop_requested comes back however the starts end.
  struct RestoreStop {
    DesignProblem& problem;
    std::function<bool()> saved;
    ~RestoreStop() { problem.stop_requested = std::move(saved); }
  } restore{problem, problem.stop_requested};
  stop_on_failure(problem);
  for (DesignProblem& p : copies) stop_on_failure(p);
  std::vector<StartOutcome> outcomes(static_cast<std::size_t>(starts));
  ParallelFor(
      starts, UsesIpopt(options) ? 1 : threads,
      [&](int s) {
        DesignProblem& p = s == 0 ? problem : copies[static_cast<std::size_t>(s - 1)];
        outcomes[static_cast<std::size_t>(s)] = RunStart(p, options, solver_rtol, s);
      },
      &failed);
  OptimizationResult result = CombineStarts(problem, options, std::move(outcomes));
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return result;
}

FailureSummary SummariseFailures(const OptimizationResult& result, const DesignSpace& space,
                                 double radius) {
  FailureSummary summary;
  summary.radius = radius;
  const bool has_design = static_cast<int>(result.design.size()) == space.size();
  const std::vector<double> best =
      has_design ? space.ToScaled(result.design) : std::vector<double>{};
  for (const FailedEvaluation& f : result.failures) {
    auto it = std::find_if(summary.by_reason.begin(), summary.by_reason.end(),
                           [&f](const auto& entry) { return entry.first == f.reason; });
    if (it == summary.by_reason.end()) {
      summary.by_reason.emplace_back(f.reason, 1);
    } else {
      ++it->second;
    }
    if (!has_design || static_cast<int>(f.design.size()) != space.size()) continue;
    const std::vector<double> u = space.ToScaled(f.design);
    double distance = 0.0;
    for (std::size_t i = 0; i < u.size(); ++i)
      distance = std::max(distance, std::abs(u[i] - best[i]));
    summary.near_optimum += distance <= radius;
  }
  return summary;
}

}  // namespace dribble
