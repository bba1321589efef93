#pragma once
/// A closed-loop trial: the sampled closed loop run for a number of hand
/// periods from a start (the ball off the set-point, the observer's guess
/// off the ball), with the controller's log, the plant's period metrics and
/// the run's summary. What `dribble simulate` runs for a closed-loop study,
/// and what a co-design evaluation scores.
#include <vector>

#include "model/control/closed_loop.h"
#include "model/control/closed_loop_metrics.h"
#include "model/simulation/period_metrics.h"
#include "model/simulation/simulator.h"

namespace dribble {

struct ClosedLoopTrial {
  SimulationResult result;
  std::vector<ControllerSample> log;
  std::vector<ClosedLoopPeriodMetrics> periods;  ///< SummariseClosedLoop, one per cycle begun
  std::vector<PeriodMetrics> plant;              ///< completed periods
  ClosedLoopSummary summary;
};

/// Runs `options.periods` periods of `model`'s closed loop (its controller
/// must be enabled) from `start`. `wiring` may add an observer (it sees the
/// run too), a stop request and the reference servo; the trial plugs in its
/// own controller (wiring.sampled). Each call owns its controller, sensor
/// and integrator: trials run concurrently on separate threads.
ClosedLoopTrial RunClosedLoopTrial(const DribbleModel& model, const SolverParams& solver,
                                   const SimulationOptions& options, const HybridState& start,
                                   RunWiring wiring = {});

}  // namespace dribble
