#include "optim/design_evaluation.h"

#include <cmath>
#include <limits>

#include "model/system/dribble_model.h"
#include "model/physics/finger.h"

namespace dribble {

double DesignEvaluation::Metric(const std::string& name) const {
  for (const auto& [key, value] : metrics) {
    if (key == name) return value;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

const std::vector<std::string>& DesignMetricNames() {
  static const std::vector<std::string> names = {
      "spectral_radius", "contact_time_hand", "contact_time_floor", "peak_power",
      "energy_per_cycle", "peak_finger_energy", "peak_hand_force", "peak_floor_force",
      "apex_height", "peak_deflection", "deflection_ratio", "max_stress",
      "stress_safety_factor", "fatigue_safety_factor", "clamp_moment", "finger_mass",
      "first_natural_frequency", "stiffness_at_contact"};
  return names;
}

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

void AppendOrbitMetrics(const FingerParams& f, const PeriodicOrbit& orbit, MetricValues* out) {
  const PeriodMetrics& m = orbit.metrics;
  const double fatigue_sf = (f.material.fatigue_strength > 0.0 && m.max_stress > 0.0)
                                ? f.material.fatigue_strength / m.max_stress
                                : std::numeric_limits<double>::quiet_NaN();
  const MetricValues orbit_metrics = {
      {"spectral_radius", orbit.floquet.spectral_radius},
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
  for (const auto& entry : orbit_metrics) {
    if (std::isfinite(entry.second)) out->push_back(entry);
  }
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
