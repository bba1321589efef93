// Downstream use of the installed dribble package: a simulation through
// dribble::model, and the optimisation of a shipped study through
// dribble::cli, which links dribble::optim and with it NLopt, Ipopt and
// SQLite (private dependencies of static libraries, which the package's
// config file must find for this program to link at all).
//
// Prints "key value" lines that run_consumer_test.cmake checks; exits 1 when
// the library reports a failure.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

#include "cli/optimize_command.h"
#include "model/simulation/period_metrics.h"
#include "model/simulation/simulator.h"
#include "model/system/dribble_model.h"
#include "model/system/model_params.h"

namespace {

int Simulate() {
  // Default parameters, except the hand phase: pi puts t = 0 in flight with
  // the ball falling, where the initial state below lies near the stable
  // period-1 orbit (studies/default.json, README "Worked example").
  dribble::ModelParams params;
  params.hand.trajectory.sine.phase = M_PI;
  dribble::InitialState initial;
  initial.position = {0.0, 0.0, 0.6214};
  initial.velocity = {0.0, 0.0, -3.8673};

  const dribble::DribbleModel model(params);
  dribble::HybridSimulator simulator(model, dribble::SolverParams{});
  dribble::PeriodMetricsRecorder metrics(model);
  dribble::SimulationOptions options;
  options.periods = 2;
  const dribble::SimulationResult result =
      simulator.Run(dribble::MakeHybridState(model, initial), options, &metrics);

  std::printf("outcome %s\n", dribble::ToString(result.status.outcome).c_str());
  std::printf("periods_completed %d\n", result.periods_completed);
  if (!result.status.ok() || metrics.periods().size() != 2) {
    std::printf("message %s\n", result.status.message.c_str());
    return 1;
  }
  for (const auto& period : metrics.periods()) {
    std::printf("apex_height_%d %.6f\n", period.index, period.apex_height);
    std::printf("hand_contacts_%d %d\n", period.index, period.hand_contacts);
    std::printf("peak_deflection_%d %.6f\n", period.index, period.peak_deflection);
  }
  return 0;
}

int Optimize(const std::string& store_dir) {
  dribble::OptimizeCommandOptions options;
  options.study_path = std::string(CONSUMER_STUDIES_DIR) + "/default.json";
  options.store_path = store_dir + "/store.sqlite";
  options.progress = false;
  std::ostringstream out, err;
  const int code = dribble::RunOptimize(options, out, err);
  std::printf("optimize_exit %d\n", code);
  std::printf("store_written %d\n", std::filesystem::exists(options.store_path) ? 1 : 0);
  if (code != 0) std::cerr << err.str();
  return code == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: package_consumer STORE_DIR\n";
    return 2;
  }
  const int simulated = Simulate();
  const int optimized = Optimize(argv[1]);
  return simulated != 0 || optimized != 0 ? 1 : 0;
}
