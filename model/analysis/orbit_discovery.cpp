#include "model/analysis/orbit_discovery.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace dribble {

namespace {

// Periods a closed loop settles before its first Newton step: it contracts
// fast (spectral radius ~0.6 on the shipped studies) while each of its
// finite-difference monodromies costs 2n periods.
constexpr int kClosedLoopSettle = 20;

// Two orbits are one if their cycles agree to far better than any two
// distinct dribbles could: contact times to 1 us and the apex to 1 um in the
// open loop; in closed loop, whose Newton stops at the finite-difference
// monodromy's accuracy, to 0.1 ms and 0.1 mm.
bool SameCycle(const PeriodMetrics& a, const PeriodMetrics& b, double time_tol, double length_tol) {
  return a.hand_contacts == b.hand_contacts && a.floor_contacts == b.floor_contacts &&
         std::abs(a.contact_time_hand - b.contact_time_hand) < time_tol &&
         std::abs(a.contact_time_floor - b.contact_time_floor) < time_tol &&
         std::abs(a.apex_height - b.apex_height) < length_tol;
}

void AddDistinct(FoundOrbit found, bool closed_loop, OrbitCatalogue* out) {
  const double time_tol = closed_loop ? 1e-4 : 1e-6, length_tol = closed_loop ? 1e-4 : 1e-6;
  for (const FoundOrbit& known : out->orbits) {
    if (SameCycle(known.orbit.metrics, found.orbit.metrics, time_tol, length_tol)) return;
  }
  out->orbits.push_back(std::move(found));
}

void AddSettledPeriod(int k, OrbitCatalogue* out) {
  if (std::find(out->settled_periods.begin(), out->settled_periods.end(), k) ==
      out->settled_periods.end()) {
    out->settled_periods.push_back(k);
    std::sort(out->settled_periods.begin(), out->settled_periods.end());
  }
}

// A start on the ball's vertical line (the set-point: the lateral
// coordinates are the neutral family of open-loop orbits along the strip).
std::vector<double> VerticalStart(const DribbleModel& model, double t, double z, double vz) {
  InitialState s;
  s.position = model.locked_position();
  s.position.z() = z;
  s.velocity = {0.0, 0.0, vz};
  s.time = t;
  return model.MakeState(s);
}

// The scan's start at impact phase theta: mid-fall of the approximation's
// balanced cycle there, or, where it has none, a drop from just under the
// finger.
std::vector<double> ScanStart(const DribbleModel& model, const ApproximationSurvey& survey,
                              const ImpactApproximation& approx, double theta, double* t0) {
  const double g = model.params().gravity;
  std::size_t best = survey.phases.size();
  for (std::size_t k = 0; k < survey.phases.size(); ++k) {
    if (survey.failures[k] != ApproximationFailure::kNone) continue;
    if (best == survey.phases.size() ||
        std::abs(survey.phases[k] - theta) < std::abs(survey.phases[best] - theta)) {
      best = k;
    }
  }
  if (best < survey.phases.size()) {
    const ApproximateCycle& c = survey.cycles[best];
    const double half = 0.5 * c.fall_s;
    *t0 = c.theta + c.finger_contact_s + half;
    const double z0 = approx.TouchAt(c.theta + c.finger_contact_s).height;
    return VerticalStart(model, *t0, z0 + c.release_velocity * half - 0.5 * g * half * half,
                         c.release_velocity - g * half);
  }
  *t0 = theta;
  const double touch = approx.TouchHeight(theta);
  const double z = std::isfinite(touch) ? touch - 0.05 : model.locked_position().z() + 0.5;
  return VerticalStart(model, theta, std::max(z, 1.5 * model.params().ball.radius), 0.0);
}

}  // namespace

ValidationReport Validate(const OrbitSettings& settings) {
  ValidationReport report;
  report.Merge(Validate(settings.solver), "solver");
  report.Merge(Validate(settings.map), "map");
  report.Merge(Validate(settings.orbit), "orbit");
  report.RequireCount("settle_periods", settings.settle_periods,
                      {0.0, static_cast<double>(kMaxPeriodCount), ""});
  return report;
}

ValidationReport Validate(const DiscoveryOptions& options) {
  ValidationReport report;
  report.RequireCount("scan_phases", options.scan_phases, {1.0, 3600.0, ""});
  return report;
}

