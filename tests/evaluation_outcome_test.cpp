// The typed outcome of a design evaluation (optim/evaluation_outcome.h):
// its names are those the orbit and simulation statuses carry (stores and
// rank messages written with them replay unchanged), every orbit failure
// maps to its own outcome, and the names read back.
#include "optim/evaluation_outcome.h"

#include <gtest/gtest.h>

namespace dribble {
namespace {

TEST(EvaluationOutcome, AnOrbitsFailureKeepsTheNameOfItsStatus) {
  for (const auto& entry : kOrbitStatusNames) {
    if (entry.value == OrbitStatus::kSimulationFailed) continue;  // named by its failure
    PeriodicOrbit orbit;
    orbit.status = entry.value;
    const EvaluationOutcome o = OutcomeOf(orbit);
    EXPECT_EQ(ToString(o), entry.value == OrbitStatus::kConverged ? std::string("ok") : entry.name);
  }
}

TEST(EvaluationOutcome, AFailedSimulationKeepsTheNameOfHowItFailed) {
  for (const auto& entry : kSimulationOutcomeNames) {
    if (entry.value == SimulationOutcome::kCompleted) continue;  // not a failure
    PeriodicOrbit orbit;
    orbit.status = OrbitStatus::kSimulationFailed;
    orbit.failure = entry.value;
    EXPECT_EQ(ToString(OutcomeOf(orbit)), entry.name);
  }
}

TEST(EvaluationOutcome, EveryNameReadsBackAndAnUnknownOneIsRefused) {
  for (const auto& entry : kEvaluationOutcomeNames) {
    EXPECT_EQ(EvaluationOutcomeNamed(entry.name), entry.value) << entry.name;
  }
  EXPECT_FALSE(EvaluationOutcomeNamed("failed").has_value());
}

}  // namespace
}  // namespace dribble
