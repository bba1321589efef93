#include "optim/metric_table.h"

#include <cmath>
#include <iterator>
#include <limits>

#include "model/analysis/floquet.h"
#include "model/control/closed_loop_metrics.h"
#include "model/core/check.h"
#include "model/physics/finger.h"
#include "model/simulation/period_metrics.h"

namespace dribble {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const FingerParams& Finger(const MetricInputs& in) {
  DRIBBLE_CHECK(in.finger != nullptr);
  return *in.finger;
}
const PeriodMetrics& Period(const MetricInputs& in) {
  DRIBBLE_CHECK(in.period != nullptr);
  return *in.period;
}
const ClosedLoopSummary& Summary(const MetricInputs& in) {
  DRIBBLE_CHECK(in.closed_loop != nullptr);
  return *in.closed_loop;
}

template <double PeriodMetrics::*member>
double PeriodValue(const MetricInputs& in) {
  return Period(in).*member;
}
template <double ClosedLoopSummary::*member>
double SummaryValue(const MetricInputs& in) {
  return Summary(in).*member;
}

double SpectralRadius(const MetricInputs& in) {
  DRIBBLE_CHECK(in.floquet != nullptr);
  return in.floquet->spectral_radius;
}
// Fatigue strength over the peak stress; none without a fatigue strength
// or without stress.
double FatigueSafetyFactor(const MetricInputs& in) {
  const double strength = Finger(in).material.fatigue_strength;
  const double stress = Period(in).max_stress;
  return strength > 0.0 && stress > 0.0 ? strength / stress : kNaN;
}
// Moment the wrist must hold: peak force times the lever arm.
double ClampMoment(const MetricInputs& in) {
  return Period(in).peak_hand_force * Finger(in).contact_position;
}
double Mass(const MetricInputs& in) { return FingerMass(Finger(in)); }
double NaturalFrequency(const MetricInputs& in) { return FirstNaturalFrequency(Finger(in)); }
double StiffnessAtContact(const MetricInputs& in) {
  const FingerParams& f = Finger(in);
  return FingerContactStiffness(f, FlexuralRigidity(f), f.contact_position);
}
double BallLost(const MetricInputs& in) { return Summary(in).ball_lost ? 1.0 : 0.0; }
double BallLostCycle(const MetricInputs& in) {
  const ClosedLoopSummary& s = Summary(in);
  return s.ball_lost ? static_cast<double>(s.lost_cycle) : kNaN;
}

namespace table {

using S = MetricSource;
using A = AdverseSide;
using P = PeriodMetrics;
using C = ClosedLoopSummary;

// One row a metric, aligned: a table, wider than the 100 columns elsewhere.
// clang-format off
const MetricInfo kRows[] = {
  {"spectral_radius",          "1",   S::kOrbit,      A::kLarger,  {"1", 1.0},    SpectralRadius},
  {"contact_time_hand",        "s",   S::kPeriod,     A::kSmaller, {"ms", 1e3},   PeriodValue<&P::contact_time_hand>},
  {"contact_time_floor",       "s",   S::kPeriod,     A::kNeither, {"ms", 1e3},   PeriodValue<&P::contact_time_floor>},
  {"peak_power",               "W",   S::kPeriod,     A::kLarger,  {"W", 1.0},    PeriodValue<&P::peak_power>},
  {"energy_per_cycle",         "J",   S::kPeriod,     A::kLarger,  {"J", 1.0},    PeriodValue<&P::energy_per_cycle>},
  {"peak_finger_energy",       "J",   S::kPeriod,     A::kLarger,  {"J", 1.0},    PeriodValue<&P::peak_finger_energy>},
  {"peak_hand_force",          "N",   S::kPeriod,     A::kLarger,  {"N", 1.0},    PeriodValue<&P::peak_hand_force>},
  {"peak_floor_force",         "N",   S::kPeriod,     A::kLarger,  {"N", 1.0},    PeriodValue<&P::peak_floor_force>},
  {"apex_height",              "m",   S::kPeriod,     A::kNeither, {"m", 1.0},    PeriodValue<&P::apex_height>},
  {"peak_deflection",          "m",   S::kPeriod,     A::kLarger,  {"mm", 1e3},   PeriodValue<&P::peak_deflection>},
  {"deflection_ratio",         "1",   S::kPeriod,     A::kLarger,  {"1", 1.0},    PeriodValue<&P::deflection_ratio>},
  {"max_stress",               "Pa",  S::kPeriod,     A::kLarger,  {"MPa", 1e-6}, PeriodValue<&P::max_stress>},
  {"stress_safety_factor",     "1",   S::kPeriod,     A::kSmaller, {"1", 1.0},    PeriodValue<&P::stress_safety_factor>},
  {"fatigue_safety_factor",    "1",   S::kPeriod,     A::kSmaller, {"1", 1.0},    FatigueSafetyFactor},
  {"clamp_moment",             "N m", S::kPeriod,     A::kLarger,  {"N m", 1.0},  ClampMoment},
  {"finger_mass",              "kg",  S::kFinger,     A::kNeither, {"g", 1e3},    Mass},
  {"first_natural_frequency",  "Hz",  S::kFinger,     A::kSmaller, {"Hz", 1.0},   NaturalFrequency},
  {"stiffness_at_contact",     "N/m", S::kFinger,     A::kNeither, {"N/m", 1.0},  StiffnessAtContact},
  {"lateral_convergence_rate", "1",   S::kClosedLoop, A::kLarger,  {"1", 1.0},    SummaryValue<&C::lateral_convergence_rate>},
  {"steady_lateral_error",     "m",   S::kClosedLoop, A::kLarger,  {"mm", 1e3},   SummaryValue<&C::steady_lateral_error>},
  {"observer_max_error",       "m",   S::kClosedLoop, A::kLarger,  {"mm", 1e3},   SummaryValue<&C::observer_max_error>},
  {"observer_end_error",       "m",   S::kClosedLoop, A::kLarger,  {"mm", 1e3},   SummaryValue<&C::observer_end_error>},
  {"peak_finger_force",        "N",   S::kClosedLoop, A::kLarger,  {"N", 1.0},    SummaryValue<&C::peak_finger_force>},
  {"cycles_to_1mm",            "1",   S::kClosedLoop, A::kLarger,  {"1", 1.0},    SummaryValue<&C::cycles_to_1mm>},
  {"ball_lost",                "1",   S::kClosedLoop, A::kLarger,  {"1", 1.0},    BallLost},
  {"ball_lost_cycle",          "1",   S::kClosedLoop, A::kNeither, {"1", 1.0},    BallLostCycle},
  {"ball_lost_fraction",       "1",   S::kAggregate,  A::kLarger,  {"1", 1.0},    nullptr},
};
// clang-format on

}  // namespace table

}  // namespace

const std::vector<MetricInfo>& MetricTable() {
  static const std::vector<MetricInfo> rows(std::begin(table::kRows), std::end(table::kRows));
  return rows;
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

MetricValues MetricValuesOf(MetricSource source, const MetricInputs& inputs) {
  MetricValues out;
  for (const MetricInfo& m : MetricTable()) {
    if (m.source != source) continue;
    DRIBBLE_CHECK(m.value != nullptr);
    const double value = m.value(inputs);
    if (std::isfinite(value)) out.emplace_back(m.name, value);
  }
  return out;
}

}  // namespace dribble
