#include "model/simulation/solver_params.h"

namespace dribble {

namespace {

// Tolerances the integrators can meet in double precision (an rtol below
// 1e-13 ends in CV_TOO_MUCH_ACC) and loose enough to still mean something.
constexpr FieldRange<SolverParams> kSolverRanges[] = {
    {"rtol", &SolverParams::rtol, {1e-13, 1e-2, "", false, true}},
    {"atol", &SolverParams::atol, {1e-20, 1e-2, "m"}},
    {"atol_bristle", &SolverParams::atol_bristle, {1e-20, 1e-2, "m"}},
    {"max_step", &SolverParams::max_step, NonNegative(1e3, "s")},
};
constexpr long kMaxStepsPerPeriod = 1000000000;  // a billion steps: hours of CPU time
constexpr int kMaxEventsPerPeriod = 10000000;

}  // namespace

std::vector<NamedRange> SolverRanges() { return NamedRanges(kSolverRanges); }

ValidationReport Validate(const SolverParams& s) {
  ValidationReport report;
  report.RequireInRanges(s, kSolverRanges);
  if (s.max_steps_per_period < 100 || s.max_steps_per_period > kMaxStepsPerPeriod) {
    report.Add("max_steps_per_period", "must be in [100, " + std::to_string(kMaxStepsPerPeriod) +
                                           "], got " + std::to_string(s.max_steps_per_period));
  }
  if (s.max_events_per_period < 4 || s.max_events_per_period > kMaxEventsPerPeriod) {
    report.Add("max_events_per_period", "must be in [4, " + std::to_string(kMaxEventsPerPeriod) +
                                            "], got " + std::to_string(s.max_events_per_period));
  }
  for (const auto& [name, value] : {std::pair{"sensitivity_rtol", s.sensitivity_rtol},
                                    std::pair{"energy_rtol", s.energy_rtol}}) {
    if (!(value == 0.0 || (value > 0.0 && value < 1e-2))) {
      report.Add(name, "must be 0 (same as rtol) or in (0, 0.01), got " + FormatNumber(value));
    }
  }
  report.RequireNonNegative("sensitivity_atol", s.sensitivity_atol);
  report.RequireNonNegative("energy_atol", s.energy_atol);
  if (!(s.guard_watch_fraction > 0.0 && s.guard_watch_fraction <= 0.01)) {
    report.Add("guard_watch_fraction", "must be in (0, 0.01] (at least 100 checks a period), got " +
                                           FormatNumber(s.guard_watch_fraction));
  }
  return report;
}

IntegrationMethod ResolveMethod(const SolverParams& solver, bool /*closed_loop*/) {
  if (solver.method != IntegrationMethod::kAuto) return solver.method;
  return IntegrationMethod::kErk;
}

}  // namespace dribble
