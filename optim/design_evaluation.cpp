#include "optim/design_evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/control/closed_loop_trial.h"
#include "model/system/dribble_model.h"
#include "optim/metric_table.h"
#include "model/physics/finger.h"

namespace dribble {

double DesignEvaluation::Metric(const std::string& name) const {
  for (const auto& [key, value] : metrics) {
    if (key == name) return value;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

const std::vector<std::string>& DesignMetricNames() { return MetricNames(); }

OrbitSolution SolveDesignOrbit(const DribbleModel& model, const StartingPoint& start,
                               const EvaluationSettings& settings,
                               const SectionState* neighbour) {
  OrbitRequest request;
  request.settings = settings;
  request.initial = start.initial();
  request.neighbour = neighbour;
  return SolveOrbit(model, request);
}

MetricValues FingerMetrics(const FingerParams& f) {
  return {{"finger_mass", FingerMass(f)},
          {"first_natural_frequency", FirstNaturalFrequency(f)},
          {"stiffness_at_contact",
           FingerContactStiffness(f, FlexuralRigidity(f), f.contact_position)}};
}

namespace {

// A metric that does not exist (NaN, or infinite) is left out, never made up.
MetricValues FiniteOnly(const MetricValues& all) {
  MetricValues out;
  for (const auto& entry : all) {
    if (std::isfinite(entry.second)) out.push_back(entry);
  }
  return out;
}

}  // namespace

MetricValues PeriodMetricValues(const FingerParams& f, const PeriodMetrics& m) {
  const double fatigue_sf = (f.material.fatigue_strength > 0.0 && m.max_stress > 0.0)
                                ? f.material.fatigue_strength / m.max_stress
                                : std::numeric_limits<double>::quiet_NaN();
  const MetricValues all = {
      {"contact_time_hand", m.contact_time_hand},
      {"contact_time_floor", m.contact_time_floor},
      {"peak_power", m.peak_power},
      {"energy_per_cycle", m.energy_per_cycle},
      {"peak_finger_energy", m.peak_finger_energy},
      {"peak_hand_force", m.peak_hand_force},
      {"peak_floor_force", m.peak_floor_force},
      {"apex_height", m.apex_height},
      {"peak_deflection", m.peak_deflection},
      {"deflection_ratio", m.deflection_ratio},
      {"max_stress", m.max_stress},
      {"stress_safety_factor", m.stress_safety_factor},
      {"fatigue_safety_factor", fatigue_sf},
      // Moment the wrist must hold: peak force times the lever arm.
      {"clamp_moment", m.peak_hand_force * f.contact_position},
  };
  return FiniteOnly(all);
}

MetricValues ClosedLoopMetricValues(const ClosedLoopSummary& s) {
  const MetricValues all = {
      {"lateral_convergence_rate", s.lateral_convergence_rate},
      {"steady_lateral_error", s.steady_lateral_error},
      {"observer_max_error", s.observer_max_error},
      {"observer_end_error", s.observer_end_error},
      {"peak_finger_force", s.peak_finger_force},
      {"cycles_to_1mm", s.cycles_to_1mm},
      {"ball_lost", s.ball_lost ? 1.0 : 0.0},
      {"ball_lost_cycle", s.ball_lost ? static_cast<double>(s.lost_cycle)
                                      : std::numeric_limits<double>::quiet_NaN()},
  };
  return FiniteOnly(all);
}

void AppendOrbitMetrics(const FingerParams& f, const PeriodicOrbit& orbit, MetricValues* out) {
  if (std::isfinite(orbit.floquet.spectral_radius)) {
    out->emplace_back("spectral_radius", orbit.floquet.spectral_radius);
  }
  for (auto& entry : PeriodMetricValues(f, orbit.metrics)) out->push_back(std::move(entry));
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
      if (side == AdverseSide::kNeither || (side == AdverseSide::kLarger) == (value > slot->second)) {
        slot->second = value;
      }
    }
  }
  return worst;
}

}  // namespace

DesignEvaluation EvaluateClosedLoopDesign(const ModelParams& params, const InitialState& start,
                                          const ClosedLoopTrialSettings& settings) {
  DesignEvaluation out;
  const ValidationReport report = Validate(params);
  if (!report.ok()) {
    out.outcome = EvaluationOutcome::kInvalidParameters;
    out.message = report.problems().front().ToString();
    return out;
  }
  const DribbleModel model(params, start.position);
  const ClosedLoopTrial trial = RunClosedLoopTrial(model, settings.solver, settings.simulate,
                                                   MakeHybridState(model, start));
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
                                const EvaluationSettings& settings,
                                const SectionState* neighbour) {
  DesignEvaluation out;
  const ValidationReport report = Validate(params);
  if (!report.ok()) {
    out.outcome = EvaluationOutcome::kInvalidParameters;
    out.message = report.problems().front().ToString();
    return out;
  }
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
