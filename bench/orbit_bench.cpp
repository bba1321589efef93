// `dribble orbit` without an initial state (issue 13 targets: <= 0.2 s for a
// 1-DoF study, <= 2 s for a 6-DoF one): discovery from the physical
// approximation to the polished orbits, as RunOrbit calls it.
#include "bench/bench_support.h"
#include "model/analysis/orbit_discovery.h"

namespace dribble::bench {
namespace {

void DiscoverWithoutInitialState(benchmark::State& state, const char* name) {
  const Study study = LoadShippedStudy(name);
  const DribbleModel model(study.model, study.initial_state.position);
  const OrbitSettings settings = StudyOrbitSettings(study);
  std::size_t found = 0;
  for (auto _ : state) {
    const OrbitCatalogue catalogue = DiscoverOrbits(model, settings);
    found = catalogue.orbits.size();
    benchmark::DoNotOptimize(found);
  }
  state.counters["orbits"] = static_cast<double>(found);
}

void BM_OrbitDiscovery1Dof(benchmark::State& s) { DiscoverWithoutInitialState(s, "default.json"); }
void BM_OrbitDiscoveryYouth1Dof(benchmark::State& s) {
  DiscoverWithoutInitialState(s, "youth_gfrp_1dof.json");
}
void BM_OrbitDiscovery6Dof(benchmark::State& s) {
  DiscoverWithoutInitialState(s, "paper_6dof.json");
}
BENCHMARK(BM_OrbitDiscovery1Dof)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OrbitDiscoveryYouth1Dof)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OrbitDiscovery6Dof)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace dribble::bench
