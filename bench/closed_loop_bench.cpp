// Closed-loop speed (issue 5 targets: the 6-DoF closed loop with the 1 kHz
// controller >= 100x real time; Controller::Step <= 5 us).
#include <benchmark/benchmark.h>

#include "bench/bench_support.h"
#include "model/control/closed_loop.h"
#include "model/simulation/simulator.h"
#include "model/system/dribble_model.h"

namespace dribble {
namespace {

using bench::LoadShippedStudy;

// Simulated seconds per wall second is reported as "real_time_factor";
// `profiled`: every callback timed, the shares reported (bench_support.h).
void SimulateClosedLoop(benchmark::State& state, const std::string& study_name,
                        bool profiled = false) {
  const Study study = LoadShippedStudy(study_name);
  const DribbleModel model(study.model, study.initial_state.position);
  SimulationOptions options = study.simulate;
  options.periods = 5;
  options.profile = profiled;
  SimulationProfile profile;
  long steps = 0;
  for (auto _ : state) {
    HybridSimulator simulator(model, study.solver);
    const HybridState start = MakeHybridState(model, study.initial_state);
    ClosedLoop loop(model);
    loop.Reset(start.t, start.x, start.mode);
    RunWiring wiring;
    wiring.sampled = &loop;
    const SimulationResult r = simulator.Run(start, options, wiring);
    if (!r.status.ok()) state.SkipWithError(r.status.message.c_str());
    steps = r.stats.steps;
    profile += r.profile;
    benchmark::DoNotOptimize(r.final_state.x.data());
  }
  const double simulated = options.periods * model.period();
  state.counters["real_time_factor"] =
      benchmark::Counter(simulated * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["steps_per_period"] = static_cast<double>(steps) / options.periods;
  if (profiled) bench::ReportProfile(state, profile);
}

void BM_ClosedLoop3Dof(benchmark::State& s) {
  SimulateClosedLoop(s, "paper_3dof_closed_loop.json");
}
void BM_ClosedLoop6Dof(benchmark::State& s) {
  SimulateClosedLoop(s, "paper_6dof_closed_loop.json");
}
BENCHMARK(BM_ClosedLoop3Dof)->Unit(benchmark::kMillisecond);
void BM_ProfiledClosedLoop6Dof(benchmark::State& s) {
  SimulateClosedLoop(s, "paper_6dof_closed_loop.json", true);
}
BENCHMARK(BM_ClosedLoop6Dof)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ProfiledClosedLoop6Dof)->Unit(benchmark::kMillisecond);

// One controller sample in contact (the expensive branch: locator and
// sliding-mode update) and in flight.
void ControllerStep(benchmark::State& state, bool contact) {
  const Study study = LoadShippedStudy("paper_6dof_closed_loop.json");
  Controller controller(study.model.controller, MakeControllerPlantModel(study.model));
  ControllerMeasurement m;
  m.hand_position = Eigen::Vector3d(0.0, -0.15, 0.9);
  controller.Reset(m, Eigen::Vector3d(0.0, 0.0, 0.8), Eigen::Vector3d(0.0, 0.0, 1.0));
  m.force = contact ? Eigen::Vector3d(-120.0, 2.0, -4.0) : Eigen::Vector3d(3.4, 0.0, 0.0);
  m.torque = Eigen::Vector3d(0.0, -18.0, 0.3);
  int k = 0;
  for (auto _ : state) {
    m.t = 1e-3 * (k++ % 450);
    benchmark::DoNotOptimize(controller.Step(m).data());
  }
}
void BM_ControllerStepContact(benchmark::State& s) { ControllerStep(s, true); }
void BM_ControllerStepFlight(benchmark::State& s) { ControllerStep(s, false); }
BENCHMARK(BM_ControllerStepContact);
BENCHMARK(BM_ControllerStepFlight);

}  // namespace
}  // namespace dribble
