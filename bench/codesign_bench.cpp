// Co-design speed (issue 18 targets: one closed-loop design evaluation of
// 20 cycles in 6-DoF <= 0.3 s; the shipped co-design study <= 10 min on
// 2 cores).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <sstream>

#include "bench/bench_support.h"
#include "cli/optimize_command.h"
#include "cli/study_evaluation.h"

namespace dribble {
namespace {

using bench::LoadShippedStudy;

// One nominal closed-loop trial of codesign_6dof.json (20 cycles, noise
// at the study's robustness levels with one seed).
void BM_ClosedLoopDesignEvaluation6Dof(benchmark::State& state) {
  Study study = LoadShippedStudy("codesign_6dof.json");
  const RobustnessOptions& noise = study.optimize_settings.robustness;
  study.model.controller.sensor.force_noise = noise.sensor_noise.force.value_or(0.0);
  study.model.controller.sensor.torque_noise = noise.sensor_noise.torque.value_or(0.0);
  const SampleEvaluator evaluate = StudySampleEvaluator(study, study.optimize_settings.scoring);
  for (auto _ : state) {
    const DesignEvaluation e = evaluate(study.model);
    if (!e.ok()) state.SkipWithError(e.message.c_str());
    benchmark::DoNotOptimize(e.metrics.data());
  }
}
BENCHMARK(BM_ClosedLoopDesignEvaluation6Dof)->Unit(benchmark::kMillisecond);

// The whole shipped study on 2 threads, from an empty store each time.
void BM_CoDesignStudy(benchmark::State& state) {
  const auto dir = std::filesystem::temp_directory_path() / "dribble_codesign_bench";
  for (auto _ : state) {
    std::filesystem::remove_all(dir);
    OptimizeCommandOptions options;
    options.study_path = std::string(DRIBBLE_SOURCE_DIR_DEFAULT) + "/studies/codesign_6dof.json";
    options.progress = false;
    options.threads = 2;
    options.out_dir = dir.string();
    std::ostringstream out, err;
    if (RunOptimize(options, out, err) != 0) state.SkipWithError(err.str().c_str());
  }
}
BENCHMARK(BM_CoDesignStudy)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace dribble
