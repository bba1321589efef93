#include "optim/metric_table.h"

namespace dribble {

const std::vector<MetricInfo>& MetricTable() {
  using S = MetricSource;
  using A = AdverseSide;
  static const std::vector<MetricInfo> table = {
      {"spectral_radius", "1", S::kOrbit, A::kLarger},
      {"contact_time_hand", "s", S::kPeriod, A::kSmaller},
      {"contact_time_floor", "s", S::kPeriod, A::kNeither},
      {"peak_power", "W", S::kPeriod, A::kLarger},
      {"energy_per_cycle", "J", S::kPeriod, A::kLarger},
      {"peak_finger_energy", "J", S::kPeriod, A::kLarger},
      {"peak_hand_force", "N", S::kPeriod, A::kLarger},
      {"peak_floor_force", "N", S::kPeriod, A::kLarger},
      {"apex_height", "m", S::kPeriod, A::kNeither},
      {"peak_deflection", "m", S::kPeriod, A::kLarger},
      {"deflection_ratio", "1", S::kPeriod, A::kLarger},
      {"max_stress", "Pa", S::kPeriod, A::kLarger},
      {"stress_safety_factor", "1", S::kPeriod, A::kSmaller},
      {"fatigue_safety_factor", "1", S::kPeriod, A::kSmaller},
      {"clamp_moment", "N m", S::kPeriod, A::kLarger},
      {"finger_mass", "kg", S::kFinger, A::kNeither},
      {"first_natural_frequency", "Hz", S::kFinger, A::kSmaller},
      {"stiffness_at_contact", "N/m", S::kFinger, A::kNeither},
      {"lateral_convergence_rate", "1", S::kClosedLoop, A::kLarger},
      {"steady_lateral_error", "m", S::kClosedLoop, A::kLarger},
      {"observer_max_error", "m", S::kClosedLoop, A::kLarger},
      {"observer_end_error", "m", S::kClosedLoop, A::kLarger},
      {"peak_finger_force", "N", S::kClosedLoop, A::kLarger},
      {"cycles_to_1mm", "1", S::kClosedLoop, A::kLarger},
      {"ball_lost", "1", S::kClosedLoop, A::kLarger},
      {"ball_lost_cycle", "1", S::kClosedLoop, A::kNeither},
      {"ball_lost_fraction", "1", S::kAggregate, A::kLarger},
  };
  return table;
}

const MetricInfo* FindMetric(const std::string& name) {
  for (const MetricInfo& m : MetricTable()) {
    if (name == m.name) return &m;
  }
  return nullptr;
}

const std::vector<std::string>& MetricNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const MetricInfo& m : MetricTable()) out.emplace_back(m.name);
    return out;
  }();
  return names;
}

std::string MetricNameList() {
  std::string list;
  for (const std::string& n : MetricNames()) list += (list.empty() ? "" : ", ") + n;
  return list;
}

}  // namespace dribble
