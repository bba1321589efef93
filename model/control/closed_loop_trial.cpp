#include "model/control/closed_loop_trial.h"

#include "model/simulation/observer_fan.h"

namespace dribble {

ClosedLoopTrial RunClosedLoopTrial(const DribbleModel& model, const SolverParams& solver,
                                   const SimulationOptions& options, const HybridState& start,
                                   RunWiring wiring) {
  ClosedLoopTrial trial;
  ClosedLoop loop(model);
  loop.Reset(start.t, start.x, start.mode);
  loop.set_log(&trial.log);
  PeriodMetricsRecorder recorder(model);
  ObserverFan fan({&recorder, wiring.observer});
  wiring.observer = &fan;
  wiring.sampled = &loop;
  HybridSimulator simulator(model, solver);
  trial.result = simulator.Run(start, options, wiring);
  trial.plant = recorder.periods();
  const ControllerParams& controller = model.params().controller;
  trial.periods = SummariseClosedLoop(trial.log, controller.setpoint, start.t, model.period());
  trial.summary =
      SummariseClosedLoopRun(trial.periods, trial.result.periods_completed,
                             trial.result.status.outcome == SimulationOutcome::kBallLost);
  return trial;
}

}  // namespace dribble
