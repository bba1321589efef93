// Open-loop simulation speed (issue 2 targets: >= 2000 periods/s for
// paper_1dof.json, >= 300 periods/s for paper_6dof.json, one core).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <stdexcept>

#include "bench/bench_support.h"
#include "model/simulation/period_metrics.h"
#include "model/simulation/simulator.h"
#include "model/system/dribble_model.h"

namespace dribble {
namespace {

using bench::LoadShippedStudy;

// 100 periods per iteration; items = periods, so the "items_per_second"
// column is periods per second.
void SimulateHundredPeriods(benchmark::State& state, const std::string& study_name,
                            bool with_metrics) {
  const Study study = LoadShippedStudy(study_name);
  const DribbleModel model(study.model, study.initial_state.position);
  SimulationOptions options = study.simulate;
  options.periods = 100;
  long steps = 0;
  for (auto _ : state) {
    HybridSimulator simulator(model, study.solver);
    PeriodMetricsRecorder metrics(model);
    const SimulationResult r = simulator.Run(MakeHybridState(model, study.initial_state), options,
                                             with_metrics ? &metrics : nullptr);
    if (!r.status.ok()) state.SkipWithError(r.status.message.c_str());
    steps = r.stats.steps;
    benchmark::DoNotOptimize(r.final_state.x.data());
  }
  state.SetItemsProcessed(state.iterations() * options.periods);
  state.counters["steps_per_period"] = static_cast<double>(steps) / options.periods;
}

void BM_Paper1Dof(benchmark::State& s) { SimulateHundredPeriods(s, "paper_1dof.json", false); }
void BM_Paper1DofWithMetrics(benchmark::State& s) {
  SimulateHundredPeriods(s, "paper_1dof.json", true);
}
void BM_Paper6Dof(benchmark::State& s) { SimulateHundredPeriods(s, "paper_6dof.json", false); }
void BM_Paper6DofWithMetrics(benchmark::State& s) {
  SimulateHundredPeriods(s, "paper_6dof.json", true);
}

BENCHMARK(BM_Paper1Dof)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Paper1DofWithMetrics)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Paper6Dof)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Paper6DofWithMetrics)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dribble
