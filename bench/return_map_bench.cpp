// Return-map speed (issue 3 targets, rtol 1e-10: fixed point + monodromy of
// paper_1dof <= 0.5 ms from a guess near the orbit, 6-DoF <= 20 ms; a
// 100 x 100 sweep <= 20 s on 2 threads with a speed-up >= 1.8).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#include "bench/bench_support.h"
#include "model/analysis/parameter_sweep.h"
#include "model/analysis/periodic_orbit.h"
#include "model/system/dribble_model.h"

namespace dribble {
namespace {

// The shipped study at the return-map targets' rtol of 1e-10.
Study Load(const std::string& name) {
  Study s = bench::LoadShippedStudy(name);
  s.solver.rtol = 1e-10;
  s.solver.atol = 1e-12;
  s.solver.atol_bristle = 1e-13;
  return s;
}

// `profiled`: the same solve with every callback timed (the timers make it
// slower; the shares are the result).
// `jacobian`: Newton's matrix (the default Broyden; kExact, a monodromy at
// every trial, is the reference it is measured against).
void FixedPointAndMonodromy(benchmark::State& state, const std::string& name, bool profiled,
                            NewtonJacobian jacobian = NewtonJacobian::kBroyden,
                            IntegrationMethod method = IntegrationMethod::kAuto) {
  Study study = Load(name);
  study.solver.method = method;
  const DribbleModel model(study.model, study.initial_state.position);
  const std::vector<double> x0 = model.MakeState(study.initial_state);
  ReturnMapOptions map_options;
  map_options.profile = profiled;
  ReturnMap map(model, study.solver, map_options, x0);
  OrbitOptions options;
  // The converged orbit, then a guess 1 mm / 1 cm/s off it.
  const PeriodicOrbit reference = FindPeriodicOrbit(map, map.StartPoint(), options);
  if (!reference.ok()) {
    state.SkipWithError(reference.message.c_str());
    return;
  }
  Eigen::VectorXd guess = reference.fixed_point;
  for (int i = 0; i < guess.size(); ++i) guess[i] += (i % 2 == 0 ? 1e-3 : -1e-2);
  map.ResetProfile();
  map.ResetCounts();
  options.jacobian = jacobian;
  int iterations = 0;
  for (auto _ : state) {
    const PeriodicOrbit orbit = FindPeriodicOrbit(map, guess, options);
    iterations = orbit.newton_iterations;
    benchmark::DoNotOptimize(orbit.floquet.spectral_radius);
  }
  state.counters["newton_iterations"] = iterations;
  const double solves = static_cast<double>(state.iterations());
  state.counters["sensitivity_maps"] = map.counts().with_sensitivities / solves;
  state.counters["plain_maps"] = map.counts().plain / solves;
  if (profiled) bench::ReportProfile(state, map.profile());
}

void BM_FixedPointAndMonodromy1Dof(benchmark::State& s) {
  FixedPointAndMonodromy(s, "paper_1dof.json", false);
}
void BM_FixedPointAndMonodromy6Dof(benchmark::State& s) {
  FixedPointAndMonodromy(s, "paper_6dof.json", false);
}
// The same solves on CVODES (Adams), for the back-ends' ratio in one run.
void BM_FixedPointAndMonodromy1DofAdams(benchmark::State& s) {
  FixedPointAndMonodromy(s, "paper_1dof.json", false, NewtonJacobian::kBroyden,
                         IntegrationMethod::kAdams);
}
void BM_FixedPointAndMonodromy6DofAdams(benchmark::State& s) {
  FixedPointAndMonodromy(s, "paper_6dof.json", false, NewtonJacobian::kBroyden,
                         IntegrationMethod::kAdams);
}
void BM_FixedPointAndMonodromy1DofExact(benchmark::State& s) {
  FixedPointAndMonodromy(s, "paper_1dof.json", false, NewtonJacobian::kExact);
}
void BM_FixedPointAndMonodromy6DofExact(benchmark::State& s) {
  FixedPointAndMonodromy(s, "paper_6dof.json", false, NewtonJacobian::kExact);
}
void BM_FixedPointAndMonodromy1DofChord(benchmark::State& s) {
  FixedPointAndMonodromy(s, "paper_1dof.json", false, NewtonJacobian::kChord);
}
void BM_FixedPointAndMonodromy6DofChord(benchmark::State& s) {
  FixedPointAndMonodromy(s, "paper_6dof.json", false, NewtonJacobian::kChord);
}

// Finger stiffness (E) x hand period, n x n points; the 100 x 100 target is
// extrapolated from the per-point time (the sweep's cost is linear in points).
// `jacobian`: Newton's matrix (kExact: the full-sensitivity reference).
void StiffnessPeriodSweep(benchmark::State& state, NewtonJacobian jacobian) {
  const Study study = Load("paper_1dof.json");
  SweepOptions options;
  const int n = static_cast<int>(state.range(0));
  options.first = {"model.finger.youngs_modulus", 1e11, 4e11, n, true, {}};
  options.second = SweepAxis{"model.hand.trajectory.period", 0.42, 0.48, n, false, {}};
  options.threads = static_cast<int>(state.range(1));
  options.locate_bifurcations = false;
  OrbitOptions orbit_options;
  orbit_options.jacobian = jacobian;
  int converged = 0;
  for (auto _ : state) {
    SweepProblem problem;
    problem.base = study.model;
    problem.start = {study.initial_state, study.has_initial_state};
    problem.orbit.solver = study.solver;
    problem.orbit.orbit = orbit_options;
    const SweepResult r = RunSweep(problem, options);
    converged = static_cast<int>(std::count_if(r.points.begin(), r.points.end(),
                                               [](const SweepPoint& p) { return p.ok(); }));
    benchmark::DoNotOptimize(r.points.data());
  }
  state.SetItemsProcessed(state.iterations() * n * n);  // items/s = points per second
  // Robustness: as many orbits found as with the full-sensitivity Newton.
  state.counters["converged_points"] = converged;
}
void BM_StiffnessPeriodSweep(benchmark::State& s) {
  StiffnessPeriodSweep(s, NewtonJacobian::kBroyden);
}
void BM_StiffnessPeriodSweepExact(benchmark::State& s) {
  StiffnessPeriodSweep(s, NewtonJacobian::kExact);
}

void BM_ProfiledFixedPoint1Dof(benchmark::State& s) {
  FixedPointAndMonodromy(s, "paper_1dof.json", true);
}
void BM_ProfiledFixedPoint6Dof(benchmark::State& s) {
  FixedPointAndMonodromy(s, "paper_6dof.json", true);
}

BENCHMARK(BM_FixedPointAndMonodromy1Dof)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ProfiledFixedPoint1Dof)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ProfiledFixedPoint6Dof)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FixedPointAndMonodromy6Dof)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FixedPointAndMonodromy1DofAdams)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FixedPointAndMonodromy6DofAdams)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FixedPointAndMonodromy1DofExact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FixedPointAndMonodromy6DofExact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FixedPointAndMonodromy1DofChord)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FixedPointAndMonodromy6DofChord)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StiffnessPeriodSweep)
    ->Args({20, 1})
    ->Args({20, 2})
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK(BM_StiffnessPeriodSweepExact)->Args({20, 1})->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
}  // namespace dribble
BENCHMARK_MAIN();
