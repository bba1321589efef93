#pragma once
/// Shared helpers of the closed-loop tests: load a shipped study, run it
/// closed loop and collect the per-cycle controller and plant metrics.
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/study.h"
#include "model/control/closed_loop_trial.h"
#include "model/simulation/period_metrics.h"
#include "model/simulation/simulator.h"
#include "test_support.h"

namespace dribble::testing {

/// A study of `studies/`, parsed; throws with the parser's report otherwise.
inline Study LoadShippedStudy(const std::string& name) {
  const StudyParseResult r = LoadStudy(SourceDir() + "/studies/" + name);
  if (!r.ok()) throw std::runtime_error(r.report.ToString());
  return r.study;
}

/// `cycles` hand periods of the study's closed loop from its initial state;
/// `exact_servo` as RunWiring::exact_servo.
inline ClosedLoopTrial RunClosedLoop(const Study& study, int cycles, bool exact_servo = true) {
  const DribbleModel model(study.model, study.initial_state.position);
  SimulationOptions options = study.simulate;
  options.periods = cycles;
  RunWiring wiring;
  wiring.exact_servo = exact_servo;
  return RunClosedLoopTrial(model, study.solver, options,
                            MakeHybridState(model, study.initial_state), wiring);
}

}  // namespace dribble::testing
