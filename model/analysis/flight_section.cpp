#include "model/analysis/flight_section.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace dribble {

namespace {

bool InFlight(const ContactMode& mode) { return !mode.floor && !mode.finger; }

// The times of the events that change the contact mode, with the mode after.
class ModeChanges : public SimulationObserver {
 public:
  void OnEvent(const EventRecord& e) override {
    if (e.mode_before != e.mode_after) changes.emplace_back(e.t, e.mode_after);
  }
  std::vector<std::pair<double, ContactMode>> changes;
};

// The state at one instant, from the step that contains it.
class StateAt : public SimulationObserver {
 public:
  explicit StateAt(double t) : t_(t) {}
  void OnStep(double t0, double t1, const ContactMode&, const double*,
              const StepInterpolant& interpolant, const double*) override {
    if (captured || t_ < t0 || t_ > t1) return;
    interpolant.StateAt(t_, state.data());
    captured = true;
  }
  std::vector<double> state;
  bool captured = false;

 private:
  double t_;
};

SimulationOptions OnePeriod(int periods) {
  SimulationOptions options;
  options.periods = periods;
  options.max_periods_without_hand_contact = periods + 1;
  options.energy_quadratures = false;
  return options;
}

InitialState ToInitialState(const DribbleModel& model, double t, const std::vector<double>& x) {
  const StateLayout& L = model.layout();
  InitialState s;
  s.time = t;
  for (int i = 0; i < 3; ++i) {
    s.position[i] = L.position[i] >= 0 ? x[L.position[i]] : model.locked_position()[i];
    s.velocity[i] = L.velocity[i] >= 0 ? x[L.velocity[i]] : 0.0;
    s.angular_velocity[i] = L.angular_velocity[i] >= 0 ? x[L.angular_velocity[i]] : 0.0;
  }
  return s;
}

// Distance on the circle of one period from t to the nearest event.
double EventDistance(double t, double period,
                     const std::vector<std::pair<double, ContactMode>>& changes) {
  double nearest = period;
  for (const auto& change : changes) {
    const double d = std::fmod(std::abs(change.first - t), period);
    nearest = std::min({nearest, d, period - d});
  }
  return nearest;
}

}  // namespace

FlightSection PlaceSectionInFlight(const DribbleModel& model, const SolverParams& solver,
                                   const HybridState& on_orbit, double min_fraction) {
  FlightSection out;
  const double period = model.period(), t0 = on_orbit.t;
  HybridSimulator simulator(model, solver);
  ModeChanges events;
  const SimulationResult run = simulator.Run(on_orbit, OnePeriod(1), StartModeAsGiven(&events));
  if (!run.status.ok()) {
    out.message = "one period on the orbit does not simulate: " + run.status.message;
    return out;
  }
  const auto& changes = events.changes;
  if (changes.empty()) {
    out.message = "the orbit has no contact event in a period";
    return out;
  }
  const double needed = min_fraction * period;
  if (InFlight(on_orbit.mode) && EventDistance(t0, period, changes) >= needed) {
    out.ok = true;
    out.state = ToInitialState(model, t0, on_orbit.x);
    out.event_distance_s = EventDistance(t0, period, changes);
    return out;
  }
  // Flight phases between consecutive changes, the last one wrapping round
  // to the first change of the next period.
  double best_begin = 0.0, best_length = -1.0;
  for (std::size_t k = 0; k < changes.size(); ++k) {
    if (!InFlight(changes[k].second)) continue;
    const double begin = changes[k].first;
    const double end = k + 1 < changes.size() ? changes[k + 1].first : changes[0].first + period;
    if (end - begin > best_length) {
      best_begin = begin;
      best_length = end - begin;
    }
  }
  if (0.5 * best_length < needed) {
    out.message = "the longest flight phase lasts " + FormatNumber(std::max(0.0, best_length)) +
                  " s: no instant lies " + FormatNumber(needed) + " s (" +
                  FormatNumber(100.0 * min_fraction) + " % of a period) from every contact event";
    return out;
  }
  double t = best_begin + 0.5 * best_length;
  if (t >= t0 + period) t -= period;  // the same point of the orbit, one period earlier
  StateAt capture(t);
  capture.state.resize(on_orbit.x.size());
  const SimulationResult again = simulator.Run(on_orbit, OnePeriod(1), StartModeAsGiven(&capture));
  if (!again.status.ok() || !capture.captured) {
    out.message = "the orbit's state at t = " + FormatNumber(t) + " s was not reached";
    return out;
  }
  out.ok = true;
  out.moved = true;
  out.state = ToInitialState(model, t, capture.state);
  out.event_distance_s = 0.5 * best_length;
  return out;
}

}  // namespace dribble
