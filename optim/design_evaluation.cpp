#include "optim/design_evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/control/closed_loop_trial.h"
#include "model/physics/finger.h"
#include "model/system/dribble_model.h"
#include "optim/metric_table.h"

namespace dribble {

double DesignEvaluation::Metric(const std::string& name) const {
  for (const auto& [key, value] : metrics) {
    if (key == name) return value;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

const std::vector<std::string>& DesignMetricNames() { return MetricNames(); }

OrbitSolution SolveDesignOrbit(const DribbleModel& model, const StartingPoint& start,
                               const EvaluationSettings& settings, const SectionState* neighbour) {
  OrbitRequest request;
  request.settings = settings;
  request.initial = start.initial();
  request.neighbour = neighbour;
  return SolveOrbit(model, request);
}

MetricValues FingerMetrics(const FingerParams& f) {
  return MetricValuesOf(MetricSource::kFinger, {&f, nullptr, nullptr, nullptr});
}

MetricValues PeriodMetricValues(const FingerParams& f, const PeriodMetrics& m) {
  return MetricValuesOf(MetricSource::kPeriod, {&f, &m, nullptr, nullptr});
}

MetricValues ClosedLoopMetricValues(const ClosedLoopSummary& s) {
  return MetricValuesOf(MetricSource::kClosedLoop, {nullptr, nullptr, nullptr, &s});
}

void AppendOrbitMetrics(const FingerParams& f, const PeriodicOrbit& orbit, MetricValues* out) {
  const MetricInputs inputs{&f, &orbit.metrics, &orbit.floquet, nullptr};
  for (const MetricSource source : {MetricSource::kOrbit, MetricSource::kPeriod}) {
    for (auto& entry : MetricValuesOf(source, inputs)) out->push_back(std::move(entry));
  }
}

namespace {

// Each period metric at its worst period (the last where neither side is
// adverse); a metric some period lacks is judged over the periods with it.
MetricValues WorstPeriodMetrics(const FingerParams& f, const std::vector<PeriodMetrics>& periods) {
  MetricValues worst;
  for (const PeriodMetrics& period : periods) {
    for (const auto& [name, value] : PeriodMetricValues(f, period)) {
      auto slot = std::find_if(worst.begin(), worst.end(),
                               [&name = name](const auto& w) { return w.first == name; });
      if (slot == worst.end()) {
        worst.emplace_back(name, value);
        continue;
      }
      const AdverseSide side = FindMetric(name)->adverse;
      if (side == AdverseSide::kNeither ||
          (side == AdverseSide::kLarger) == (value > slot->second)) {
        slot->second = value;
      }
    }
  }
  return worst;
}

// A design whose parameters break a rule is not simulated: its outcome is
// kInvalidParameters with the first problem. True when refused.
bool RefusedAsInvalid(const ModelParams& params, DesignEvaluation* out) {
  const ValidationReport report = Validate(params);
  if (report.ok()) return false;
  out->outcome = EvaluationOutcome::kInvalidParameters;
  out->message = report.problems().front().ToString();
  return true;
}

}  // namespace

DesignEvaluation EvaluateClosedLoopDesign(const ModelParams& params, const InitialState& start,
                                          const ClosedLoopTrialSettings& settings) {
  DesignEvaluation out;
  if (RefusedAsInvalid(params, &out)) return out;
  const DribbleModel model(params, start.position);
  const ClosedLoopTrial trial =
      RunClosedLoopTrial(model, settings.solver, settings.simulate, MakeHybridState(model, start));
  const SimulationOutcome ended = trial.result.status.outcome;
  if (ended != SimulationOutcome::kCompleted && ended != SimulationOutcome::kBallLost) {
    out.outcome = OutcomeOf(ended);
    out.message = trial.result.status.message;
    return out;
  }
  out.metrics = FingerMetrics(params.finger);
  for (auto& entry : WorstPeriodMetrics(params.finger, trial.plant)) out.metrics.push_back(entry);
  for (auto& entry : ClosedLoopMetricValues(trial.summary)) out.metrics.push_back(entry);
  return out;
}

DesignEvaluation EvaluateDesign(const ModelParams& params, const StartingPoint& start,
                                const EvaluationSettings& settings, const SectionState* neighbour) {
  DesignEvaluation out;
  if (RefusedAsInvalid(params, &out)) return out;
  out.metrics = FingerMetrics(params.finger);
  const DribbleModel model(params, start.state.position);
  const OrbitSolution solution = SolveDesignOrbit(model, start, settings, neighbour);
  if (!solution.ok()) {
    out.outcome = OutcomeOf(solution.orbit);
    out.message = solution.orbit.message;
    return out;
  }
  AppendOrbitMetrics(params.finger, solution.orbit, &out.metrics);
  out.on_orbit = solution.on_orbit;
  return out;
}

}  // namespace dribble
