#include "optim/optimizer.h"

#include <chrono>
#include <cmath>
#include <random>

#include "optim/ipopt_backend.h"
#include "optim/nlopt_backend.h"

namespace dribble {

const std::vector<std::string>& NloptAlgorithmNames() {
  static const std::vector<std::string> names = {"LN_COBYLA",   "LN_BOBYQA", "LN_NELDERMEAD",
                                                 "LN_SBPLX",    "GN_DIRECT_L", "GN_ISRES",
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
      report.Add("optimize.backend", "unknown back-end '" + s + "' (expected one of: " + list +
                                         ", or GLOBAL+LOCAL)");
    }
  }
  if (stages.size() == 2 && (stages[0] == "ipopt")) {
    report.Add("optimize.backend", "ipopt can only be the local stage of a chain, got '" +
                                       o.backend + "'");
  }
  if (o.max_evaluations < 1) {
    report.Add("optimize.max_evaluations", "must be >= 1, got " + std::to_string(o.max_evaluations));
  }
  report.RequirePositive("optimize.xtol_rel", o.xtol_rel);
  report.RequirePositive("optimize.ftol_rel", o.ftol_rel);
  if (o.multistart < 0) {
    report.Add("optimize.multistart", "must be >= 0, got " + std::to_string(o.multistart));
  }
  report.RequirePositive("optimize.failure_penalty", o.failure_penalty);
  report.RequireNonNegative("optimize.fd_step", o.fd_step);
  report.RequirePositive("optimize.ipopt_tolerance", o.ipopt_tolerance);
  if (o.gradient != "auto" && o.gradient != "fd" && o.gradient != "sensitivity") {
    report.Add("optimize.gradient",
               "must be 'auto', 'fd' or 'sensitivity', got '" + o.gradient + "'");
  }
  return report;
}

OptimizationResult Optimize(DesignProblem& problem, const OptimizerOptions& options,
                            double solver_rtol) {
  const ValidationReport report = Validate(options);
  if (!report.ok()) throw InvalidParameters(report);
  const auto start_time = std::chrono::steady_clock::now();
  OptimizationResult result;
  result.backend = options.backend;
  result.names = problem.space().names();
  const int n = problem.NumVariables();
  if (options.gradient == "sensitivity" && !problem.has_sensitivity_gradient()) {
    throw std::invalid_argument(
        "optimize.gradient: 'sensitivity' needs the nominal open-loop evaluation (not a "
        "robustness aggregate, the closed loop or a custom evaluator); use 'fd' or 'auto'");
  }
  const bool sensitivity_gradient =
      options.gradient == "sensitivity" ||
      (options.gradient == "auto" && problem.has_sensitivity_gradient());
  for (const std::string& stage : Stages(options.backend)) {
    if (stage == "ipopt") result.gradient = sensitivity_gradient ? "sensitivity" : "fd";
  }

  std::vector<std::vector<double>> starts = {problem.space().ToScaled(problem.space().Initial())};
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int k = 0; k < options.multistart; ++k) {
    std::vector<double> u(n);
    for (double& v : u) v = uniform(rng);
    starts.push_back(u);
  }
  const std::vector<std::string> stages = Stages(options.backend);
  const double fd_step = options.fd_step > 0.0
                             ? options.fd_step
                             : std::min(1e-2, std::max(1e-4, std::cbrt(solver_rtol)));
  std::string last_status;
  bool any_ok = false;
  for (const auto& u0 : starts) {
    std::vector<double> u = u0;
    for (std::size_t s = 0; s < stages.size() && !problem.StopRequested(); ++s) {
      const int budget = std::max(1, options.max_evaluations / static_cast<int>(stages.size()));
      problem.set_backend(stages[s]);
      if (s > 0 && problem.best() != nullptr) u = problem.space().ToScaled(problem.best()->design);
      if (stages[s] == "ipopt") {
        // Each Ipopt iteration costs about 2n + 1 evaluations with central
        // differences of f and g, one with sensitivity gradients: the budget
        // in evaluations sets max_iter.
        const int iterations = std::max(1, sensitivity_gradient ? budget : budget / (2 * n + 1));
        const IpoptRun run = RunIpopt(problem, u, iterations, options.ipopt_tolerance, fd_step,
                                      sensitivity_gradient);
        last_status = run.status;
        any_ok = any_ok || run.ok;
        u = run.u;
      } else {
        const NloptRun run = RunNlopt(problem, stages[s], u, budget, options.xtol_rel,
                                      options.ftol_rel, options.failure_penalty, options.seed);
        last_status = run.result;
        any_ok = any_ok || run.ok;
        u = run.u;
      }
    }
  }

  result.interrupted = problem.StopRequested();
  result.evaluations = static_cast<long>(problem.history().size());
  result.replayed = problem.replayed_count();
  for (const auto& pe : problem.history()) result.failed += !pe.evaluation.ok();
  const ProblemEvaluation* best = problem.best();
  if (best == nullptr) {
    result.termination = "failed";
    result.message = "no evaluation produced a periodic orbit (" + last_status + ")";
  } else {
    result.design = best->design;
    result.evaluation = best->evaluation;
    result.objective = best->objective;
    result.feasible = best->feasible;
    const auto& labels = problem.constraint_labels();
    for (std::size_t j = 0; j < labels.size(); ++j) {
      ConstraintReport c;
      c.label = labels[j].text;
      c.metric = labels[j].metric;
      c.bound = labels[j].bound;
      c.value = best->evaluation.Metric(labels[j].metric);
      c.g = best->constraints[j];
      c.satisfied = c.g <= 1e-6;
      c.active = std::abs(c.g) <= options.active_tolerance;
      result.constraints.push_back(c);
    }
    if (!best->feasible) {
      result.termination = "infeasible";
      std::string violated;
      for (const auto& c : result.constraints) {
        if (!c.satisfied) {
          violated += (violated.empty() ? "" : "; ") + c.label + " (value " +
                      FormatNumber(c.value) + ")";
        }
      }
      result.message = "no feasible design found; violated: " + violated;
    } else {
      result.termination = any_ok ? "converged" : last_status;
      result.message = last_status;
    }
  }
  if (result.interrupted) {
    result.termination = "interrupted";
    result.message = "stopped on request after " + std::to_string(result.evaluations) +
                     " evaluations";
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return result;
}

}  // namespace dribble
