// Optimisation speed (issue 4 target: the default study's optimisation, 3
// variables and 4 constraints, <= 5 s wall), and the cost of one Ipopt
// gradient by finite differences of whole evaluations against the
// parameter-sensitivity gradient (optim/sensitivity_gradient.h).
#include <benchmark/benchmark.h>

#include "bench/bench_support.h"
#include "optim/design_problem.h"
#include "optim/optimizer.h"

namespace dribble {
namespace {

EvaluationSettings Settings(const Study& study) { return StudyOrbitSettings(study); }

DesignProblem DefaultProblem(const Study& study) {
  const OptimizeSettings& o = study.optimize_settings;
  return DesignProblem(study.model, study.initial_state, Settings(study),
                       DesignSpace(o.variables, study.model), o.objective);
}

// The default study's optimize section as shipped (its back-end), or with
// Ipopt and the given gradient.
void Optimisation(benchmark::State& state, const std::string& backend, GradientMethod gradient) {
  const Study study = bench::LoadShippedStudy("default.json");
  OptimizerOptions options = study.optimize_settings.optimizer;
  if (!backend.empty()) options.backend = backend;
  options.gradient = gradient;
  long evaluations = 0;
  for (auto _ : state) {
    DesignProblem problem = DefaultProblem(study);
    const OptimizationResult r = Optimize(problem, options, study.solver.rtol);
    if (!r.feasible) {
      state.SkipWithError(r.message.c_str());
      return;
    }
    evaluations = r.evaluations;
    benchmark::DoNotOptimize(r.objective);
  }
  state.counters["evaluations"] = static_cast<double>(evaluations);
}

void BM_DefaultOptimisation(benchmark::State& state) {
  Optimisation(state, "", GradientMethod::kAuto);
}
void BM_DefaultStudyIpoptFd(benchmark::State& state) {
  Optimisation(state, "ipopt", GradientMethod::kFiniteDifference);
}
void BM_DefaultStudyIpoptSensitivity(benchmark::State& state) {
  Optimisation(state, "ipopt", GradientMethod::kSensitivity);
}

// One gradient of f and g at the initial design, after its evaluation.
void BM_DesignGradient(benchmark::State& state) {
  const bool sensitivity = state.range(0) == 1;
  const Study study = bench::LoadShippedStudy("default.json");
  DesignProblem problem = DefaultProblem(study);
  const std::vector<double> u = problem.space().ToScaled(problem.space().Initial());
  const ProblemEvaluation centre = problem.Evaluate(u);
  const double h = 2.15e-3;  // the default step at rtol 1e-8: cbrt(rtol)
  for (auto _ : state) {
    if (sensitivity) {
      const ProblemGradient g = problem.Gradient(u, centre, h);
      if (!g.ok) {
        state.SkipWithError(g.message.c_str());
        return;
      }
      benchmark::DoNotOptimize(g.objective.data());
    } else {
      for (int i = 0; i < problem.NumVariables(); ++i) {
        std::vector<double> up = u, down = u;
        up[i] += h;
        down[i] -= h;
        benchmark::DoNotOptimize(problem.Evaluate(up).objective);
        benchmark::DoNotOptimize(problem.Evaluate(down).objective);
      }
    }
  }
  state.SetLabel(sensitivity ? "sensitivity" : "fd");
}

}  // namespace

BENCHMARK(BM_DefaultOptimisation)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_DefaultStudyIpoptFd)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DefaultStudyIpoptSensitivity)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DesignGradient)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace dribble
