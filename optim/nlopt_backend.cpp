#include "optim/nlopt_backend.h"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace dribble {

namespace {

struct Algorithm {
  const char* name;
  nlopt_algorithm id;
  bool constraints;  ///< handles inequality constraints natively
};

const Algorithm kAlgorithms[] = {
    {"LN_COBYLA", NLOPT_LN_COBYLA, true},          {"LN_BOBYQA", NLOPT_LN_BOBYQA, false},
    {"LN_NELDERMEAD", NLOPT_LN_NELDERMEAD, false}, {"LN_SBPLX", NLOPT_LN_SBPLX, false},
    {"GN_DIRECT_L", NLOPT_GN_DIRECT_L, false},     {"GN_ISRES", NLOPT_GN_ISRES, true},
    {"GN_CRS2_LM", NLOPT_GN_CRS2_LM, false},
};

const Algorithm* Find(const std::string& name) {
  for (const Algorithm& a : kAlgorithms) {
    if (name == a.name) return &a;
  }
  return nullptr;
}

// NLopt asks for f and g separately at the same point: evaluate once.
struct Context {
  DesignProblem* problem = nullptr;
  nlopt_opt opt = nullptr;
  double failure_penalty = 0.0;
  std::vector<double> last_u;
  ProblemEvaluation last;  // a copy: the problem's history may reallocate
  bool has_last = false;
  double worst = -std::numeric_limits<double>::infinity();

  const ProblemEvaluation& At(const double* x) {
    const int n = problem->NumVariables();
    if (!has_last || !std::equal(x, x + n, last_u.begin())) {
      if (problem->StopRequested()) {
        // Interrupted: no further evaluation; NLopt returns NLOPT_FORCED_STOP
        // as soon as this call returns (the value is a penalty either way).
        nlopt_force_stop(opt);
        if (!has_last) {
          last.objective = std::numeric_limits<double>::quiet_NaN();
          last.constraints.assign(problem->NumConstraints(), 1.0);
        }
        return last;
      }
      last_u.assign(x, x + n);
      last = problem->Evaluate(last_u);
      has_last = true;
      if (std::isfinite(last.objective)) worst = std::max(worst, last.objective);
    }
    return last;
  }
};

double Objective(unsigned, const double* x, double* grad, void* data) {
  auto* c = static_cast<Context*>(data);
  (void)grad;  // derivative-free algorithms only
  const ProblemEvaluation& e = c->At(x);
  if (std::isfinite(e.objective)) return e.objective;
  // A failed evaluation (no orbit, ball lost...): worse than anything seen.
  return (std::isfinite(c->worst) ? c->worst : 0.0) + c->failure_penalty;
}

void Constraints(unsigned m, double* result, unsigned, const double* x, double* grad, void* data) {
  auto* c = static_cast<Context*>(data);
  (void)grad;
  const ProblemEvaluation& e = c->At(x);
  for (unsigned i = 0; i < m; ++i) result[i] = e.constraints[i];
}

std::string ResultName(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS:
      return "success";
    case NLOPT_STOPVAL_REACHED:
      return "stopval_reached";
    case NLOPT_FTOL_REACHED:
      return "ftol_reached";
    case NLOPT_XTOL_REACHED:
      return "xtol_reached";
    case NLOPT_MAXEVAL_REACHED:
      return "max_evaluations";
    case NLOPT_MAXTIME_REACHED:
      return "max_time";
    case NLOPT_FAILURE:
      return "failure";
    case NLOPT_INVALID_ARGS:
      return "invalid_args";
    case NLOPT_OUT_OF_MEMORY:
      return "out_of_memory";
    case NLOPT_ROUNDOFF_LIMITED:
      return "roundoff_limited";
    case NLOPT_FORCED_STOP:
      return "forced_stop";
    default:
      return "unknown";
  }
}

struct OptDeleter {
  void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};
using Opt = std::unique_ptr<std::remove_pointer<nlopt_opt>::type, OptDeleter>;

}  // namespace

bool IsNloptAlgorithm(const std::string& name) { return Find(name) != nullptr; }

NloptRun RunNlopt(DesignProblem& problem, const NloptRequest& request) {
  NloptRun run;
  const Algorithm* a = Find(request.algorithm);
  if (a == nullptr) {
    run.result = "unknown algorithm " + request.algorithm;
    return run;
  }
  const unsigned n = problem.NumVariables();
  const unsigned m = problem.NumConstraints();
  nlopt_srand(request.seed);  // ISRES and CRS2 are stochastic: seeded, so runs repeat
  const bool wrap = m > 0 && !a->constraints;
  // Algorithms without constraint support run inside an augmented Lagrangian.
  Opt opt(nlopt_create(wrap ? NLOPT_AUGLAG : a->id, n));
  Opt local;
  if (wrap) {
    local.reset(nlopt_create(a->id, n));
    nlopt_set_xtol_rel(local.get(), request.xtol_rel);
    nlopt_set_ftol_rel(local.get(), request.ftol_rel);
    nlopt_set_maxeval(local.get(), request.max_evaluations);
    nlopt_set_local_optimizer(opt.get(), local.get());
  }
  const std::vector<double> lower(n, 0.0), upper(n, 1.0);
  nlopt_set_lower_bounds(opt.get(), lower.data());
  nlopt_set_upper_bounds(opt.get(), upper.data());
  Context context;
  context.problem = &problem;
  context.opt = opt.get();
  context.failure_penalty = request.failure_penalty;
  nlopt_set_min_objective(opt.get(), &Objective, &context);
  if (m > 0) {
    const std::vector<double> tol(m, 1e-8);
    nlopt_add_inequality_mconstraint(opt.get(), m, &Constraints, &context, tol.data());
  }
  nlopt_set_maxeval(opt.get(), request.max_evaluations);
  nlopt_set_xtol_rel(opt.get(), request.xtol_rel);
  nlopt_set_ftol_rel(opt.get(), request.ftol_rel);
  // A scaled problem: initial steps of a tenth of the box.
  const std::vector<double> step(n, 0.1);
  nlopt_set_initial_step(opt.get(), step.data());
  std::vector<double> u = request.u0;
  double f = 0.0;
  const nlopt_result r = nlopt_optimize(opt.get(), u.data(), &f);
  run.result = ResultName(r);
  run.ok = r > 0 && r != NLOPT_MAXEVAL_REACHED && r != NLOPT_MAXTIME_REACHED;
  run.u = u;
  return run;
}

}  // namespace dribble
