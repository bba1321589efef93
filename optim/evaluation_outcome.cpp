#include "optim/evaluation_outcome.h"

namespace dribble {

EvaluationOutcome OutcomeOf(SimulationOutcome failure) {
  switch (failure) {
    case SimulationOutcome::kBallLost:
      return EvaluationOutcome::kBallLost;
    case SimulationOutcome::kEventChatter:
      return EvaluationOutcome::kEventChatter;
    case SimulationOutcome::kTimeLimit:
      return EvaluationOutcome::kTimeLimit;
    case SimulationOutcome::kSectionNotReached:
      return EvaluationOutcome::kSectionNotReached;
    case SimulationOutcome::kGrazing:
      return EvaluationOutcome::kGrazing;
    case SimulationOutcome::kSectionModeMismatch:
      return EvaluationOutcome::kSectionModeMismatch;
    case SimulationOutcome::kInvalidStart:
      return EvaluationOutcome::kInvalidStart;
    case SimulationOutcome::kInterrupted:
      return EvaluationOutcome::kInterrupted;
    case SimulationOutcome::kIntegratorFailure:
    case SimulationOutcome::kCompleted:  // a failed map that reports none
      break;
  }
  return EvaluationOutcome::kIntegratorFailure;
}

EvaluationOutcome OutcomeOf(const PeriodicOrbit& orbit) {
  switch (orbit.status) {
    case OrbitStatus::kConverged:
      return EvaluationOutcome::kOk;
    case OrbitStatus::kNoOrbit:
      return EvaluationOutcome::kNoOrbit;
    case OrbitStatus::kPeriodKFound:
      return EvaluationOutcome::kPeriodKFound;
    case OrbitStatus::kNotConverged:
      return EvaluationOutcome::kNotConverged;
    case OrbitStatus::kSimulationFailed:
      break;
  }
  return OutcomeOf(orbit.failure);
}

}  // namespace dribble
