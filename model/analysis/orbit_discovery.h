#pragma once
/// Finding a study's period-1 dribbles from its physics alone, without an
/// initial state: seeds from the physical approximation of
/// impact_approximation.h (the roots of its 1-D search over the hand phase
/// at impact), then a scan over the impact phase with transient settling
/// (where an orbit is stable the motion falls onto it), each seed polished
/// by Newton on the full model. Distinct orbits are told apart by their
/// cycle (contact times, apex) and listed stable first.
#include <string>
#include <vector>

#include "model/analysis/impact_approximation.h"
#include "model/analysis/periodic_orbit.h"
#include "model/analysis/return_map.h"

namespace dribble {

/// The settings every orbit solve shares.
struct OrbitSettings {
  SolverParams solver;
  ReturnMapOptions map;  ///< section_time is each seed's own
  OrbitOptions orbit;
  /// Periods simulated before Newton is tried again from a start it failed
  /// from (a stable orbit attracts the motion).
  int settle_periods = 30;
};

struct DiscoveryOptions {
  /// Scan the impact phase too, after the approximation's seeds (false:
  /// only when those give no stable orbit). Each scan seed costs
  /// settle_periods of simulation and a Newton solve.
  bool exhaustive = false;
  int scan_phases = 6;  ///< impact phases of the scan, over one period
};

/// Every rule of the settings: the solver's, the map's and Newton's (under
/// "solver.", "map.", "orbit."), and settle_periods a count of periods.
ValidationReport Validate(const OrbitSettings& settings);
/// scan_phases a count in [1, 3600] (a phase every 0.1 degree at most).
ValidationReport Validate(const DiscoveryOptions& options);

/// One period-1 orbit found.
struct FoundOrbit {
  PeriodicOrbit orbit;
  double section_time = 0.0;  ///< the fixed point's section t0 [s]
  std::vector<double> state;  ///< the plant state on the orbit at section_time
  std::string seed;           ///< where it was found from, for the report
};

struct OrbitCatalogue {
  /// Distinct period-1 orbits, stable ones first, each group by spectral radius.
  std::vector<FoundOrbit> orbits;
  /// Periods k > 1 of the cycles that seeds settled on instead (sorted, unique).
  std::vector<int> settled_periods;
  ApproximationSurvey survey;
  int seeds_tried = 0;
  /// The stable orbit with the smallest spectral radius, else the least
  /// unstable one; nullptr when none was found.
  const FoundOrbit* Preferred() const;
  /// Why no period-1 orbit was found, in physical terms.
  std::string Explain() const;
};

/// Throws InvalidParameters for settings or options Validate rejects, and
/// std::invalid_argument for map options the model rejects (an event
/// section in closed loop).
OrbitCatalogue DiscoverOrbits(const DribbleModel& model, const OrbitSettings& settings,
                              const DiscoveryOptions& options = {});

/// A fixed point and its map from a start on a section (the start's time is
/// the section's): Newton from the start, and if it fails, Newton again
/// after settle_periods of simulation. Closed loop: settling first (the
/// closed loop contracts fast and its monodromy costs 2n simulations).
/// `map` receives the map the orbit is a fixed point of (nullable).
PeriodicOrbit SolveFromStart(const DribbleModel& model, const OrbitSettings& settings,
                             double section_time, const std::vector<double>& state,
                             std::unique_ptr<ReturnMap>* map = nullptr);

}  // namespace dribble
