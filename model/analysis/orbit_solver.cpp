#include "model/analysis/orbit_solver.h"

#include <utility>

namespace dribble {

namespace {

// The state on the orbit at its section: for the time section the fixed
// point at t0; for an event section the crossing, at its hand phase time.
SectionState OnOrbit(const ReturnMap& map, const PeriodicOrbit& orbit, double t0) {
  SectionState s;
  s.state = map.Expand(orbit.fixed_point);
  s.time = map.phase_dimension() > 0 ? orbit.fixed_point[map.coordinates().size()] : t0;
  return s;
}

// One start: the solution on success, else the failure (kept for the report).
bool Attempt(const DribbleModel& model, const OrbitSettings& settings, const SectionState& start,
             OrbitSource source, OrbitSolution* out) {
  std::unique_ptr<ReturnMap> map;
  out->orbit = SolveFromStart(model, settings, start.time, start.state, &map);
  out->source = source;
  if (!out->orbit.ok()) return false;
  out->on_orbit = OnOrbit(*map, out->orbit, start.time);
  out->map = std::move(map);
  return true;
}

}  // namespace

OrbitSolution SolveOrbit(const DribbleModel& model, const OrbitRequest& request) {
  OrbitSolution out;
  const OrbitSettings& settings = request.settings;
  if (request.neighbour &&
      Attempt(model, settings, *request.neighbour, OrbitSource::kContinuation, &out)) {
    return out;
  }
  out.branch_changed = request.neighbour != nullptr;
  if (request.neighbour)
    out.given_start_failure = "from the neighbour's orbit: " + out.orbit.message;
  if (request.initial) {
    const SectionState start{request.initial->time, model.MakeState(*request.initial)};
    if (Attempt(model, settings, start, OrbitSource::kInitialState, &out)) return out;
    out.given_start_failure = out.orbit.message;
  }
  if (!request.discover) return out;
  DiscoveryOptions quick;
  quick.exhaustive = false;  // the scan only when the approximation's seeds give no stable orbit
  const OrbitCatalogue catalogue = DiscoverOrbits(model, settings, quick);
  const FoundOrbit* best = catalogue.Preferred();
  if (best == nullptr) {
    const bool tried_before = request.neighbour || request.initial;
    out.orbit.status = OrbitStatus::kNoOrbit;
    out.orbit.message = (tried_before ? out.orbit.message + "; then " : std::string()) +
                        "no period-1 dribble found from the physics: " + catalogue.Explain();
    out.source = OrbitSource::kDiscovery;
    return out;
  }
  out.orbit = best->orbit;
  out.source = OrbitSource::kDiscovery;
  out.on_orbit = {best->section_time, best->state};
  ReturnMapOptions map_options = settings.map;
  map_options.section_time = best->section_time;
  out.map = std::make_unique<ReturnMap>(model, settings.solver, map_options, best->state);
  return out;
}

}  // namespace dribble
