#include "model/analysis/parameter_sweep.h"

#include <atomic>
#include <cmath>
#include <memory>
#include <thread>

#include "model/system/dribble_model.h"
#include "model/system/parameter_path.h"

namespace dribble {

double SweepAxis::Value(int index) const {
  if (!values.empty()) return values[static_cast<std::size_t>(index)];
  if (steps <= 1) return from;
  const double s = static_cast<double>(index) / (steps - 1);
  if (log_scale) return from * std::pow(to / from, s);
  return from + (to - from) * s;
}

namespace {

// An explicit list: finite, strictly monotone, `steps` its count.
void ValidateAxisValues(const SweepAxis& axis, const std::string& prefix,
                        ValidationReport* report) {
  const std::vector<double>& v = axis.values;
  if (axis.steps != static_cast<int>(v.size())) {
    report->Add(prefix + ".steps", "must equal the " + std::to_string(v.size()) +
                                       " values given, got " + std::to_string(axis.steps));
  }
  for (std::size_t i = 0; i < v.size(); ++i) {
    report->RequireFinite(prefix + ".values[" + std::to_string(i) + "]", v[i]);
  }
  const bool rising = v.size() < 2 || v[1] > v[0];
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (rising ? !(v[i] > v[i - 1]) : !(v[i] < v[i - 1])) {
      report->Add(prefix + ".values[" + std::to_string(i) + "]",
                  "must be strictly " + std::string(rising ? "increasing" : "decreasing") +
                      " (neighbours on the list are neighbours in the parameter), got " +
                      FormatNumber(v[i]) + " after " + FormatNumber(v[i - 1]));
      return;
    }
  }
}

void ValidateAxis(const SweepAxis& axis, const std::string& prefix, const ModelParams& base,
                  ValidationReport* report) {
  ModelParams copy = base;
  if (FindParameter(&copy, axis.path) == nullptr) {
    std::string list;
    for (const auto& p : ParameterPaths()) list += (list.empty() ? "" : ", ") + p;
    report->Add(prefix + ".param",
                "unknown parameter '" + axis.path + "' (expected one of: " + list + ")");
  }
  if (!axis.values.empty()) {
    ValidateAxisValues(axis, prefix, report);
    return;
  }
  report->RequireFinite(prefix + ".from", axis.from);
  report->RequireFinite(prefix + ".to", axis.to);
  if (axis.steps < 1)
    report->Add(prefix + ".steps", "must be >= 1, got " + std::to_string(axis.steps));
  if (axis.log_scale && !(axis.from > 0.0 && axis.to > 0.0)) {
    report->Add(prefix + ".log", "a log-scaled axis needs from and to > 0, got " +
                                     FormatNumber(axis.from) + " and " + FormatNumber(axis.to));
  }
}

// One point: the model with the parameters set, its orbit by SolveOrbit
// from the previous point's (`neighbour`, nullable) or the study's start.
SweepPoint SolvePoint(const SweepProblem& problem, const SweepOptions& options, double first,
                      double second, const SectionState* neighbour) {
  SweepPoint point;
  point.first = first;
  point.second = second;
  ModelParams params = problem.base;
  *FindParameter(&params, options.first.path) = first;
  if (options.second) *FindParameter(&params, options.second->path) = second;
  const ValidationReport report = Validate(params);
  if (!report.ok()) {
    point.status = OrbitStatus::kNoOrbit;
    point.message = "parameters invalid here: " + report.problems().front().ToString();
    return point;
  }
  const DribbleModel model(params, problem.start.state.position);
  OrbitRequest request;
  request.settings = problem.orbit;
  request.settings.settle_periods = options.chunk_transient_periods;
  request.initial = problem.start.initial();
  request.neighbour = neighbour;
  const OrbitSolution solution = SolveOrbit(model, request);
  const PeriodicOrbit& orbit = solution.orbit;
  point.status = orbit.status;
  point.failure = orbit.failure;
  point.message = orbit.message;
  point.fixed_point = orbit.fixed_point;
  point.newton_iterations = orbit.newton_iterations;
  point.source = solution.source;
  point.branch_changed = solution.branch_changed;
  if (orbit.ok()) {
    point.on_orbit = solution.on_orbit;
    // Neutral multipliers (symmetries) are counted, not listed.
    for (const auto& m : orbit.floquet.multipliers) {
      if (std::abs(m - 1.0) >= problem.orbit.orbit.neutral_tolerance)
        point.multipliers.push_back(m);
    }
    point.neutral_count = static_cast<int>(orbit.floquet.neutral.size());
    point.spectral_radius = orbit.floquet.spectral_radius;
    point.stable = orbit.floquet.stable;
    point.metrics = orbit.metrics;
  }
  return point;
}

// The non-neutral multiplier of largest modulus.
std::complex<double> CriticalMultiplier(const SweepPoint& p, double neutral_tolerance) {
  std::complex<double> best = 0.0;
  for (const auto& m : p.multipliers) {
    if (std::abs(m - 1.0) < neutral_tolerance) continue;
    if (std::abs(m) > std::abs(best)) best = m;
  }
  return best;
}

}  // namespace

