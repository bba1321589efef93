#pragma once
/// One evaluation of a finger design: its periodic orbit, multipliers and
/// every metric the objectives and constraints can use.
#include <string>
#include <utility>
#include <vector>

#include "model/analysis/orbit_solver.h"
#include "model/control/closed_loop_metrics.h"
#include "model/simulation/period_metrics.h"
#include "model/system/dribble_model.h"
#include "model/system/model_params.h"
#include "optim/evaluation_outcome.h"
#include "optim/metric_table.h"

namespace dribble {

/// Solver, map and Newton settings of a design's orbit solve (SolveOrbit's
/// policy: from the study's initial state, then after settle_periods of
/// simulation, then from the physics).
using EvaluationSettings = OrbitSettings;

struct DesignEvaluation {
  EvaluationOutcome outcome = EvaluationOutcome::kOk;
  std::string message;
  MetricValues metrics;  ///< orbit metrics (when ok) and static finger metrics (always)
  /// The orbit's state on its section (when ok; journalled in the store's
  /// orbit values): the next evaluations continue from it, and the
  /// sensitivity gradient starts there instead of solving the orbit again.
  SectionState on_orbit;
  bool ok() const { return outcome == EvaluationOutcome::kOk; }
  /// The metric's value, or NaN when absent.
  double Metric(const std::string& name) const;
};

/// Names of every metric an evaluation can report (optim/metric_table.h).
const std::vector<std::string>& DesignMetricNames();

/// `start`: the ball's lateral coordinates and, when given, the initial
/// state the orbit search starts from (else from the physics). `neighbour`
/// (nullable): the orbit of a nearby design, tried first (continuation).
DesignEvaluation EvaluateDesign(const ModelParams& params, const StartingPoint& start,
                                const EvaluationSettings& settings,
                                const SectionState* neighbour = nullptr);

/// The finger's static metrics (mass, first natural frequency, stiffness at
/// the contact point), known whatever the orbit does.
MetricValues FingerMetrics(const FingerParams& finger);
/// The metrics of `orbit` (spectral radius from its Floquet analysis, the
/// period's metrics, the safety factors and clamp moment of `finger`),
/// appended to `out`; non-finite values are left out.
void AppendOrbitMetrics(const FingerParams& finger, const PeriodicOrbit& orbit, MetricValues* out);

/// The metrics of one hand period (no spectral radius), non-finite ones
/// left out.
MetricValues PeriodMetricValues(const FingerParams& finger, const PeriodMetrics& period);
/// A closed-loop trial's summary as metrics, NaN ones left out.
MetricValues ClosedLoopMetricValues(const ClosedLoopSummary& summary);

/// The closed-loop trial of a co-design evaluation: `simulate.periods`
/// cycles from the study's initial state.
struct ClosedLoopTrialSettings {
  SolverParams solver;
  SimulationOptions simulate;
};

/// A design scored by a closed-loop trial instead of its periodic orbit
/// (the controller must be enabled): the finger's static metrics, the
/// worst period's metrics on each metric's adverse side (the last period's
/// where neither side is adverse), and the trial's summary. A lost ball is
/// an outcome kOk with ball_lost 1 and no steady-state metrics; an
/// integrator failure fails the evaluation.
DesignEvaluation EvaluateClosedLoopDesign(const ModelParams& params, const InitialState& start,
                                          const ClosedLoopTrialSettings& settings);

/// The periodic orbit of a design, as EvaluateDesign computes it.
OrbitSolution SolveDesignOrbit(const DribbleModel& model, const StartingPoint& start,
                               const EvaluationSettings& settings,
                               const SectionState* neighbour = nullptr);

}  // namespace dribble
