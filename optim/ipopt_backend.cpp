#include "optim/ipopt_backend.h"

#include <mutex>
#include <stdexcept>

#include "optim/ipopt_plugin.h"
#include "optim/plugin_loader.h"

namespace dribble {

namespace {

// DesignProblem as the plug-in's IpoptProblem. The sensitivity gradient
// needs the evaluation at its point: the last one, which Ipopt always asks
// for first (re-evaluated otherwise).
class DesignIpoptProblem final : public IpoptProblem {
 public:
  explicit DesignIpoptProblem(DesignProblem& problem) : problem_(problem) {}
  int NumVariables() const override { return problem_.NumVariables(); }
  int NumConstraints() const override { return problem_.NumConstraints(); }
  bool StopRequested() const override { return problem_.StopRequested(); }
  bool Evaluate(const std::vector<double>& u, double* f, std::vector<double>* g) override {
    last_u_ = u;
    last_ = problem_.Evaluate(u);
    *f = last_.objective;
    *g = last_.constraints;
    return last_.evaluation.ok();
  }
  bool Gradient(const std::vector<double>& u, double h, std::vector<double>* grad_f,
                std::vector<double>* jac_g) override {
    if (u != last_u_) {
      double f = 0.0;
      std::vector<double> g;
      if (!Evaluate(u, &f, &g)) return false;
    }
    ProblemGradient gradient = problem_.Gradient(u, last_, h);
    if (!gradient.ok) return false;
    *grad_f = std::move(gradient.objective);
    *jac_g = std::move(gradient.constraints);
    return true;
  }

 private:
  DesignProblem& problem_;
  std::vector<double> last_u_;
  ProblemEvaluation last_;
};

using RunFunction = decltype(&dribble_run_ipopt);

// libdribble_ipopt.so from the build tree, the installation this was built
// for, or ../lib/dribble/ beside a relocated executable; loaded once, never
// closed.
RunFunction LoadPlugin() {
  static std::once_flag once;
  static RunFunction run = nullptr;
  static std::string errors;
  std::call_once(once, [] {
    run = reinterpret_cast<RunFunction>(
        LoadPluginSymbol({DRIBBLE_IPOPT_PLUGIN_BUILD_PATH, DRIBBLE_IPOPT_PLUGIN_INSTALL_PATH,
                          ExecutableDirectory() + "../lib/dribble/libdribble_ipopt.so"},
                         "dribble_run_ipopt", &errors));
  });
  if (run == nullptr) throw std::runtime_error("the Ipopt plug-in could not be loaded:" + errors);
  return run;
}

}  // namespace

IpoptRun RunIpopt(DesignProblem& problem, const std::vector<double>& u0, int max_iterations,
                  double tolerance, double fd_step, bool sensitivity_gradient) {
  const RunFunction run_ipopt = LoadPlugin();
  DesignIpoptProblem adapter(problem);
  IpoptSettings settings;
  settings.max_iterations = max_iterations;
  settings.tolerance = tolerance;
  settings.fd_step = fd_step;
  settings.sensitivity_gradient = sensitivity_gradient;
  IpoptOutcome outcome;
  run_ipopt(&adapter, &u0, &settings, &outcome);
  IpoptRun run;
  run.status = outcome.status;
  run.ok = outcome.ok;
  run.u = outcome.u;
  return run;
}

}  // namespace dribble
