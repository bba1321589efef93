#pragma once
/// `dribble simulate STUDY [--cycles N] [--out DIR] [--json]`
#include <optional>
#include <ostream>
#include <string>

#include "cli/study.h"
#include "model/control/closed_loop_trial.h"
#include "model/simulation/trajectory_recorder.h"

namespace dribble {

struct SimulateOptions {
  std::string study_path;
  /// Hand periods, in [1, kMaxStudyPeriods] (cli/study.h); absent: the study's
  /// simulate.cycles. 0 or less is bad input (it used to mean "absent").
  std::optional<int> cycles;
  std::string out_dir;  ///< "" : no files
  bool json = false;
};

/// Runs the command; returns the process exit code (0, 1 or 2).
int RunSimulate(const SimulateOptions& options, std::ostream& out, std::ostream& err);

/// The simulation `dribble simulate` runs (and the Python module's
/// simulate): `options.periods` periods of the study from `start`, closed
/// loop when the study's controller is enabled (then with the controller's
/// log), `wiring.observer` (the trajectory recorder) watching it. The
/// plant's period metrics are in `plant`; `log` and `periods` are empty in
/// open loop.
ClosedLoopTrial SimulateStudy(const DribbleModel& model, const SolverParams& solver,
                              const SimulationOptions& options, const HybridState& start,
                              RunWiring wiring);

/// The study's trajectory sampling interval: simulate.output_interval, or
/// one sample per period / 200.
double OutputInterval(const Study& study, const DribbleModel& model);

}  // namespace dribble
