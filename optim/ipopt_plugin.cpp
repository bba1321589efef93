// The Ipopt plug-in (optim/ipopt_plugin.h): the adapter of the design
// problem to Ipopt's TNLP, the only code that calls Ipopt. Gradients of f
// and g by central differences in the scaled design (one-sided at the
// bounds) or from parameter sensitivities, limited-memory Hessian. A failed
// evaluation returns false to Ipopt, which then cuts the step.
#include "optim/ipopt_plugin.h"

#include <algorithm>
#include <cmath>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

namespace dribble {

namespace {

using Ipopt::Index;
using Ipopt::Number;

class DesignTnlp : public Ipopt::TNLP {
 public:
  DesignTnlp(IpoptProblem& problem, std::vector<double> u0, double h, bool sensitivity_gradient)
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
    f = centre_f_;
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    if (!Sample(n, x)) return false;
    for (Index j = 0; j < m; ++j) g[j] = centre_g_[j];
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
      centre_ok_ = problem_.Evaluate(centre_u_, &centre_f_, &centre_g_);
      has_centre_ = true;
      has_derivatives_ = false;
    }
    return centre_ok_ && std::isfinite(centre_f_);
  }
  // Central differences (one-sided at a bound) of f and every g.
  bool Derivatives(Index n, const Number* x) {
    if (!Sample(n, x)) return false;
    if (has_derivatives_) return true;
    if (sensitivity_gradient_) {
      if (problem_.StopRequested()) return false;
      // A failed gradient: Ipopt cuts the step, as for a failed evaluation.
      if (!problem_.Gradient(centre_u_, h_, &grad_f_, &jac_g_)) return false;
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
      double fa = centre_f_, fb = centre_f_;
      std::vector<double> ga = centre_g_, gb = centre_g_;
      if (hi > 0.0 && !problem_.Evaluate(up, &fa, &ga)) return false;
      if (lo > 0.0 && !problem_.Evaluate(down, &fb, &gb)) return false;
      const double span = hi + lo;
      grad_f_[i] = (fa - fb) / span;
      for (int j = 0; j < m; ++j) jac_g_[j * n + i] = (ga[j] - gb[j]) / span;
    }
    has_derivatives_ = true;
    return true;
  }

  IpoptProblem& problem_;
  std::vector<double> u0_;
  double h_;
  bool sensitivity_gradient_;
  std::vector<double> centre_u_;
  double centre_f_ = 0.0;
  std::vector<double> centre_g_;
  bool centre_ok_ = false, has_centre_ = false, has_derivatives_ = false;
  std::vector<double> grad_f_, jac_g_, final_;
};

std::string StatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "solve_succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "solved_to_acceptable_level";
    case Ipopt::Infeasible_Problem_Detected:
      return "infeasible_problem_detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "search_direction_too_small";
    case Ipopt::Diverging_Iterates:
      return "diverging_iterates";
    case Ipopt::User_Requested_Stop:
      return "user_requested_stop";
    case Ipopt::Feasible_Point_Found:
      return "feasible_point_found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "max_iterations";
    case Ipopt::Restoration_Failed:
      return "restoration_failed";
    case Ipopt::Error_In_Step_Computation:
      return "error_in_step_computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "max_cpu_time";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "not_enough_degrees_of_freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "invalid_problem_definition";
    case Ipopt::Invalid_Option:
      return "invalid_option";
    case Ipopt::Invalid_Number_Detected:
      return "invalid_number_detected";
    default:
      return "internal_error";
  }
}

}  // namespace

}  // namespace dribble

extern "C" void dribble_run_ipopt(dribble::IpoptProblem* problem, const std::vector<double>* start,
                                  const dribble::IpoptSettings* settings,
                                  dribble::IpoptOutcome* outcome) {
  using namespace dribble;
  const std::vector<double>& u0 = *start;
  const IpoptSettings& s = *settings;
  IpoptOutcome& run = *outcome;
  Ipopt::SmartPtr<DesignTnlp> tnlp =
      new DesignTnlp(*problem, u0, s.fd_step, s.sensitivity_gradient);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetNumericValue("tol", s.tolerance);
  app->Options()->SetNumericValue("acceptable_tol", 10 * s.tolerance);
  app->Options()->SetIntegerValue("max_iter", s.max_iterations);
  // Constraints are scaled metrics carrying the integrator's error: a
  // violation of 1e-6 is within their noise.
  app->Options()->SetNumericValue("constr_viol_tol", 1e-6);
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    run.status = "initialisation_failed";
    return;
  }
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(tnlp);
  run.status = StatusName(status);
  run.ok = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  run.u = tnlp->final_point().empty() ? u0 : tnlp->final_point();
}
