#include "cli/orbit_command.h"

#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/multiplier_output.h"
#include "cli/output_writers.h"
#include "cli/study_writer.h"
#include "model/analysis/flight_section.h"
#include "model/analysis/floquet.h"

namespace dribble {

namespace {

using nlohmann::json;

// "stable", or "UNSTABLE (period_doubling through -3.58)".
std::string StabilityText(const PeriodicOrbit& orbit, double neutral_tolerance) {
  if (orbit.floquet.stable) return "stable";
  const std::complex<double> m = CriticalMultiplier(orbit.floquet, neutral_tolerance);
  std::ostringstream text;
  text << "UNSTABLE (" << ToString(ClassifyMultiplier(m)) << " through multiplier "
       << FormatShort(m.real());
  if (m.imag() != 0.0) text << (m.imag() > 0 ? "+" : "") << FormatShort(m.imag()) << "i";
  text << ")";
  return text.str();
}

json OrbitJson(const FoundOrbit& f, const ReturnMap& map, const DribbleModel& model,
               double neutral_tolerance) {
  const PeriodicOrbit& o = f.orbit;
  json fixed = json::object();
  const std::vector<std::string> names = map.coordinate_names();
  for (int i = 0; i < o.fixed_point.size(); ++i) fixed[names[i]] = o.fixed_point[i];
  json j = {{"section_time", f.section_time},
            {"fixed_point", fixed},
            {"multipliers", ComplexList(o.floquet.multipliers)},
            {"spectral_radius", o.floquet.spectral_radius},
            {"stable", o.floquet.stable},
            {"seed", f.seed}};
  if (!o.floquet.stable) {
    j["instability"] =
        ToString(ClassifyMultiplier(CriticalMultiplier(o.floquet, neutral_tolerance)));
  }
  const json metrics = PeriodMetricsToJson(o.metrics, model.layout());
  for (auto it = metrics.begin(); it != metrics.end(); ++it) {
    if (it.key() != "cycle" && it.key() != "state_start") j[it.key()] = it.value();
  }
  return j;
}

void PrintOrbit(int index, const FoundOrbit& f, const ReturnMap& map, double neutral_tolerance,
                std::ostream& out) {
  const PeriodicOrbit& o = f.orbit;
  out << "orbit " << index << ": " << StabilityText(o, neutral_tolerance) << ", spectral radius "
      << FormatNumber(o.floquet.spectral_radius) << " (from " << f.seed << ")\n";
  out << "  section t = " << FormatNumber(f.section_time) << " s:";
  const std::vector<std::string> names = map.coordinate_names();
  for (int i = 0; i < o.fixed_point.size(); ++i) {
    out << " " << names[i] << " = " << FormatShort(o.fixed_point[i], 9);
  }
  out << "\n  multipliers:\n";
  PrintMultipliers(o.floquet.multipliers, out);
  const PeriodMetrics& m = o.metrics;
  out << "  contact_time_hand " << FormatShort(1e3 * m.contact_time_hand) << " ms, "
      << "contact_time_floor " << FormatShort(1e3 * m.contact_time_floor) << " ms, "
      << "peak_hand_force " << FormatShort(m.peak_hand_force) << " N, apex_height "
      << FormatShort(m.apex_height) << " m\n";
}

// The study with its initial state on `f`, in flight.
int WriteOnOrbit(const Study& study, const DribbleModel& model, const FoundOrbit& f,
                 const std::string& path, std::ostream& out, std::ostream& err) {
  const HybridState on_orbit{f.section_time, f.state, model.ModeAt(f.section_time, f.state)};
  const FlightSection section = PlaceSectionInFlight(model, study.solver, on_orbit);
  if (!section.ok) {
    err << "--write: " << section.message << "\n";
    return kExitComputationFailed;
  }
  const std::string note =
      "initial_state written by dribble orbit on the period-1 dribble of "
      "spectral radius " +
      FormatNumber(f.orbit.floquet.spectral_radius) +
      " found from the physics, at a section in flight " +
      FormatShort(1e3 * section.event_distance_s) + " ms from any event.";
  const WrittenStudy written = WriteStudyVariant(study, section.state, study.name, note, path);
  if (!written.ok) {
    err << "--write " << path << ": " << written.message << "\n";
    return kExitComputationFailed;
  }
  out << "wrote " << path
      << ": initial_state on orbit 1 at t = " << FormatNumber(section.state.time) << " s ("
      << FormatShort(1e3 * section.event_distance_s) << " ms from the nearest event)\n";
  return kExitSuccess;
}

}  // namespace

int RunOrbit(const OrbitCommandOptions& options, std::ostream& out, std::ostream& err) {
  StudyParseResult parsed;
  if (!LoadStudyOrReport(options.study_path, err, &parsed)) return kExitBadInput;
  const Study& study = parsed.study;
  const DribbleModel model(study.model, study.initial_state.position);
  const OrbitSettings settings = StudyOrbitSettings(study);
  DiscoveryOptions discovery;
  discovery.exhaustive = options.scan;
  OrbitCatalogue catalogue;
  try {
    catalogue = DiscoverOrbits(model, settings, discovery);
  } catch (const std::invalid_argument& e) {
    err << options.study_path << ": " << e.what() << "\n";
    return kExitBadInput;
  }
  const double neutral = settings.orbit.neutral_tolerance;
  const bool lateral = study.model.dof > 1;
  std::vector<std::unique_ptr<ReturnMap>> maps;  // each orbit's, for its coordinate names
  for (const FoundOrbit& f : catalogue.orbits) {
    ReturnMapOptions map_options = settings.map;
    map_options.section_time = f.section_time;
    maps.push_back(std::make_unique<ReturnMap>(model, settings.solver, map_options, f.state));
  }
  if (options.json) {
    json orbits = json::array();
    for (std::size_t k = 0; k < catalogue.orbits.size(); ++k) {
      orbits.push_back(OrbitJson(catalogue.orbits[k], *maps[k], model, neutral));
    }
    json result = {{"study", study.name},
                   {"study_hash", study.content_hash},
                   {"orbits", orbits},
                   {"seeds", catalogue.seeds_tried},
                   {"settled_periods", catalogue.settled_periods},
                   {"lateral_on_set_point", lateral}};
    if (catalogue.orbits.empty()) result["reason"] = catalogue.Explain();
    out << result.dump(2) << "\n";
  } else {
    out << "study '" << study.name << "': " << catalogue.orbits.size()
        << " period-1 dribble(s) found from the physics (" << catalogue.seeds_tried
        << " seed(s))\n";
    if (lateral) {
      out << "lateral coordinates set on the set-point: the open-loop orbits form a neutral "
             "family along the strip, and this is its member at the study's contact position\n";
    }
    for (std::size_t k = 0; k < catalogue.orbits.size(); ++k) {
      PrintOrbit(static_cast<int>(k + 1), catalogue.orbits[k], *maps[k], neutral, out);
    }
    if (!catalogue.settled_periods.empty()) {
      out << "seeds that settled instead on cycles of period";
      for (int p : catalogue.settled_periods) out << " " << p;
      out << "\n";
    }
    if (catalogue.orbits.empty()) out << "no period-1 dribble: " << catalogue.Explain() << "\n";
  }
  if (catalogue.orbits.empty()) return kExitComputationFailed;
  if (options.write_path.empty()) return kExitSuccess;
  return WriteOnOrbit(study, model, *catalogue.Preferred(), options.write_path, out, err);
}

bool SimulationStart(const Study& study, const DribbleModel& model, HybridState* start,
                     std::string* note) {
  note->clear();
  if (study.has_initial_state) {
    *start = MakeHybridState(model, study.initial_state);
    return true;
  }
  OrbitRequest request;
  request.settings = StudyOrbitSettings(study);
  const OrbitSolution solution = SolveOrbit(model, request);
  if (!solution.ok()) {
    *note = "the study has no initial_state, and " + solution.orbit.message;
    return false;
  }
  start->t = solution.on_orbit.time;
  start->x = solution.on_orbit.state;
  start->mode = model.ModeAt(start->t, start->x);
  *note =
      "no initial_state: starting on the period-1 dribble found from the physics (section t = " +
      FormatNumber(start->t) + " s, spectral radius " +
      FormatNumber(solution.orbit.floquet.spectral_radius) + ")";
  return true;
}

}  // namespace dribble