PeriodicOrbit SolveFromStart(const DribbleModel& model, const OrbitSettings& settings,
                             double section_time, const std::vector<double>& state,
                             std::unique_ptr<ReturnMap>* map_out) {
  ReturnMapOptions map_options = settings.map;
  map_options.section_time = section_time;
  std::unique_ptr<ReturnMap> map;
  PeriodicOrbit orbit;
  try {
    map = std::make_unique<ReturnMap>(model, settings.solver, map_options, state);
  } catch (const std::invalid_argument&) {
    throw;                                 // bad options: the caller's input
  } catch (const std::runtime_error& e) {  // an event section the start never reaches
    orbit.status = OrbitStatus::kSimulationFailed;
    orbit.failure = SimulationOutcome::kSectionNotReached;
    orbit.message = e.what();
    return orbit;
  }
  OrbitOptions first = settings.orbit;
  if (map->closed_loop())
    first.transient_periods = std::max(first.transient_periods, kClosedLoopSettle);
  orbit = FindPeriodicOrbit(*map, map->StartPoint(), first);
  if (!orbit.ok() && settings.settle_periods > first.transient_periods) {
    OrbitOptions settled = settings.orbit;
    settled.transient_periods = settings.settle_periods;
    PeriodicOrbit second = FindPeriodicOrbit(*map, map->StartPoint(), settled);
    // Keep the second unless it says less: the first's simulation failure
    // is no better a reason than the second's.
    if (second.ok() || orbit.status == OrbitStatus::kSimulationFailed) orbit = std::move(second);
  }
  if (map_out) *map_out = std::move(map);
  return orbit;
}

OrbitCatalogue DiscoverOrbits(const DribbleModel& model, const OrbitSettings& settings,
                              const DiscoveryOptions& options) {
  ValidationReport report = Validate(settings);
  report.Merge(Validate(options));
  if (!report.ok()) throw InvalidParameters(report);
  OrbitCatalogue out;
  const ImpactApproximation approx(model);
  out.survey = approx.Survey();
  auto try_seed = [&](double t0, const std::vector<double>& state, const std::string& label,
                      int settle) {
    OrbitSettings s = settings;
    s.orbit.transient_periods = std::max(s.orbit.transient_periods, settle);
    std::unique_ptr<ReturnMap> map;
    ++out.seeds_tried;
    const PeriodicOrbit orbit = SolveFromStart(model, s, t0, state, &map);
    if (orbit.status == OrbitStatus::kPeriodKFound) AddSettledPeriod(orbit.period, &out);
    if (!orbit.ok()) return;
    AddDistinct({orbit, t0, map->Expand(orbit.fixed_point), label}, map->closed_loop(), &out);
  };
  for (const ApproximateOrbit& a : out.survey.orbits) {
    std::ostringstream label;
    label << "approximation: finger touch at t = " << a.cycle.theta << " s";
    try_seed(a.section_time, VerticalStart(model, a.section_time, a.height, a.velocity),
             label.str(), 0);
  }
  const FoundOrbit* preferred = out.Preferred();
  if (options.exhaustive || preferred == nullptr || !preferred->orbit.floquet.stable) {
    for (int k = 0; k < options.scan_phases; ++k) {
      const double theta = model.period() * k / options.scan_phases;
      double t0 = 0.0;
      const std::vector<double> state = ScanStart(model, out.survey, approx, theta, &t0);
      std::ostringstream label;
      label << "scan: impact phase " << theta << " s, settled " << settings.settle_periods
            << " periods";
      try_seed(t0, state, label.str(), settings.settle_periods);
    }
  }
  std::stable_sort(out.orbits.begin(), out.orbits.end(),
                   [](const FoundOrbit& a, const FoundOrbit& b) {
                     if (a.orbit.floquet.stable != b.orbit.floquet.stable) {
                       return a.orbit.floquet.stable;
                     }
                     return a.orbit.floquet.spectral_radius < b.orbit.floquet.spectral_radius;
                   });
  return out;
}

const FoundOrbit* OrbitCatalogue::Preferred() const {
  // Sorted stable first by spectral radius (DiscoverOrbits); before the
  // sort, the search: the best by the same order.
  const FoundOrbit* best = nullptr;
  for (const FoundOrbit& f : orbits) {
    const bool better = best == nullptr ||
                        (f.orbit.floquet.stable && !best->orbit.floquet.stable) ||
                        (f.orbit.floquet.stable == best->orbit.floquet.stable &&
                         f.orbit.floquet.spectral_radius < best->orbit.floquet.spectral_radius);
    if (better) best = &f;
  }
  return best;
}

std::string OrbitCatalogue::Explain() const {
  std::ostringstream why;
  if (!settled_periods.empty()) {
    why << "every seed settled on a cycle of period";
    for (std::size_t i = 0; i < settled_periods.size(); ++i) {
      why << (i == 0 ? " " : ", ") << settled_periods[i];
    }
    why << " instead of a period-1 dribble (the period-1 orbit has lost stability by period "
           "doubling, or is too far from every seed)";
    return why.str();
  }
  if (survey.orbits.empty()) return survey.Explain();
  why << "the physical approximation predicts " << survey.orbits.size()
      << " period-1 dribble(s), but Newton on the full model converged from none of " << seeds_tried
      << " seeds";
  return why.str();
}

}  // namespace dribble
