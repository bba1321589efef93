// Every options struct a library user passes has its own Validate next to
// it, and the function that takes the options refuses invalid ones with
// InvalidParameters naming the field: the study reader's rules are these
// (cli/study.cpp merges them under "poincare."), not a second copy.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "model/analysis/orbit_discovery.h"
#include "model/analysis/periodic_orbit.h"
#include "model/analysis/return_map.h"
#include "optim/stock_part.h"
#include "test_support.h"

namespace dribble {
namespace {

// The one problem of `report`, as "path: message" ("" if none, "many" if more).
std::string OnlyProblem(const ValidationReport& report) {
  if (report.problems().empty()) return "";
  if (report.problems().size() > 1) return "many: " + report.ToString();
  return report.problems().front().ToString();
}

TEST(OptionsValidation, TheDefaultsOfEveryOptionsStructAreValid) {
  EXPECT_EQ(OnlyProblem(Validate(ReturnMapOptions{})), "");
  EXPECT_EQ(OnlyProblem(Validate(OrbitOptions{})), "");
  EXPECT_EQ(OnlyProblem(Validate(OrbitSettings{})), "");
  EXPECT_EQ(OnlyProblem(Validate(DiscoveryOptions{})), "");
  StockSearchOptions stock;
  stock.gauges = {2e-3};  // the one rule without a default: a gauge to choose
  EXPECT_EQ(OnlyProblem(Validate(stock)), "");
}

TEST(OptionsValidation, ReturnMapOptionsNameTheFieldTheValueAndTheRule) {
  ReturnMapOptions map;
  map.max_periods_to_section = 0;
  EXPECT_EQ(OnlyProblem(Validate(map)), "max_periods_to_section: must be in [1, 1000000], got 0");
  map = {};
  map.fd_relative_step = 0.5;
  EXPECT_EQ(OnlyProblem(Validate(map)), "fd_relative_step: must be in [0, 0.1], got 0.5");
  map = {};
  map.section_time = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(OnlyProblem(Validate(map)), "section_time: must be a finite number, got nan");
}

TEST(OptionsValidation, OrbitOptionsNameEachRefusedField) {
  const auto refused = [](void (*set)(OrbitOptions*)) {
    OrbitOptions o;
    set(&o);
    const ValidationReport report = Validate(o);
    return report.problems().size() == 1 ? report.problems().front().path : OnlyProblem(report);
  };
  EXPECT_EQ(refused([](OrbitOptions* o) { o->max_iterations = 0; }), "max_iterations");
  EXPECT_EQ(refused([](OrbitOptions* o) { o->tolerance = 0.0; }), "tolerance");
  EXPECT_EQ(refused([](OrbitOptions* o) { o->transient_periods = -1; }), "transient_periods");
  EXPECT_EQ(refused([](OrbitOptions* o) { o->neutral_tolerance = 2.0; }), "neutral_tolerance");
  EXPECT_EQ(refused([](OrbitOptions* o) { o->max_period_to_check = 0; }), "max_period_to_check");
  EXPECT_EQ(refused([](OrbitOptions* o) { o->period_check_transient = -5; }),
            "period_check_transient");
  EXPECT_EQ(refused([](OrbitOptions* o) { o->refresh_ratio = -0.1; }), "refresh_ratio");
}

TEST(OptionsValidation, OrbitSettingsPrefixEachPartsProblems) {
  OrbitSettings settings;
  settings.orbit.tolerance = 0.0;
  settings.map.max_periods_to_section = 0;
  settings.settle_periods = -1;
  settings.solver.rtol = -1.0;
  const ValidationReport report = Validate(settings);
  std::vector<std::string> paths;
  for (const ValidationProblem& p : report.problems()) paths.push_back(p.path);
  EXPECT_EQ(paths, (std::vector<std::string>{"solver.rtol", "map.max_periods_to_section",
                                             "orbit.tolerance", "settle_periods"}));
  DiscoveryOptions discovery;
  discovery.scan_phases = 0;
  EXPECT_EQ(OnlyProblem(Validate(discovery)), "scan_phases: must be in [1, 3600], got 0");
}

TEST(OptionsValidation, StockSearchOptionsRefuseWhatWouldGiveNoOrEndlessCandidates) {
  StockSearchOptions o;
  EXPECT_EQ(OnlyProblem(Validate(o)), "gauges: must list at least one stock thickness");
  o.gauges = {2e-3, -1e-3};
  EXPECT_EQ(OnlyProblem(Validate(o)), "gauges[1]: must be in (0, 0.1] m, got -0.001");
  o.gauges = {2e-3};
  o.width_grid = 0.0;  // a zero grid has no widths on it
  EXPECT_EQ(OnlyProblem(Validate(o)), "width_grid: must be in (0, 0.1] m, got 0");
  o.width_grid = 0.5e-3;
  o.width_lower = 0.05;
  o.width_upper = 0.04;
  EXPECT_EQ(OnlyProblem(Validate(o)), "width_upper: must be > width_lower (0.05), got 0.04");
}

// The functions that take the options check them: a library user who skips
// Validate gets the same report as an exception, before any simulation.
TEST(OptionsValidation, TheFunctionsTakingOptionsThrowTheReport) {
  const InitialState initial = testing::PaperInitialState();
  const DribbleModel model(testing::PaperModel(), initial.position);
  const std::vector<double> start = model.MakeState(initial);
  ReturnMapOptions bad_map;
  bad_map.fd_relative_step = 1.0;
  try {
    ReturnMap map(model, SolverParams{}, bad_map, start);
    ADD_FAILURE() << "ReturnMap accepted fd_relative_step = 1";
  } catch (const InvalidParameters& e) {
    EXPECT_EQ(OnlyProblem(e.report()), "fd_relative_step: must be in [0, 0.1], got 1");
  }
  ReturnMap map(model, SolverParams{}, ReturnMapOptions{}, start);
  OrbitOptions bad_orbit;
  bad_orbit.max_iterations = 0;
  EXPECT_THROW(FindPeriodicOrbit(map, map.StartPoint(), bad_orbit), InvalidParameters);
  EXPECT_EQ(map.counts().plain + map.counts().with_sensitivities, 0);  // nothing was simulated
  DiscoveryOptions bad_discovery;
  bad_discovery.scan_phases = 0;
  EXPECT_THROW(DiscoverOrbits(model, OrbitSettings{}, bad_discovery), InvalidParameters);
  EXPECT_THROW(StockCandidateDimensions(model.params().finger, StockSearchOptions{}),
               InvalidParameters);
}

}  // namespace
}  // namespace dribble
