#pragma once
/// How one design evaluation ended: a typed status, named only at the
/// JSON, SQLite and MPI-message edges (the names are those stores written
/// before this type existed, so older stores replay unchanged).
#include <optional>
#include <string>

#include "model/analysis/periodic_orbit.h"
#include "model/core/enum_names.h"

namespace dribble {

enum class EvaluationOutcome {
  kOk,
  kInvalidParameters,  ///< the design's parameters fail validation
  kNotRobust,          ///< too many perturbed samples failed (robustness.h)
  // The orbit's failure (OrbitStatus), and for a failed simulation how it
  // failed (SimulationOutcome):
  kNoOrbit,
  kPeriodKFound,
  kNotConverged,
  kBallLost,
  kIntegratorFailure,
  kEventChatter,
  kTimeLimit,
  kSectionNotReached,
  kGrazing,
  kSectionModeMismatch,
  kInvalidStart,
  kInterrupted,  ///< the run was asked to stop (Ctrl-C) before it ended
};

inline constexpr EnumName<EvaluationOutcome> kEvaluationOutcomeNames[] = {
    {EvaluationOutcome::kOk, "ok"},
    {EvaluationOutcome::kInvalidParameters, "invalid_parameters"},
    {EvaluationOutcome::kNotRobust, "not_robust"},
    {EvaluationOutcome::kNoOrbit, "no_orbit"},
    {EvaluationOutcome::kPeriodKFound, "period_k_found"},
    {EvaluationOutcome::kNotConverged, "not_converged"},
    {EvaluationOutcome::kBallLost, "ball_lost"},
    {EvaluationOutcome::kIntegratorFailure, "integrator_failure"},
    {EvaluationOutcome::kEventChatter, "event_chatter"},
    {EvaluationOutcome::kTimeLimit, "time_limit"},
    {EvaluationOutcome::kSectionNotReached, "section_not_reached"},
    {EvaluationOutcome::kGrazing, "grazing"},
    {EvaluationOutcome::kSectionModeMismatch, "section_mode_mismatch"},
    {EvaluationOutcome::kInvalidStart, "invalid_start"},
    {EvaluationOutcome::kInterrupted, "interrupted"}};

inline std::string ToString(EvaluationOutcome o) { return NameOf(kEvaluationOutcomeNames, o); }
/// The outcome named `name`; nullopt for a name no version wrote.
inline std::optional<EvaluationOutcome> EvaluationOutcomeNamed(const std::string& name) {
  return ValueNamed(kEvaluationOutcomeNames, name);
}

/// The outcome of a failed simulation (kIntegratorFailure for one that
/// reports none).
EvaluationOutcome OutcomeOf(SimulationOutcome failure);
/// The outcome of an orbit solve: kOk when it converged.
EvaluationOutcome OutcomeOf(const PeriodicOrbit& orbit);

}  // namespace dribble
