#include "optim/ipopt_backend.h"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>

namespace dribble {

namespace {

using Ipopt::Index;
using Ipopt::Number;

class DesignTnlp : public Ipopt::TNLP {
 public:
  DesignTnlp(DesignProblem& problem, std::vector<double> u0, double h, bool sensitivity_gradient)
      : problem_(problem), u0_(std::move(u0)), h_(h), sensitivity_gradient_(sensitivity_gradient) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = problem_.NumVariables();
    m = problem_.NumConstraints();
    nnz_jac = n * m;
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = 0.0;
      x_u[i] = 1.0;
    }
    for (Index j = 0; j < m; ++j) {
      g_l[j] = -2e19;  // Ipopt's "no lower bound"
      g_u[j] = 0.0;
    }
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    for (Index i = 0; i < n; ++i) x[i] = u0_[i];
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    if (!Sample(n, x)) return false;
    f = centre_.objective;
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    if (!Sample(n, x)) return false;
    for (Index j = 0; j < m; ++j) g[j] = centre_.constraints[j];
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    if (!Derivatives(n, x)) return false;
    for (Index i = 0; i < n; ++i) grad[i] = grad_f_[i];
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* rows, Index* cols,
                  Number* values) override {
    if (values == nullptr) {
      for (Index j = 0, k = 0; j < m; ++j) {
        for (Index i = 0; i < n; ++i, ++k) {
          rows[k] = j;
          cols[k] = i;
        }
      }
      return true;
    }
    if (!Derivatives(n, x)) return false;
    for (Index j = 0, k = 0; j < m; ++j) {
      for (Index i = 0; i < n; ++i, ++k) values[k] = jac_g_[j * n + i];
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    final_.assign(x, x + n);
  }
  // Ctrl-C: Ipopt stops with User_Requested_Stop after the iteration.
  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number,
                             Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    return !problem_.StopRequested();
  }
  const std::vector<double>& final_point() const { return final_; }

 private:
  // f and g at x, evaluated once per point.
  bool Sample(Index n, const Number* x) {
    if (!has_centre_ || !std::equal(x, x + n, centre_u_.begin())) {
      // Interrupted within an iteration: a failed evaluation, not a new one.
      if (problem_.StopRequested()) return false;
      centre_u_.assign(x, x + n);
      centre_ = problem_.Evaluate(centre_u_);
      has_centre_ = true;
      has_derivatives_ = false;
    }
    return centre_.evaluation.ok() && std::isfinite(centre_.objective);
  }
  // Central differences (one-sided at a bound) of f and every g.
  bool Derivatives(Index n, const Number* x) {
    if (!Sample(n, x)) return false;
    if (has_derivatives_) return true;
    if (sensitivity_gradient_) {
      if (problem_.StopRequested()) return false;
      ProblemGradient g = problem_.Gradient(centre_u_, centre_, h_);
      if (!g.ok) return false;  // Ipopt cuts the step, as for a failed evaluation
      grad_f_ = std::move(g.objective);
      jac_g_ = std::move(g.constraints);
      has_derivatives_ = true;
      return true;
    }
    const int m = problem_.NumConstraints();
    grad_f_.assign(n, 0.0);
    jac_g_.assign(static_cast<std::size_t>(n) * m, 0.0);
    for (Index i = 0; i < n; ++i) {
      if (problem_.StopRequested()) return false;
      std::vector<double> up = centre_u_, down = centre_u_;
      const double hi = std::min(h_, 1.0 - centre_u_[i]);
      const double lo = std::min(h_, centre_u_[i]);
      up[i] += hi;
      down[i] -= lo;
      const ProblemEvaluation a = hi > 0.0 ? problem_.Evaluate(up) : centre_;
      const ProblemEvaluation b = lo > 0.0 ? problem_.Evaluate(down) : centre_;
      if (!a.evaluation.ok() || !b.evaluation.ok()) return false;
      const double span = hi + lo;
      grad_f_[i] = (a.objective - b.objective) / span;
      for (int j = 0; j < m; ++j) jac_g_[j * n + i] = (a.constraints[j] - b.constraints[j]) / span;
    }
    has_derivatives_ = true;
    return true;
  }

  DesignProblem& problem_;
  std::vector<double> u0_;
  double h_;
  bool sensitivity_gradient_;
  std::vector<double> centre_u_;
  ProblemEvaluation centre_;
  bool has_centre_ = false, has_derivatives_ = false;
  std::vector<double> grad_f_, jac_g_, final_;
};

std::string StatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "solve_succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "solved_to_acceptable_level";
    case Ipopt::Infeasible_Problem_Detected: return "infeasible_problem_detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "search_direction_too_small";
    case Ipopt::Diverging_Iterates: return "diverging_iterates";
    case Ipopt::User_Requested_Stop: return "user_requested_stop";
    case Ipopt::Feasible_Point_Found: return "feasible_point_found";
    case Ipopt::Maximum_Iterations_Exceeded: return "max_iterations";
    case Ipopt::Restoration_Failed: return "restoration_failed";
    case Ipopt::Error_In_Step_Computation: return "error_in_step_computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "max_cpu_time";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "not_enough_degrees_of_freedom";
    case Ipopt::Invalid_Problem_Definition: return "invalid_problem_definition";
    case Ipopt::Invalid_Option: return "invalid_option";
    case Ipopt::Invalid_Number_Detected: return "invalid_number_detected";
    default: return "internal_error";
  }
}

}  // namespace

IpoptRun RunIpopt(DesignProblem& problem, const std::vector<double>& u0, int max_iterations,
                  double tolerance, double fd_step, bool sensitivity_gradient) {
  IpoptRun run;
  Ipopt::SmartPtr<DesignTnlp> tnlp = new DesignTnlp(problem, u0, fd_step, sensitivity_gradient);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetNumericValue("tol", tolerance);
  app->Options()->SetNumericValue("acceptable_tol", 10 * tolerance);
  app->Options()->SetIntegerValue("max_iter", max_iterations);
  // Constraints are scaled metrics carrying the integrator's error: a
  // violation of 1e-6 is within their noise.
  app->Options()->SetNumericValue("constr_viol_tol", 1e-6);
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    run.status = "initialisation_failed";
    return run;
  }
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(tnlp);
  run.status = StatusName(status);
  run.ok = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  run.u = tnlp->final_point().empty() ? u0 : tnlp->final_point();
  return run;
}

}  // namespace dribble
