#pragma once
/// Shared sample models and helpers for the tests.
#include <cstdlib>
#include <string>

#include "model/dribble_model.h"
#include "model/period_metrics.h"
#include "model/simulator.h"

namespace dribble::testing {

/// The paper-like 1-DoF model of studies/paper_1dof.json (physics.md §8):
/// hand centre 0.85 m, phase pi, so t = 0 is in flight, ball falling.
inline ModelParams PaperModel(int dof = 1) {
  ModelParams p;
  p.dof = dof;
  p.hand.trajectory.sine.center = 0.85;
  p.hand.trajectory.sine.phase = M_PI;
  return p;
}

/// A state near the stable period-1 orbit of PaperModel() at t = 0.
inline InitialState PaperInitialState() {
  InitialState s;
  s.position = {0.0, 0.0, 0.6214};
  s.velocity = {0.0, 0.0, -3.8673};
  return s;
}

/// Moves the hand out of reach, for floor-only experiments.
inline void RemoveHand(ModelParams* p) { p->hand.trajectory.sine.center = 100.0; }

/// Options for runs that never touch the hand.
inline SimulationOptions FloorOnlyOptions(int periods) {
  SimulationOptions o;
  o.periods = periods;
  o.max_periods_without_hand_contact = periods + 1;
  return o;
}

inline SolverParams TightSolver(double rtol = 1e-10) {
  SolverParams s;
  s.rtol = rtol;
  s.atol = rtol * 1e-2;
  s.atol_bristle = rtol * 1e-3;
  s.energy_error_control = true;
  return s;
}

inline std::string SourceDir() {
  const char* env = std::getenv("DRIBBLE_SOURCE_DIR");
  return env ? env : DRIBBLE_SOURCE_DIR_DEFAULT;
}

/// Records every event (for event-time checks).
class EventLog : public SimulationObserver {
 public:
  void OnEvent(const EventRecord& e) override { events.push_back(e); }
  std::vector<EventRecord> events;
};

}  // namespace dribble::testing