ValidationReport Validate(const SweepOptions& options, const ModelParams& base) {
  ValidationReport report;
  ValidateAxis(options.first, "sweep", base, &report);
  if (options.second) ValidateAxis(*options.second, "sweep.second", base, &report);
  if (options.threads < 1)
    report.Add("threads", "must be >= 1, got " + std::to_string(options.threads));
  if (options.chunk_transient_periods < 0) {
    report.Add("sweep.chunk_transient_periods",
               "must be >= 0, got " + std::to_string(options.chunk_transient_periods));
  }
  if (options.bisection_steps < 0 || options.bisection_steps > 60) {
    report.Add("sweep.bisection_steps",
               "must be in [0, 60], got " + std::to_string(options.bisection_steps));
  }
  if (options.chunk_size < 1) {
    report.Add("sweep.chunk_size", "must be >= 1, got " + std::to_string(options.chunk_size));
  }
  if (options.ranks < 1 || options.rank < 0 || options.rank >= options.ranks) {
    report.Add("ranks", "rank " + std::to_string(options.rank) + " of " +
                            std::to_string(options.ranks) + " processes is not in [0, ranks)");
  }
  return report;
}

bool SweepPointOwned(const SweepOptions& options, std::size_t index) {
  if (options.ranks <= 1) return true;
  const int n1 = std::max(1, options.first.steps);
  const int row = static_cast<int>(index / n1);
  const int i = static_cast<int>(index % n1);
  const int chunks_per_row = (n1 + options.chunk_size - 1) / options.chunk_size;
  const int chunk = row * chunks_per_row + i / options.chunk_size;
  return chunk % options.ranks == options.rank;
}

int SweepPointCount(const SweepOptions& options) {
  return std::max(1, options.first.steps) *
         (options.second ? std::max(1, options.second->steps) : 1);
}

SweepResult RunSweep(const SweepProblem& problem, const SweepOptions& options) {
  SweepOptions all = options;  // every chunk, whatever rank the caller set
  all.rank = 0;
  all.ranks = 1;
  SweepResult result = SolveSweepPoints(problem, all);
  if (!result.interrupted) FinishSweep(problem, all, &result);
  return result;
}

