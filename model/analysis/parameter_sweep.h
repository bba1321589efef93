#pragma once
/// Sweeps of the periodic orbit over one or two model parameters: per point
/// the orbit, its multipliers and metrics; the stable intervals; and where a
/// multiplier leaves the unit circle, located by bisection and classified
/// (fold at +1, period doubling at -1, Neimark-Sacker for a complex pair).
///
/// Determinism: the points are processed in fixed chunks of consecutive
/// values of the first parameter; within a chunk each orbit solve starts
/// from the previous point's orbit (continuation), the first from the study's
/// initial state, all with the one policy of SolveOrbit (orbit_solver.h). Threads take whole
/// chunks, each with its own model and CVODES memory, so the result is bit-identical to the serial
/// run whatever the thread count.
///
/// Several processes (cli/ spreads a sweep over MPI ranks) split the same
/// chunks: each runs SolveSweepPoints for its share (SweepOptions::rank and
/// ranks), one merges the points and runs FinishSweep on them. Nothing here
/// knows about MPI: a chunk's points depend only on the chunk, so the merged
/// points, and what FinishSweep computes from them, are those of RunSweep.
#include <complex>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/analysis/orbit_solver.h"
#include "model/system/model_params.h"

namespace dribble {

struct SweepAxis {
  std::string path;  ///< parameter path, e.g. "model.finger.youngs_modulus"
  double from = 0.0, to = 0.0;
  int steps = 11;  ///< number of values, >= 1
  bool log_scale = false;
  /// Explicit values, in sweep order (a library caller's list): when not
  /// empty they are the axis, `steps` must be their count and from, to and
  /// log_scale are not used. Strictly monotone, so that neighbours on the
  /// list are neighbours in the parameter (continuation, bisection).
  std::vector<double> values;
  double Value(int index) const;
};

struct SweepOptions {
  SweepAxis first;
  std::optional<SweepAxis> second;
  int threads = 1;
  /// This process's share of the chunks: chunk c (row-major over rows of
  /// chunk_size first-axis points) is solved when c % ranks == rank.
  int rank = 0, ranks = 1;
  /// Consecutive first-axis points per continuation chunk: each chunk's
  /// first point starts from the study's initial state (or the physics),
  /// each later one from the previous point's orbit.
  int chunk_size = 25;
  /// Periods simulated before Newton is tried again from a start it failed
  /// from (SweepProblem::orbit.settle_periods is set from it).
  int chunk_transient_periods = 30;
  bool locate_bifurcations = true;
  int bisection_steps = 24;
  /// Called after every grid point with (points done, points of this
  /// process's share: the whole grid when ranks == 1), from the worker
  /// threads (must be thread-safe). Empty = silent.
  std::function<void(int, int)> on_point;
  /// Polled before every point: once true, the remaining points are skipped
  /// (left unsolved) and no bifurcation is located. Empty = never.
  std::function<bool()> stop_requested;
};

ValidationReport Validate(const SweepOptions& options, const ModelParams& base);

/// What every point of a sweep shares.
struct SweepProblem {
  ModelParams base;
  /// The ball's lateral (locked) position, and, when given, the start of
  /// each chunk's first point.
  StartingPoint start;
  OrbitSettings orbit;  ///< solver, map, Newton; settle_periods for a start that fails
};

struct SweepPoint {
  double first = 0.0, second = 0.0;  ///< parameter values
  int first_index = 0, second_index = 0;
  OrbitStatus status = OrbitStatus::kNotConverged;
  SimulationOutcome failure = SimulationOutcome::kCompleted;  ///< kSimulationFailed: how
  std::string message;
  Eigen::VectorXd fixed_point;
  SectionState on_orbit;  ///< the fixed point as a state on its section (the next point's start)
  OrbitSource source = OrbitSource::kInitialState;
  bool branch_changed = false;                    ///< continuation from the previous point failed
  std::vector<std::complex<double>> multipliers;  ///< non-neutral, largest modulus first
  int neutral_count = 0;
  double spectral_radius = 0.0;
  bool stable = false;
  int newton_iterations = 0;
  PeriodMetrics metrics;
  bool ok() const { return status == OrbitStatus::kConverged; }
};

struct Bifurcation {
  std::string kind;                 ///< "fold", "period_doubling" or "neimark_sacker"
  double first = 0.0;               ///< located value of the first parameter
  double second = 0.0;              ///< the row's second parameter (2-D sweeps)
  int after_index = 0;              ///< between first-axis points after_index and after_index + 1
  std::complex<double> multiplier;  ///< the critical multiplier on the unstable side
  bool stable_below = false;        ///< stable for first < located value
};

struct StableInterval {
  double from = 0.0, to = 0.0;  ///< in the first parameter
  double second = 0.0;
};

struct SweepResult {
  /// Row-major: second index outer, first index inner. After
  /// SolveSweepPoints with ranks > 1 only this rank's points are solved; the
  /// others keep their default value (SweepPointOwned tells which).
  std::vector<SweepPoint> points;
  std::vector<Bifurcation> bifurcations;
  std::vector<StableInterval> stable_intervals;
  std::vector<std::string> coordinates;
  bool interrupted = false;  ///< stop_requested ended the sweep early
  int points_done = 0;       ///< grid points solved (all of them unless interrupted)
};

/// Whether point `index` of SweepResult::points belongs to options.rank's
/// chunks (always true when options.ranks == 1).
bool SweepPointOwned(const SweepOptions& options, std::size_t index);
/// The number of grid points (both axes).
int SweepPointCount(const SweepOptions& options);

/// Runs the sweep: SolveSweepPoints, then (unless interrupted) FinishSweep.
/// Throws InvalidParameters for an invalid sweep definition.
SweepResult RunSweep(const SweepProblem& problem, const SweepOptions& options);

/// Solves the grid points of this process's chunks (all of them when
/// options.ranks == 1); no intervals, bifurcations or coordinate names.
/// Throws InvalidParameters for an invalid sweep definition.
SweepResult SolveSweepPoints(const SweepProblem& problem, const SweepOptions& options);

/// On a result whose every point is solved: the stable intervals, the
/// bifurcations (bisection: more orbit solves, in this process, serially) and
/// the coordinate names. Sets result->interrupted when stop_requested ends
/// the bisections early.
void FinishSweep(const SweepProblem& problem, const SweepOptions& options, SweepResult* result);

}  // namespace dribble
