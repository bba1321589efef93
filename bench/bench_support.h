#pragma once
/// Shared by the benchmarks: the shipped studies, loaded once per benchmark.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "cli/study.h"
#include "model/simulation/simulator.h"

namespace dribble::bench {

inline Study LoadShippedStudy(const std::string& name) {
  const char* env = std::getenv("DRIBBLE_SOURCE_DIR");
  const std::string dir = env ? env : DRIBBLE_SOURCE_DIR_DEFAULT;
  StudyParseResult parsed = LoadStudy(dir + "/studies/" + name);
  if (!parsed.ok()) throw std::runtime_error(parsed.report.ToString());
  return parsed.study;
}

// Writes where the time went: every CVODES callback timed (IntegratorProfile),
// shares of the whole simulation time in percent.
inline void ReportProfile(benchmark::State& state, const SimulationProfile& p) {
  const IntegratorProfile& q = p.integrator;
  const double total = p.run.seconds;
  auto share = [&](double seconds) { return 100.0 * seconds / total; };
  state.counters["rhs_pct"] = share(q.rhs.seconds);
  state.counters["jacobian_pct"] = share(q.jacobian.seconds);
  state.counters["sens_rhs_pct"] = share(q.sensitivity_rhs.seconds);
  state.counters["lu_setup_pct"] = share(q.linear_setup.seconds);
  state.counters["lu_solve_pct"] = share(q.linear_solve.seconds);
  state.counters["guards_pct"] = share(q.guards.seconds);
  state.counters["quadratures_pct"] = share(q.quadratures.seconds);
  state.counters["cvodes_internal_pct"] = share(q.cvodes_internal_seconds());
  state.counters["events_pct"] = share(p.events.seconds);
  state.counters["samples_pct"] = share(p.samples.seconds);
  state.counters["loop_pct"] = share(p.loop_seconds());
  state.counters["timers_pct"] = share(q.timer_seconds());
  const double runs = static_cast<double>(state.iterations());
  state.counters["steps_per_run"] = static_cast<double>(p.steps) / runs;
  state.counters["simulations_per_run"] = static_cast<double>(p.run.calls) / runs;
  state.counters["us_per_step"] = 1e6 * total / static_cast<double>(p.steps);
}

}  // namespace dribble::bench