SweepResult SolveSweepPoints(const SweepProblem& problem, const SweepOptions& options) {
  const ValidationReport report = Validate(options, problem.base);
  if (!report.ok()) throw InvalidParameters(report);
  const int n1 = std::max(1, options.first.steps);
  const int n2 = options.second ? std::max(1, options.second->steps) : 1;
  const int chunks_per_row = (n1 + options.chunk_size - 1) / options.chunk_size;
  const int total_chunks = chunks_per_row * n2;
  SweepResult result;
  result.points.resize(static_cast<std::size_t>(n1) * n2);
  std::vector<int> owned_chunks;
  int owned_points = 0;
  for (int chunk = options.rank; chunk < total_chunks; chunk += options.ranks) {
    owned_chunks.push_back(chunk);
    const int begin = (chunk % chunks_per_row) * options.chunk_size;
    owned_points += std::min(n1, begin + options.chunk_size) - begin;
  }

  std::atomic<std::size_t> next_chunk{0};
  std::atomic<int> points_done{0};
  std::atomic<bool> stopped{false};
  auto stop = [&]() {
    if (!stopped && options.stop_requested && options.stop_requested()) stopped = true;
    return stopped.load();
  };
  auto worker = [&]() {
    for (std::size_t k = next_chunk++; k < owned_chunks.size(); k = next_chunk++) {
      const int chunk = owned_chunks[k];
      const int row = chunk / chunks_per_row;
      const int begin = (chunk % chunks_per_row) * options.chunk_size;
      const int end = std::min(n1, begin + options.chunk_size);
      const double second = options.second ? options.second->Value(row) : 0.0;
      const SectionState* neighbour = nullptr;
      for (int i = begin; i < end; ++i) {
        if (stop()) return;
        SweepPoint p = SolvePoint(problem, options, options.first.Value(i), second, neighbour);
        p.first_index = i;
        p.second_index = row;
        SweepPoint& slot = result.points[static_cast<std::size_t>(row) * n1 + i];
        slot = std::move(p);
        neighbour = slot.ok() ? &slot.on_orbit : nullptr;
        const int done = ++points_done;
        if (options.on_point) options.on_point(done, owned_points);
      }
    }
  };
  const int threads = std::min(options.threads, std::max(1, static_cast<int>(owned_chunks.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& thread : pool) thread.join();
  result.points_done = points_done;
  result.interrupted = stopped;
  return result;
}

void FinishSweep(const SweepProblem& problem, const SweepOptions& options,
                 SweepResult* result_out) {
  SweepResult& result = *result_out;
  const int n1 = std::max(1, options.first.steps);
  const int n2 = options.second ? std::max(1, options.second->steps) : 1;
  auto stop = [&]() { return options.stop_requested && options.stop_requested(); };
  // Stable intervals and bifurcations along the first axis of every row.
  for (int row = 0; row < n2; ++row) {
    const double second = options.second ? options.second->Value(row) : 0.0;
    const SweepPoint* rowp = &result.points[static_cast<std::size_t>(row) * n1];
    for (int i = 0; i < n1; ++i) {
      if (!rowp[i].stable) continue;
      int j = i;
      while (j + 1 < n1 && rowp[j + 1].stable) ++j;
      result.stable_intervals.push_back({rowp[i].first, rowp[j].first, second});
      i = j;
    }
    if (!options.locate_bifurcations) continue;
    for (int i = 0; i + 1 < n1; ++i) {
      const SweepPoint& a = rowp[i];
      const SweepPoint& b = rowp[i + 1];
      if (!a.ok() || !b.ok() || a.stable == b.stable) continue;
      if (stop()) {
        result.interrupted = true;
        return;
      }
      // Bisection on rho - 1, each solve from the stable-side neighbour's
      // orbit (deterministic).
      // lo keeps a's stability, hi b's; a failed solve counts as b's side.
      double lo = a.first, hi = b.first;
      const SweepPoint& stable_side = a.stable ? a : b;
      SweepPoint unstable = a.stable ? b : a;
      for (int k = 0; k < options.bisection_steps; ++k) {
        const double mid = 0.5 * (lo + hi);
        const SweepPoint m = SolvePoint(problem, options, mid, second, &stable_side.on_orbit);
        if (m.ok() && m.stable == a.stable) {
          lo = mid;
        } else {
          hi = mid;
        }
        if (m.ok() && !m.stable) unstable = m;  // the nearest unstable orbit so far
      }
      Bifurcation bif;
      bif.first = 0.5 * (lo + hi);
      bif.second = second;
      bif.after_index = i;
      bif.multiplier = CriticalMultiplier(unstable, problem.orbit.orbit.neutral_tolerance);
      bif.kind = ToString(ClassifyMultiplier(bif.multiplier));
      bif.stable_below = (a.first < b.first) == a.stable;
      result.bifurcations.push_back(bif);
    }
  }
  // Coordinate names from any converged point's map.
  for (const SweepPoint& p : result.points) {
    if (!p.ok()) continue;
    ModelParams params = problem.base;
    *FindParameter(&params, options.first.path) = p.first;
    if (options.second) *FindParameter(&params, options.second->path) = p.second;
    const DribbleModel model(params, problem.start.state.position);
    ReturnMapOptions map_options = problem.orbit.map;
    map_options.section_time = p.on_orbit.time;
    const ReturnMap map(model, problem.orbit.solver, map_options, p.on_orbit.state);
    result.coordinates = map.coordinate_names();
    break;
  }
}

}  // namespace dribble
