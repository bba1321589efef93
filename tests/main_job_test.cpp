// The main job on a designer's own robot (issue 13): scripts/run_default.sh
// on studies/youth_gfrp_1dof.json completes, analyses the optimum through
// optimized_study.json (whose initial state lies on the optimum's orbit, in
// flight) and exports a GFRP gauge that meets every constraint at its stock
// dimensions. Also the executable's --version.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/python_runner.h"
#include "cli/study.h"
#include "model/physics/material.h"
#include "result_fixtures.h"
#include "tolerances.h"

namespace dribble {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::FreshDir;
using testing::ReadFile;
using testing::ReadJsonFile;
using testing::StudyFile;

// The main job's folder for the youth study (run once: ctest runs every
// test in its own process).
struct MainJobRun {
  std::string dir, log;
  int code = -1;
};

MainJobRun RunYouthMainJob() {
  MainJobRun run;
  run.dir = FreshDir("main_job_youth");
  // The script's own entry for an existing build: no installation, no build.
  setenv("DRIBBLE", DRIBBLE_EXECUTABLE, 1);
  setenv("STUDY", StudyFile("youth_gfrp_1dof.json").c_str(), 1);
  setenv("OUT_DIR", run.dir.c_str(), 1);
  setenv("CYCLES", "3", 1);
  std::ostringstream out, err;
  const ProcessResult r =
      RunProcess({"/bin/bash", testing::SourceDir() + "/scripts/run_default.sh"}, out, err);
  for (const char* name : {"DRIBBLE", "STUDY", "OUT_DIR", "CYCLES"}) unsetenv(name);
  run.code = r.exited() ? r.exit_code : -1;
  run.log = out.str() + err.str();
  return run;
}

void ExpectTheReportShowsTheOptimumBesideTheBaseline(const std::string& dir) {
  const std::string md = ReadFile(dir + "/report.md");
  for (const char* part :
       {"## Optimum and baseline", "## Exported part", "(baseline: the study's own design)",
        "(the optimum)", "](plots/simulation_optimum_trajectory_positions.png)"}) {
    EXPECT_NE(md.find(part), std::string::npos) << part;
  }
  EXPECT_EQ(md.find("## Results left out"), std::string::npos);
}

void ExpectAGfrpGaugeMeetingEveryConstraintAtItsStockDimensions(const std::string& dir) {
  const json finger = ReadJsonFile(dir + "/finger.json");
  ASSERT_EQ(finger["status"], "ok");
  const json& chosen = finger["chosen"];
  EXPECT_EQ(chosen["material"], "GFRP_UD");
  const std::vector<double>& gauges = FindStockGauges("GFRP_UD")->thicknesses;
  EXPECT_NE(std::find(gauges.begin(), gauges.end(), chosen["thickness"].get<double>()),
            gauges.end())
      << chosen["thickness"];
  const json optimum = ReadJsonFile(dir + "/optimization_result.json");
  ASSERT_EQ(chosen["constraints"].size(), optimum["constraints"].size());
  for (const json& c : chosen["constraints"]) EXPECT_TRUE(c["satisfied"].get<bool>()) << c;
  // Every constraint's value against its bound, read back independently of
  // the "satisfied" flag. Tolerance: the optimiser's feasibility tolerance,
  // 1e-6 of a constraint's scale, at most 0.1 in this study.
  constexpr double kTolerance = 1e-6 * 0.1;
  for (const json& c : chosen["constraints"]) {
    const std::string label = c["constraint"];
    const double value = c["value"], bound = c["bound"];
    if (label.find(">=") != std::string::npos) {
      EXPECT_GE(value, bound - kTolerance) << label;
    } else {
      EXPECT_LE(value, bound + kTolerance) << label;
    }
  }
}

void ExpectTheOptimumAnalysedNotTheStudysDesign(const std::string& dir) {
  const json optimum = ReadJsonFile(dir + "/optimization_result.json");
  const json orbit = ReadJsonFile(dir + "/poincare_optimum.json");
  ASSERT_EQ(orbit["status"], "converged");
  EXPECT_EQ(orbit["study_hash"], optimum["optimized_study"]["hash"]);
  // Floquet multipliers do not depend on where the section lies: the
  // optimum's spectral radius from its own study matches the optimiser's.
  // Both come from sensitivity monodromies at rtol 1e-8; 1e-6 is 100 rtol.
  EXPECT_NEAR(orbit["spectral_radius"].get<double>(),
              optimum["metrics"]["spectral_radius"].get<double>(),
              testing::IntegrationTolerance(testing::kStudyRtol));
  EXPECT_NEAR(orbit["contact_time_hand"].get<double>(),
              optimum["metrics"]["contact_time_hand"].get<double>(),
              testing::IntegrationTolerance(testing::kStudyRtol));
  const json baseline = ReadJsonFile(dir + "/poincare_baseline.json");
  EXPECT_EQ(baseline["study_hash"], optimum["study_hash"]);
  EXPECT_GT(std::abs(baseline["contact_time_hand"].get<double>() -
                     orbit["contact_time_hand"].get<double>()),
            1e-4);
}

void ExpectTheOptimizedStudyOnItsOrbitInFlightFarFromEveryEvent(const std::string& dir) {
  const json orbit = ReadJsonFile(dir + "/poincare_optimum.json");
  // On the orbit: Newton has nothing to do. The residual of one map is the
  // integration error, about 10 rtol |y| = 4e-7 (docs/model.md 8.4).
  EXPECT_LE(orbit["newton_iterations"].get<int>(), 1);
  EXPECT_LT(orbit["residual"].get<double>(), 4e-7);
  // In flight, at least 5 % of a period from every contact event: from the
  // simulation's own event log (events.csv), each event's distance on the
  // circle of one period.
  const StudyParseResult study = LoadStudy(dir + "/optimized_study.json");
  ASSERT_TRUE(study.ok()) << study.report.ToString();
  const double t0 = study.study.initial_state.time;
  const double period = study.study.model.hand.trajectory.sine.period;
  std::istringstream events(ReadFile(dir + "/simulation_optimum/events.csv"));
  std::string line;
  std::getline(events, line);  // header
  int contact_events = 0;
  while (std::getline(events, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (cells.size() < 7) {
      ADD_FAILURE() << "short events.csv row: " << line;
      return;
    }
    if (cells[5] == cells[6]) continue;  // mode_before == mode_after: no contact change
    ++contact_events;
    const double d = std::fmod(std::abs(std::stod(cells[0]) - t0), period);
    EXPECT_GE(std::min(d, period - d), 0.05 * period) << line;
  }
  EXPECT_GE(contact_events, 4 * 3);  // finger and floor, on and off, each of 3 cycles
}

TEST(MainJob, OnTheYouthStudyItAnalysesTheOptimumAndExportsAGfrpPartThatHolds) {
  const MainJobRun run = RunYouthMainJob();
  ASSERT_EQ(run.code, 0) << run.log;
  EXPECT_NE(run.log.find("report: " + run.dir + "/report.html"), std::string::npos) << run.log;
  ExpectTheReportShowsTheOptimumBesideTheBaseline(run.dir);
  ExpectAGfrpGaugeMeetingEveryConstraintAtItsStockDimensions(run.dir);
  ExpectTheOptimumAnalysedNotTheStudysDesign(run.dir);
  ExpectTheOptimizedStudyOnItsOrbitInFlightFarFromEveryEvent(run.dir);
}

TEST(MainJob, TheShippedYouthStudyStartsOnItsStableOrbit) {
  std::ostringstream out, err;
  const ProcessResult r = RunProcess(
      {DRIBBLE_EXECUTABLE, "poincare", StudyFile("youth_gfrp_1dof.json"), "--json"}, out, err);
  ASSERT_EQ(r.exit_code, kExitSuccess) << err.str();
  const json orbit = json::parse(out.str());
  EXPECT_EQ(orbit["status"], "converged");
  EXPECT_LE(orbit["newton_iterations"].get<int>(), 1);
  EXPECT_TRUE(orbit["stable"].get<bool>());
  EXPECT_LT(orbit["spectral_radius"].get<double>(), 1.0);
}

TEST(MainJob, TheExecutablePrintsItsVersion) {
  std::ostringstream out, err;
  const ProcessResult r = RunProcess({DRIBBLE_EXECUTABLE, "--version"}, out, err);
  ASSERT_TRUE(r.exited());
  EXPECT_EQ(r.exit_code, kExitSuccess) << err.str();
  EXPECT_EQ(out.str(), "dribble 0.1.0\n");
}

}  // namespace
}  // namespace dribble
