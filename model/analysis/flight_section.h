#pragma once
/// Placing a study's stroboscopic section in flight on a periodic orbit: the
/// instant of one period that is farthest from every contact event, so that
/// an initial state written there starts the return map away from the
/// guards (the map needs the section in the same contact mode every period;
/// docs/model.md, Return map). Used to write studies whose initial_state
/// lies on their orbit (optimize's optimized_study.json).
#include <string>

#include "model/simulation/simulator.h"

namespace dribble {

struct FlightSection {
  bool ok = false;
  std::string message;            ///< why not, when !ok
  InitialState state;             ///< the orbit's state at state.time, in flight
  double event_distance_s = 0.0;  ///< [s] from state.time to the nearest contact event
  bool moved = false;             ///< false: the orbit's own start time was far enough
};

/// From `on_orbit`, a state on a periodic orbit (its mode included),
/// simulates one hand period and returns the state at its start time when
/// that lies in flight at least `min_fraction` of a period from every
/// contact event (touch-down, lift-off, tip or side exit: the events that
/// change the contact mode); otherwise at the middle of the longest flight
/// phase. Not ok when the period fails to simulate, has no contact event, or
/// its longest flight phase is shorter than 2 min_fraction periods.
/// Locked coordinates come from the model's locked position; an impedance
/// hand restarts on its command (DribbleModel::MakeState), so its written
/// state is exact only for the ideal hand.
FlightSection PlaceSectionInFlight(const DribbleModel& model, const SolverParams& solver,
                                   const HybridState& on_orbit, double min_fraction = 0.05);

}  // namespace dribble
