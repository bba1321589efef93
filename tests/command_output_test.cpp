// What the commands print and write where a new user was misled (issue 13,
// item 7): the closed loop's monodromy method and its zero multipliers (and
// the progress of its finite differences, issue 14), the
// study hash of poincare and sweep results, an error evolution too short to
// measure, the closed loop's controller.csv, the linear-theory warning, the
// failed evaluations by reason, the section message, and the README's
// replay count.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/optimize_command.h"
#include "cli/poincare_command.h"
#include "cli/simulate_command.h"
#include "cli/study.h"
#include "cli/sweep_command.h"
#include "result_fixtures.h"

namespace dribble {
namespace {

using nlohmann::json;
using testing::CommandRun;
using testing::EditedStudy;
using testing::FreshDir;
using testing::ReadFile;
using testing::StudyFile;

CommandRun Poincare(const std::string& study, int cycles, bool as_json) {
  PoincareCommandOptions options;
  options.study_path = study;
  options.cycles = cycles;
  options.json = as_json;
  return testing::RunCommand(
      [&options](std::ostream& out, std::ostream& err) { return RunPoincare(options, out, err); });
}

TEST(CommandOutput, ClosedLoopPoincareNamesTheFdMonodromyAndCountsTheZeroMultipliers) {
  const CommandRun r = Poincare(StudyFile("paper_3dof_closed_loop.json"), 1, false);
  ASSERT_EQ(r.code, kExitSuccess) << r.err;
  // The closed loop's monodromy is always by finite differences, whatever
  // poincare.jacobian says (ReturnMap::monodromy_method).
  EXPECT_NE(r.out.find("multipliers (fd):"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("multipliers (sensitivity)"), std::string::npos);
  // One line per map coordinate ("  name = value") and as many multipliers:
  // the listed non-zero ones plus the counted zero ones.
  int coordinates = 0, listed = 0;
  std::istringstream lines(r.out);
  std::smatch m;
  int zero = -1;
  for (std::string line; std::getline(lines, line);) {
    if (line.find(" = ") != std::string::npos && line.rfind("  ", 0) == 0) ++coordinates;
    if (std::regex_search(line, std::regex(R"(^  [+-]\d+\.\d+ [+-]\d+\.\d+i   \|)"))) ++listed;
    if (std::regex_search(line, m, std::regex(R"(^  and (\d+) zero multiplier\(s\))"))) {
      zero = std::stoi(m[1]);
    }
  }
  ASSERT_GT(zero, 0) << r.out;
  EXPECT_LT(listed, 20);  // a summary, not the 57-row list
  EXPECT_EQ(listed + zero, coordinates) << r.out;
  // Its 2 x 57 periods per monodromy are reported on stderr (not a
  // terminal here: a line at every tenth), each monodromy to its end.
  std::istringstream progress(r.err);
  int monodromies = 0, progress_lines = 0;
  for (std::string line; std::getline(progress, line);) {
    if (!std::regex_search(line, m, std::regex(R"(^fd monodromy (\d+) \(periods\): (\d+)/114 )"))) {
      continue;
    }
    ++progress_lines;
    if (m[2] == "114") monodromies = std::max(monodromies, std::stoi(m[1]));
  }
  EXPECT_GE(monodromies, 1) << r.err;
  EXPECT_EQ(progress_lines, 10 * monodromies) << r.err;
}

// An open-loop orbit with sensitivities runs no finite differences and
// reports none; asked not to, the closed loop is silent too.
TEST(CommandOutput, PoincareReportsProgressOnlyForFiniteDifferenceMonodromies) {
  EXPECT_EQ(Poincare(StudyFile("paper_3dof.json"), 1, false).err, "");
  PoincareCommandOptions options;
  options.study_path = StudyFile("paper_3dof_closed_loop.json");
  options.cycles = 1;
  options.progress = false;
  const CommandRun quiet = testing::RunCommand(
      [&options](std::ostream& out, std::ostream& err) { return RunPoincare(options, out, err); });
  EXPECT_EQ(quiet.code, kExitSuccess);
  EXPECT_EQ(quiet.err, "");
}

TEST(CommandOutput, PoincareAndSweepJsonCarryTheStudyHash) {
  const std::string hash = LoadStudy(StudyFile("default.json")).study.content_hash;
  const CommandRun r = Poincare(StudyFile("default.json"), 2, true);
  ASSERT_EQ(r.code, kExitSuccess) << r.err;
  EXPECT_EQ(json::parse(r.out)["study_hash"], hash);
  SweepCommandOptions sweep;
  sweep.study_path = StudyFile("default.json");
  sweep.param = "model.hand.trajectory.amplitude";
  sweep.from = 0.09;
  sweep.to = 0.10;
  sweep.steps = 2;
  sweep.json = true;
  sweep.out_dir = FreshDir("output_sweep");
  std::ostringstream out, err;
  ASSERT_EQ(RunSweepCommand(sweep, out, err), kExitSuccess) << err.str();
  EXPECT_EQ(json::parse(out.str())["study_hash"], hash);
  std::ifstream written(sweep.out_dir + "/sweep_summary.json");
  EXPECT_EQ(json::parse(written)["study_hash"], hash);
}

TEST(CommandOutput, AnErrorEvolutionTooShortToMeasureSaysSoInsteadOfZero) {
  // The envelope's contraction needs 12 periods (error_evolution.h).
  const CommandRun text = Poincare(StudyFile("default.json"), 3, false);
  ASSERT_EQ(text.code, kExitSuccess) << text.err;
  EXPECT_NE(text.out.find("error evolution over 3 periods: too short to measure a contraction "
                          "(needs >= 12"),
            std::string::npos)
      << text.out;
  EXPECT_EQ(text.out.find("observed contraction 0 "), std::string::npos);
  const json j = json::parse(Poincare(StudyFile("default.json"), 3, true).out);
  EXPECT_TRUE(j["error_evolution"]["observed_ratio"].is_null());
  EXPECT_EQ(j["error_evolution"]["errors"].size(), 4u);
}

TEST(CommandOutput, ClosedLoopSimulateNamesControllerCsvInItsWroteLine) {
  SimulateOptions sim;
  sim.study_path = StudyFile("paper_3dof_closed_loop.json");
  sim.cycles = 1;
  sim.out_dir = FreshDir("output_closed_loop");
  std::ostringstream out, err;
  ASSERT_EQ(RunSimulate(sim, out, err), kExitSuccess) << err.str();
  EXPECT_NE(out.str().find("wrote " + sim.out_dir +
                           "/{trajectory,events,controller}.csv, "
                           "summary.json"),
            std::string::npos)
      << out.str();
  EXPECT_TRUE(std::filesystem::is_regular_file(sim.out_dir + "/controller.csv"));
}

TEST(CommandOutput, SimulateAndPoincareWarnWhenLinearBeamTheoryIsExceeded) {
  // The youth study's own 40 x 2.34 mm GFRP strip: K = 3EI/a^3 = 1.40 kN/m
  // bends to d/a = 0.18 under the ball, past the 0.15 limit (21 % above).
  const CommandRun r = Poincare(StudyFile("youth_gfrp_1dof.json"), 2, false);
  ASSERT_EQ(r.code, kExitSuccess) << r.err;
  EXPECT_NE(r.err.find("warning: on this orbit the finger deflects up to d/a = 0.18"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("(21 % above model.finger.deflection_ratio_limit 0.15)"), std::string::npos)
      << r.err;
  SimulateOptions sim;
  sim.study_path = StudyFile("youth_gfrp_1dof.json");
  sim.cycles = 2;
  std::ostringstream out, err;
  ASSERT_EQ(RunSimulate(sim, out, err), kExitSuccess) << err.str();
  EXPECT_NE(err.str().find("warning: in 2 of 2 cycle(s) the finger deflects up to d/a = 0.18"),
            std::string::npos)
      << err.str();
  // The default study stays inside linear theory: no warning.
  EXPECT_EQ(Poincare(StudyFile("default.json"), 2, false).err.find("warning"), std::string::npos);
}

TEST(CommandOutput, OptimizeCountsItsFailedEvaluationsByReason) {
  // Strips down to 1 mm of GFRP and three random starts: some designs are
  // too soft to dribble.
  const std::string dir = FreshDir("output_failures");
  const std::string study = EditedStudy(dir, "youth_gfrp_1dof.json", [](json* s) {
    (*s)["optimize"]["variables"][1]["lower"] = 0.001;
    (*s)["optimize"]["multistart"] = 3;
  });
  OptimizeCommandOptions options;
  options.study_path = study;
  options.out_dir = dir + "/out";
  options.progress = false;
  std::ostringstream out, err;
  ASSERT_EQ(RunOptimize(options, out, err), kExitSuccess) << err.str();
  std::ifstream in(options.out_dir + "/optimization_result.json");
  const json result = json::parse(in);
  const long failed = result["failed_evaluations"];
  ASSERT_GT(failed, 0) << out.str();
  long counted = 0;
  for (const auto& [reason, count] : result["failures"]["by_reason"].items()) {
    counted += count.get<long>();
    EXPECT_NE(out.str().find(reason + " " + std::to_string(count.get<long>())), std::string::npos)
        << out.str();
  }
  EXPECT_EQ(counted, failed);
  EXPECT_NE(out.str().find("failed evaluations: " + std::to_string(failed) + " ("),
            std::string::npos)
      << out.str();
  // 100 xtol_rel of the study's 1e-4.
  EXPECT_DOUBLE_EQ(result["failures"]["near_radius_scaled"].get<double>(), 0.01);
}

TEST(CommandOutput, TheSectionMessageNamesInitialStateTimeNotTheInertKey) {
  // A start 5 mm into the floor (allowed: under 10 % of the radius) puts the
  // section on an event: one period later the ball is in flight there.
  const std::string dir = FreshDir("output_section");
  const std::string study = EditedStudy(dir, "default.json", [](json* s) {
    (*s)["initial_state"]["position"][2] = 0.1194 - 0.005;
    (*s)["initial_state"]["velocity"][2] = -5.0;
  });
  // Newton fails from there, and the orbit is found from the physics: the
  // output says so and why the initial state failed.
  const CommandRun r = Poincare(study, 2, false);
  EXPECT_EQ(r.code, kExitSuccess);
  EXPECT_NE(r.out.find("found from the physics (Newton failed from initial_state"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("move initial_state.time into flight"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("section_time"), std::string::npos) << r.out;
}

TEST(CommandOutput, TheReadmesReplayCountIsTheRunsEvaluationCount) {
  OptimizeCommandOptions options;
  options.study_path = StudyFile("default.json");
  options.json = true;
  options.progress = false;
  std::ostringstream out, err;
  ASSERT_EQ(RunOptimize(options, out, err), kExitSuccess) << err.str();
  const long evaluations = json::parse(out.str())["evaluations"];
  const std::string readme = ReadFile(testing::SourceDir() + "/README.md");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(readme, m, std::regex(R"(replays all (\d+) evaluations)")));
  EXPECT_EQ(std::stol(m[1]), evaluations);
  ASSERT_TRUE(
      std::regex_search(readme, m, std::regex(R"(converged with LN_COBYLA \((\d+) evaluations)")));
  EXPECT_EQ(std::stol(m[1]), evaluations);
}

}  // namespace
}  // namespace dribble
